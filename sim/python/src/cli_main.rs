//! The `kanesim` command line built in this workspace (`kanesim-reference-cli`): the same
//! `main` as the `kanesim` binary (sim/kanesim/src/main.rs), linked from the same release
//! build of the simulator as the Python module, so that `ci.sh` compares the module with
//! the command line without a second release build of the simulator (the module's numpy
//! dependency changes a feature of a shared crate, so the workspace's build cannot be
//! reused). Set `KANESIM_BIN` to compare with another build of `kanesim` instead.

fn main() -> std::process::ExitCode {
    sim::cli::main(generated::REGISTRY)
}
