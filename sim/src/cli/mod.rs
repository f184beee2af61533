//! The `kanesim` command line (reference: `docs/CLI.md`). One module per subcommand;
//! each returns a [`CliError`] for a user error, which `main` alone renders (`error: …`)
//! with exit status 1.

mod anfis;
mod animate;
mod campbell;
mod check;
mod common;
mod equations;
mod equilibrium;
mod error;
mod eval;
mod floquet;
mod fmu;
mod isolation;
mod linearize;
mod modes;
mod operating;
mod plot;
mod simulate;
mod stability;
mod study;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use anfis::AnfisCommand;
pub use common::{
    ModelArgs, check_out, finite, open_model, positive, print_stdout, within_cap, write_output,
};
pub use error::CliError;

/// kanesim: symbolic multibody equations (Kane's method) and a code-generated simulator.
#[derive(Debug, Parser)]
#[command(
    name = "kanesim",
    version,
    about = "Symbolic multibody equations (Kane's method) and a code-generated simulator"
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and validate a model; print a summary (or the IR with --json).
    Check(check::CheckArgs),
    /// Print the derived equations (Markdown with LaTeX, or the generated Rust).
    Equations(equations::EquationsArgs),
    /// Evaluate the equations at one state; JSON on stdout.
    Eval(eval::EvalArgs),
    /// Integrate from the initial state; CSV of coordinates, speeds and outputs.
    Simulate(simulate::SimulateArgs),
    /// The motion of a run in 3D: one self-contained HTML page (play, pause, time, speed).
    Animate(animate::AnimateArgs),
    /// Plot columns of a CSV file kanesim wrote (SVG or PNG), with the model's units.
    Plot(plot::PlotArgs),
    /// An operating point: a state where x' = 0 (Newton's method, symbolic Jacobian).
    Equilibrium(equilibrium::EquilibriumArgs),
    /// Linear state-space model A, B, C, D about an operating point.
    Linearize(linearize::LinearizeArgs),
    /// Eigen-analysis of A: frequencies, damping ratios, dominant states.
    Modes(modes::ModesArgs),
    /// Modal frequencies against a parameter (rotor speed), with the 1P, 2P, … lines.
    Campbell(campbell::CampbellArgs),
    /// Floquet stability of a time-periodic model over one period.
    Floquet(floquet::FloquetArgs),
    /// Export an FMI 2.0 FMU (Model Exchange and Co-Simulation) built from the generated code.
    Fmu(fmu::FmuArgs),
    /// The studies of the paper (the main job: `study vibration`).
    Study {
        /// Which study.
        #[command(subcommand)]
        command: study::StudyCommand,
    },
    /// The isolation study's reference table: compute (whole or a share) and merge.
    Isolation {
        /// The isolation subcommand.
        #[command(subcommand)]
        command: isolation::IsolationCommand,
    },
    /// The Calibre 3's stability maps: compute one (whole or a share) and merge.
    Stability {
        /// The stability subcommand.
        #[command(subcommand)]
        command: stability::StabilityCommand,
    },
    /// Adaptive neuro-fuzzy inference (ANFIS): train and evaluate.
    Anfis {
        /// The ANFIS subcommand.
        #[command(subcommand)]
        command: anfis::AnfisCommand,
    },
}

/// Parses the command line. Every option that takes one value accepts one that starts with
/// `-` (`--t-end -1e-3` is the value -0.001, refused by name later, not an unknown option).
pub fn parse_args<I, T>(args: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    use clap::{CommandFactory, FromArgMatches};
    let command = negative_values(Cli::command());
    let matches = command.try_get_matches_from(args)?;
    Cli::from_arg_matches(&matches)
}

fn negative_values(command: clap::Command) -> clap::Command {
    command
        .mut_args(|a| {
            // A list option (`--free a b`) ends at the next option, so it keeps clap's
            // rule; a coordinate name cannot start with `-` anyway.
            let list = a.get_num_args().is_some_and(|n| n.max_values() > 1);
            if a.get_action().takes_values() && !a.is_positional() && !list {
                a.allow_hyphen_values(true)
            } else {
                a
            }
        })
        .mut_subcommands(negative_values)
}

/// Runs the command line with `compiled` as the models compiled into the program (the
/// `generated` crate's registry); the `kanesim` binary's `main` calls this.
pub fn main(compiled: &'static [model_registry::CompiledModel]) -> ExitCode {
    crate::io::stdio::guard();
    crate::io::output::install_cleanup_handler();
    crate::model::install_compiled(compiled);
    let cli = match parse_args(std::env::args_os()) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 1 } else { 0 };
            // `--help` and `--version` are the output: a closed or failing stdout is an
            // error then; a usage error goes to stderr, where a failure is ignored.
            let printed = e.print();
            if code == 0 && (printed.is_err() || crate::io::stdio::stdout_closed()) {
                return ExitCode::from(1);
            }
            return ExitCode::from(code);
        }
    };
    let result = match &cli.command {
        Command::Check(a) => check::run(a),
        Command::Equations(a) => equations::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Animate(a) => animate::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Equilibrium(a) => equilibrium::run(a),
        Command::Linearize(a) => linearize::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Campbell(a) => campbell::run(a),
        Command::Floquet(a) => floquet::run(a),
        Command::Fmu(a) => fmu::run(a),
        Command::Study { command } => study::run(command),
        Command::Isolation { command } => isolation::run(command),
        Command::Stability { command } => stability::run(command),
        Command::Anfis { command } => anfis::run(command),
    };
    // An interrupt being handled decides the status (130), not what it made fail.
    crate::io::cleanup::wait_if_interrupted();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            crate::note!("{}", error.report().trim_end());
            ExitCode::from(1)
        }
    }
}
