//! `kanesim anfis train` and `kanesim anfis eval`: training an adaptive neuro-fuzzy
//! system on CSV data, and evaluating one (see `docs/CLI.md`).

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand, ValueEnum};

use super::{check_out, print_stdout, within_cap};
use crate::anfis::data::{Samples, Table};
use crate::anfis::error::AnfisError;
use crate::anfis::learning::{EpochRecord, Method, StopReason, TrainOptions, train};
use crate::anfis::membership::MfKind;
use crate::anfis::model::{Anfis, Order, Structure};
use crate::anfis::rules::RuleKind;
use crate::anfis::stepsize::{DEFAULT_DECREASE, DEFAULT_INCREASE, DEFAULT_INITIAL};
use crate::cli::CliError;
use crate::io::Output;

/// The `kanesim anfis` subcommands.
#[derive(Debug, Subcommand)]
pub enum AnfisCommand {
    /// Train an ANFIS with Jang's hybrid rule; JSON summary on stdout.
    Train(TrainArgs),
    /// Evaluate a trained ANFIS on a CSV file; CSV on stdout.
    Eval(EvalArgs),
}

/// The largest `--epochs`.
pub const MAX_EPOCHS: u64 = 1_000_000;

/// The largest number of rules (with `--rules grid`, the product of `--mfs` over the
/// inputs): each costs a column block of the least-squares problem per sample.
pub const MAX_RULES: u64 = 10_000;

/// Runs `kanesim anfis …`.
pub fn run(cmd: &AnfisCommand) -> Result<(), CliError> {
    match cmd {
        AnfisCommand::Train(a) => run_train(a),
        AnfisCommand::Eval(a) => run_eval(a),
    }
}

/// Membership-function shape on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MfArg {
    /// Generalised bell (the paper's).
    Gbell,
    /// Gaussian.
    Gauss,
    /// Triangular.
    Tri,
    /// Trapezoidal.
    Trap,
}

/// Rule base on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RulesArg {
    /// Every combination of the inputs' membership functions.
    Grid,
    /// Rule i uses the i-th function of every input (the paper's Figure 6).
    Paired,
}

/// Learning algorithm on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Least squares for consequents, gradient descent for premises (Jang's hybrid rule).
    Hybrid,
    /// Gradient descent for all parameters.
    Backprop,
}

/// Arguments of `kanesim anfis train`.
#[derive(Args, Debug, Clone)]
pub struct TrainArgs {
    /// Training data: CSV with a header row naming the columns.
    pub data: PathBuf,
    /// Name of the output (target) column.
    #[arg(long)]
    pub output: String,
    /// Input columns, comma separated (default: every column but the output).
    #[arg(long, value_delimiter = ',')]
    pub inputs: Option<Vec<String>>,
    /// Membership functions per input: one number for all, or one per input (3,2); at
    /// most 10,000 rules in all.
    #[arg(long, value_delimiter = ',', default_value = "3")]
    pub mfs: Vec<usize>,
    /// Membership-function shape.
    #[arg(long, value_enum, default_value_t = MfArg::Gbell)]
    pub mf: MfArg,
    /// Rule base.
    #[arg(long, value_enum, default_value_t = RulesArg::Grid)]
    pub rules: RulesArg,
    /// Maximum number of epochs (at most 1,000,000).
    #[arg(long, default_value_t = 100)]
    pub epochs: usize,
    /// Checking (validation) data with the same columns; the system with the least
    /// checking error is kept.
    #[arg(long, conflicts_with = "split")]
    pub check: Option<PathBuf>,
    /// Without --check: fraction of DATA used for training, the rest checks (1 = none).
    #[arg(long, default_value_t = 0.8)]
    pub split: f64,
    /// Seed of the shuffle behind --split.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where to write the trained system (JSON).
    #[arg(long, default_value = "fis.json")]
    pub out: PathBuf,
    /// Consequent order: 1 (linear, the paper's) or 0 (constant).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(0..=1))]
    pub order: u8,
    /// Stop when the training RMSE reaches this.
    #[arg(long, default_value_t = 0.0)]
    pub goal: f64,
    /// Learning algorithm.
    #[arg(long, value_enum, default_value_t = MethodArg::Hybrid)]
    pub method: MethodArg,
    /// Initial step size.
    #[arg(long, default_value_t = DEFAULT_INITIAL)]
    pub step_size: f64,
    /// Step-size increase rate (after four consecutive error reductions).
    #[arg(long, default_value_t = DEFAULT_INCREASE)]
    pub step_increase: f64,
    /// Step-size decrease rate (after two increase-then-decrease oscillations).
    #[arg(long, default_value_t = DEFAULT_DECREASE)]
    pub step_decrease: f64,
}

