//! `kanesim fmu MODEL.mdl --out NAME.fmu [--set NAME=VALUE]…`: an FMI 2.0 FMU (Model
//! Exchange and Co-Simulation) whose binary is compiled, with cargo, from the model's
//! generated Rust.

use std::path::PathBuf;

use clap::Args;

use super::common::check_overrides;
use super::{ModelArgs, check_out};
use crate::cli::CliError;
use crate::fmu::{Platform, Runtime, build_library, package};
use crate::model::{EngineChoice, Model, Values};

/// Arguments of `kanesim fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The model file (.mdl).
    pub model: PathBuf,
    /// Change a start value in the FMU: a parameter, input, or initial coordinate/speed,
    /// NAME=VALUE (SI units); repeatable. A derived parameter set here becomes an ordinary
    /// parameter of the FMU.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The FMU to write (its name must end in `.fmu`); replaced only by a complete FMU.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `kanesim fmu`.
pub fn run(args: &FmuArgs) -> Result<(), CliError> {
    if args.out.extension().is_none_or(|e| e != "fmu") {
        return Err(CliError::Failed(format!(
            "--out {}: an FMU's file name must end in .fmu",
            args.out.display()
        )));
    }
    let out = check_out(Some(&args.out), &[&args.model])?;
    let platform = Platform::host()?;
    let runtime = Runtime::of_source_tree()?;
    let text = modeldsl::read_model_text(&args.model).map_err(|source| CliError::Read {
        path: args.model.clone(),
        source,
    })?;
    let shown = args.model.display().to_string();
    let generated = codegen::generate(&text, &shown)?;
    let starts = start_values(args, &generated.equations)?;
    let tool = format!("kanesim {}", env!("CARGO_PKG_VERSION"));
    let files = codegen::emit::emit_fmu(&generated, &starts, &runtime.crate_dir, &tool)?;
    crate::note!(
        "kanesim: compiling the FMU of `{}` (cargo build --release)",
        files.identifier
    );
    let started = std::time::Instant::now();
    let library = build_library(&files, platform)?;
    let bytes = package(
        &files.identifier,
        &files.model_description,
        &library,
        platform,
        &files.archive_sources(),
    )?;
    out.write_all(&bytes)?;
    crate::note!(
        "kanesim: wrote {} (FMI 2.0 Model Exchange and Co-Simulation, {}, GUID {}) in {:.1} s",
        out.shown().display(),
        platform.folder,
        files.guid,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The initial state of a model with constraints put on them, as every command starts
/// from it (the dependent speeds, and the coordinates configuration constraints
/// determine, solved for from the other values).
/// `equations` are the model's, already derived for the FMU's code.
fn projected(
    args: &FmuArgs,
    equations: &codegen::Equations,
    values: &Values,
) -> Result<Vec<f64>, CliError> {
    let mut model = crate::model::InterpretedModel::new(equations.clone())?;
    *model.values_mut() = values.clone();
    crate::model::project_initial(&mut model).map_err(|source| {
        crate::model::LoadError::Constraints {
            file: args.model.display().to_string(),
            source,
        }
    })?;
    Ok(model.values().initial.clone())
}

/// The model file's start values with the `--set` overrides, checked as every command
/// checks them; a constrained model's initial state is put on its constraints.
fn start_values(
    args: &FmuArgs,
    equations: &codegen::Equations,
) -> Result<codegen::emit::FmuStarts, CliError> {
    let ir = &equations.model;
    let mut values = Values::defaults(ir);
    for s in &args.set {
        values.set_str(ir, s)?;
    }
    let model_args = ModelArgs {
        model: args.model.clone(),
        set: args.set.clone(),
        engine: EngineChoice::Auto,
    };
    check_overrides(&model_args, ir)?;
    if !(ir.speed_constraints.is_empty() && ir.configuration_constraints.is_empty()) {
        values.initial = projected(args, equations, &values)?;
    }
    let calculated = ir
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| p.expr.is_some() && !values.is_explicit(i))
        .collect();
    Ok(codegen::emit::FmuStarts {
        params: values.params,
        calculated,
        inputs: values.inputs,
        states: values.initial,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constrained_models_start_state_is_on_its_constraints() {
        let model = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/rolling_disc.mdl");
        let args = FmuArgs {
            model: model.clone(),
            set: vec!["u_phi=3".into(), "psi=0.5".into()],
            out: PathBuf::from("rolling_disc.fmu"),
        };
        let ir = modeldsl::compile(
            &std::fs::read_to_string(&model).unwrap(),
            "rolling_disc.mdl",
        )
        .unwrap();
        let equations = codegen::derive(&ir).unwrap();
        let starts = start_values(&args, &equations).unwrap();
        // x, y, psi, theta, phi, then u_x, u_y, u_psi, u_theta, u_phi: the contact moves
        // at r u_phi along the heading.
        let r = ir.params[ir.param_index("r").unwrap()].value;
        let s = &starts.states;
        assert_eq!(s[9], 3.0);
        assert!((s[5] - r * 3.0 * 0.5f64.cos()).abs() < 1e-14, "{s:?}");
        assert!((s[6] - r * 3.0 * 0.5f64.sin()).abs() < 1e-14, "{s:?}");
    }
}
