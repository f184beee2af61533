//! The `kanesim` binary: the simulator (`sim::cli`, see `docs/CLI.md`) with the models
//! compiled from `models/*.mdl` (the `generated` crate). It is all this package holds, so
//! that editing a model rebuilds the generated code and this file, not the simulator.

fn main() -> std::process::ExitCode {
    sim::cli::main(generated::REGISTRY)
}