/// Arguments of `kanesim anfis eval`.
#[derive(Args, Debug, Clone)]
pub struct EvalArgs {
    /// A trained system written by `kanesim anfis train`.
    pub fis: PathBuf,
    /// Data: CSV with a header row containing the system's input columns.
    pub data: PathBuf,
    /// Write the CSV here (atomically) instead of stdout (`-`: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `kanesim anfis train`: per-epoch progress on stderr, the JSON summary
/// (`epochs`, `train_rmse`, `check_rmse`, `step_size`, `best_epoch`) on stdout, the
/// trained system in `--out`.
pub fn run_train(args: &TrainArgs) -> Result<(), CliError> {
    let mut inputs: Vec<&Path> = vec![&args.data];
    inputs.extend(args.check.as_deref());
    let out = check_out(Some(&args.out), &inputs)?;
    if out.is_stdout() {
        return Err("--out -: the trained system goes to a file (stdout has the summary)".into());
    }
    within_cap(
        "--epochs",
        args.epochs as f64,
        MAX_EPOCHS,
        "train in several runs",
    )?;
    if args.epochs == 0 {
        return Err(CliError::out_of_range("--epochs", "at least 1", 0));
    }
    let summary = train_inner(args, &out)?;
    print_stdout(&format!("{summary}\n"))
}

/// The number of rules of the structure asked for, checked against [`MAX_RULES`].
fn check_rules(args: &TrainArgs, n_inputs: usize) -> Result<(), AnfisError> {
    let per_input = |i: usize| args.mfs.get(i).or(args.mfs.last()).copied().unwrap_or(0) as f64;
    let rules = match args.rules {
        RulesArg::Grid => (0..n_inputs).map(per_input).product::<f64>(),
        RulesArg::Paired => per_input(0),
    };
    within_cap(
        "the number of rules (--mfs per input, multiplied over the inputs with --rules grid)",
        rules,
        MAX_RULES,
        "use fewer --mfs or --rules paired",
    )
    .map_err(|e| AnfisError::Model(e.to_string()))
}

fn train_inner(args: &TrainArgs, out: &Output) -> Result<serde_json::Value, AnfisError> {
    let table = Table::read_csv(&args.data)?;
    let (names, samples) = table.samples(args.inputs.as_deref(), &args.output)?;
    let (train_set, check_set): (Samples, Option<Samples>) = match &args.check {
        Some(path) => {
            let t = Table::read_csv(path)?;
            let (_, c) = t.samples(Some(&names), &args.output)?;
            (samples, Some(c))
        }
        None => {
            let (a, b) = samples.split(args.split, args.seed)?;
            (a, (!b.is_empty()).then_some(b))
        }
    };
    check_rules(args, names.len())?;
    let structure = Structure {
        mfs: args.mfs.clone(),
        mf_kind: match args.mf {
            MfArg::Gbell => MfKind::Gbell,
            MfArg::Gauss => MfKind::Gauss,
            MfArg::Tri => MfKind::Tri,
            MfArg::Trap => MfKind::Trap,
        },
        rules: match args.rules {
            RulesArg::Grid => RuleKind::Grid,
            RulesArg::Paired => RuleKind::Paired,
        },
        order: if args.order == 0 {
            Order::Zero
        } else {
            Order::First
        },
    };
    let mut model = Anfis::initial(&structure, &names, &args.output, &train_set)?;
    let opts = TrainOptions {
        epochs: args.epochs,
        goal: args.goal,
        initial_step: args.step_size,
        step_increase: args.step_increase,
        step_decrease: args.step_decrease,
        method: match args.method {
            MethodArg::Hybrid => Method::Hybrid,
            MethodArg::Backprop => Method::Backprop,
        },
    };
    crate::note!(
        "anfis: {} training and {} checking samples, inputs {}, {} rules, {} parameters",
        train_set.len(),
        check_set.as_ref().map_or(0, Samples::len),
        names.join(","),
        model.rules.len(),
        model.premise_params().len() + model.consequent_params().len()
    );
    let total = args.epochs;
    let report = train(
        &mut model,
        &train_set,
        check_set.as_ref(),
        &opts,
        |r: &EpochRecord| crate::note!("{}", progress_line(r, total)),
    )?;
    match report.stop {
        StopReason::GoalReached => crate::note!("anfis: training error goal {} reached", args.goal),
        StopReason::ZeroGradient => crate::note!("anfis: the gradient vanished; stopped"),
        StopReason::EpochLimit => {}
    }
    let mut text = model.to_json()?;
    text.push('\n');
    out.write_all(text.as_bytes())
        .map_err(|e| AnfisError::Model(e.to_string()))?;
    crate::note!(
        "anfis: kept the system of epoch {}; written to {}",
        report.best_epoch,
        args.out.display()
    );
    let summary = serde_json::json!({
        "epochs": report.epochs.len(),
        "train_rmse": report.epochs.iter().map(|r| r.train_rmse).collect::<Vec<_>>(),
        "check_rmse": report.epochs.iter().filter_map(|r| r.check_rmse).collect::<Vec<_>>(),
        "step_size": report.epochs.iter().map(|r| r.step_size).collect::<Vec<_>>(),
        "best_epoch": report.best_epoch,
    });
    Ok(summary)
}

/// One progress line for stderr.
fn progress_line(r: &EpochRecord, total: usize) -> String {
    let mut s = format!(
        "epoch {:>w$}/{total}  train RMSE {:.6e}",
        r.epoch,
        r.train_rmse,
        w = total.to_string().len()
    );
    if let Some(c) = r.check_rmse {
        s.push_str(&format!("  check RMSE {c:.6e}"));
    }
    s.push_str(&format!("  step {:.6e}", r.step_size));
    if r.constrained > 0 {
        s.push_str(&format!(
            "  (constraint bound on {} membership function{})",
            r.constrained,
            if r.constrained == 1 { "" } else { "s" }
        ));
    }
    s
}

/// Runs `kanesim anfis eval`: the input columns, the data's output column (if it has
/// one) and the prediction `<output>_pred` as CSV.
pub fn run_eval(args: &EvalArgs) -> Result<(), CliError> {
    let out = check_out(args.out.as_deref(), &[&args.fis, &args.data])?;
    let csv = eval_inner(args)?;
    Ok(out.write_all(csv.as_bytes())?)
}

fn eval_inner(args: &EvalArgs) -> Result<String, AnfisError> {
    let model = Anfis::load(&args.fis)?;
    let table = Table::read_csv(&args.data)?;
    let names = model.input_names();
    let x = table.select(&names)?;
    let pred = model
        .predict_rows(&x)
        .map_err(|e| AnfisError::Data(format!("{}: {}", args.data.display(), e.message())))?;
    let truth = table.column(&model.output).ok();
    if let Some(col) = truth {
        let sse: f64 = table
            .rows()
            .zip(&pred)
            .map(|(row, p)| (row[col] - p).powi(2))
            .sum();
        crate::note!(
            "anfis: RMSE against column '{}': {:.6e}",
            model.output,
            (sse / pred.len().max(1) as f64).sqrt()
        );
    }
    // The data's own output column (when it has one) keeps its name; the prediction is
    // `<output>_pred` (with a number after it if the data has a column of that name), so
    // that the two cannot be taken for each other. Written by the CSV writer, so that
    // kanesim reads the file back: names quoted where they must be, numbers that read
    // back to the same bits.
    let mut header: Vec<String> = names.clone();
    if truth.is_some() {
        header.push(model.output.clone());
    }
    if let Some(dup) = header
        .iter()
        .enumerate()
        .find(|(i, h)| header[..*i].contains(h))
    {
        return Err(AnfisError::Data(format!(
            "{}: the system names the column `{}` twice",
            args.fis.display(),
            dup.1
        )));
    }
    let mut pred_name = format!("{}_pred", model.output);
    let mut k = 2;
    while header.contains(&pred_name) {
        pred_name = format!("{}_pred{k}", model.output);
        k += 1;
    }
    header.push(pred_name);
    let fields: Vec<&str> = header.iter().map(String::as_str).collect();
    let write_err = |e: std::io::Error| AnfisError::Data(format!("writing the CSV: {e}"));
    let mut w = crate::io::CsvWriter::new(Vec::new(), &fields).map_err(write_err)?;
    let mut line = Vec::with_capacity(header.len());
    for ((k, row), p) in x.chunks(names.len()).enumerate().zip(&pred) {
        line.clear();
        line.extend_from_slice(row);
        if let Some(col) = truth {
            line.push(table.row(k)[col]);
        }
        line.push(*p);
        w.write_row(&line).map_err(write_err)?;
    }
    String::from_utf8(w.into_inner()).map_err(|e| AnfisError::Data(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Train {
        #[command(flatten)]
        args: TrainArgs,
    }

    #[derive(Parser)]
    struct Eval {
        #[command(flatten)]
        args: EvalArgs,
    }

    #[test]
    fn train_then_eval_round_trip_through_files() {
        let dir = std::env::temp_dir().join(format!("anfis-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let data = dir.join("ref.csv");
        let mut csv = String::from("fy,fz,C\n");
        for i in 0..12 {
            for k in 0..10 {
                let (fy, fz) = (1.0 + 0.5 * f64::from(i), 2.0 + 0.4 * f64::from(k));
                csv.push_str(&format!("{fy},{fz},{}\n", 2.0 * fy - fz + 0.1 * fy * fz));
            }
        }
        std::fs::write(&data, csv).unwrap();
        let fis = dir.join("fis.json");
        let t = Train::try_parse_from([
            "train",
            data.to_str().unwrap(),
            "--output",
            "C",
            "--rules",
            "paired",
            "--epochs",
            "4",
            "--out",
            fis.to_str().unwrap(),
        ])
        .unwrap();
        assert_eq!(
            (t.args.mfs.clone(), t.args.split, t.args.seed),
            (vec![3], 0.8, 1)
        );
        run_train(&t.args).unwrap();
        let model = Anfis::load(&fis).unwrap();
        assert_eq!(model.input_names(), vec!["fy", "fz"]);
        assert_eq!(model.rules.len(), 3);
        let pred = dir.join("pred.csv");
        let e = Eval::try_parse_from([
            "eval",
            fis.to_str().unwrap(),
            data.to_str().unwrap(),
            "--out",
            pred.to_str().unwrap(),
        ])
        .unwrap();
        run_eval(&e.args).unwrap();
        let out = Table::read_csv(&pred).unwrap();
        assert_eq!(out.columns, vec!["fy", "fz", "C", "C_pred"]);
        assert_eq!(out.rows().len(), 120);
        let row = out.row(17);
        assert_eq!(model.predict(&row[..2]), Some(row[3]));
        // user errors come back as messages, not panics
        let mut bad = t.args.clone();
        bad.output = "nope".into();
        assert!(run_train(&bad).unwrap_err().to_string().contains("nope"));
        assert!(
            Train::try_parse_from([
                "train", "x.csv", "--output", "C", "--check", "c.csv", "--split", "0.5"
            ])
            .is_err()
        );
        assert!(
            Train::try_parse_from(["train", "x.csv", "--output", "C", "--mf", "sigmoid"]).is_err()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
