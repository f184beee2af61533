//! The FMU back end: a model's equations → the files of an FMI 2.0 FMU (Model Exchange and
//! Co-Simulation) whose binary is compiled from the generated Rust.
//!
//! - [`description`]: `modelDescription.xml` (variables, units, `ModelStructure`);
//! - [`sources`]: the FMU's cargo project — its `Cargo.toml`, and a `lib.rs` holding the
//!   generated module, the calculated parameters and the model table that the
//!   `kanesim-fmi` run-time (`sim/fmi`) exports through the FMI C interface — shipped in
//!   the archive's `sources/` folder with a README, as the record of what the binary was
//!   compiled from (Rust, not C: the description lists no `SourceFiles`);
//! - [`units`]: the SI unit a parameter's value is in (the language scales values to SI),
//!   and the units of the states (from the joints that own them).
//!
//! Both files number the variables the same way (`kanesim-fmi`'s `Layout`): the states
//! (free coordinates, then speeds), their derivatives, the parameters, the inputs, the
//! outputs, each in the generated module's order; a variable's value reference is its
//! position, counting from 0.

pub mod description;
pub mod sources;
pub mod units;

use crate::emit::EmitError;
use crate::generate::Generated;

/// The start values of an FMU (the model file's, or changed with `--set`), in the
/// generated module's order.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuStarts {
    /// Parameter values (SI), calculated ones included.
    pub params: Vec<f64>,
    /// Which parameters are calculated from others in the FMU: derived in the model file
    /// and not set explicitly.
    pub calculated: Vec<bool>,
    /// Input values (SI).
    pub inputs: Vec<f64>,
    /// The initial state: free coordinates (speed order), then speeds.
    pub states: Vec<f64>,
}

impl FmuStarts {
    /// The model file's own start values.
    pub fn defaults(model: &modeldsl::Model) -> Self {
        let mut states: Vec<f64> = model
            .speeds
            .iter()
            .map(|s| model.coords[s.coord].init)
            .collect();
        states.extend(model.speeds.iter().map(|s| s.init));
        Self {
            params: model.params.iter().map(|p| p.value).collect(),
            calculated: model.params.iter().map(|p| p.expr.is_some()).collect(),
            inputs: model.inputs.iter().map(|i| i.value).collect(),
            states,
        }
    }
}

/// What [`emit_fmu`] makes: the FMU's description and its cargo project.
#[derive(Clone, Debug)]
pub struct FmuFiles {
    /// `modelIdentifier`: the model's name, also the shared library's and crate's name.
    pub identifier: String,
    /// The GUID written in the description and checked by `fmi2Instantiate`.
    pub guid: String,
    /// `modelDescription.xml`.
    pub model_description: String,
    /// The project's `Cargo.toml`.
    pub cargo_toml: String,
    /// The project's `src/lib.rs`.
    pub lib_rs: String,
    /// The project's `src/model.rs`: the generated Rust module.
    pub model_rs: String,
    /// `sources/README.md` of the archive: what its `sources/` folder holds.
    pub sources_readme: String,
}

impl FmuFiles {
    /// The cargo project's files, by path relative to the project folder: what the
    /// shared library is compiled from.
    pub fn project_files(&self) -> [(&'static str, &str); 3] {
        [
            ("Cargo.toml", &self.cargo_toml),
            ("src/lib.rs", &self.lib_rs),
            ("src/model.rs", &self.model_rs),
        ]
    }

    /// The files of the archive's `sources/` folder, by path inside the archive: the
    /// project's files and a README saying what they are.
    pub fn archive_sources(&self) -> Vec<(String, &str)> {
        let mut files = vec![(
            "sources/README.md".to_string(),
            self.sources_readme.as_str(),
        )];
        files.extend(
            self.project_files()
                .into_iter()
                .map(|(path, text)| (format!("sources/{path}"), text)),
        );
        files
    }
}

/// The FMU of the generated model `g` with start values `starts`; `runtime` is the path
/// of the `kanesim-fmi` crate the project depends on. `tool` names the generating tool
/// (e.g. `kanesim 0.1.0`).
pub fn emit_fmu(
    g: &Generated,
    starts: &FmuStarts,
    runtime: &std::path::Path,
    tool: &str,
) -> Result<FmuFiles, EmitError> {
    let model = &g.equations.model;
    check_sizes(model, starts)?;
    let identifier = identifier(&model.name)?;
    let guid = guid(g.source_hash, starts);
    Ok(FmuFiles {
        model_description: description::model_description(model, starts, &identifier, &guid, tool),
        cargo_toml: sources::cargo_toml(&identifier, runtime),
        lib_rs: sources::lib_rs(model, starts, &guid)?,
        model_rs: g.rust.clone(),
        sources_readme: sources::readme(&identifier, &guid, tool),
        identifier,
        guid,
    })
}

fn check_sizes(model: &modeldsl::Model, starts: &FmuStarts) -> Result<(), EmitError> {
    let n = model.speeds.len();
    let ok = starts.params.len() == model.params.len()
        && starts.calculated.len() == model.params.len()
        && starts.inputs.len() == model.inputs.len()
        && starts.states.len() == 2 * n;
    if ok {
        Ok(())
    } else {
        Err(EmitError::StartSizes {
            model: model.name.clone(),
        })
    }
}

/// The model's name as a `modelIdentifier` (a C and crate name): letters, digits and `_`,
/// not starting with a digit.
fn identifier(name: &str) -> Result<String, EmitError> {
    let valid = name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if valid {
        Ok(name.to_string())
    } else {
        Err(EmitError::FmuIdentifier {
            name: name.to_string(),
        })
    }
}

/// The GUID: the model text's FNV-1a hash, then the hash of the start values (so an FMU
/// exported with other `--set` values is another FMU), as `{8-4-4-4-12}` hex digits.
pub fn guid(source_hash: u64, starts: &FmuStarts) -> String {
    let mut text = String::new();
    for v in starts
        .params
        .iter()
        .chain(&starts.inputs)
        .chain(&starts.states)
    {
        text.push_str(&format!("{:016x}", v.to_bits()));
    }
    for c in &starts.calculated {
        text.push(if *c { 'c' } else { 'p' });
    }
    let h = format!("{source_hash:016x}{:016x}", crate::emit::source_hash(&text));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}
