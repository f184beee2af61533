//! The `kanesim` binary: see `sim::cli` and `docs/CLI.md`.

fn main() -> std::process::ExitCode {
    sim::cli::main()
}
