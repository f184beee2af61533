//! The `kanesim` binary: the simulator (`sim::cli`, see `docs/CLI.md`) with the models
//! compiled from `models/*.mdl` (the `generated` crate). It is all this package holds, so
//! that editing a model rebuilds the generated code and this file, not the simulator.

/// Asks whether stdout is open before Rust's runtime reopens a closed one on
/// `/dev/null` (see `sim::io::stdio`): a constructor runs before the runtime starts.
#[cfg(target_os = "linux")]
#[allow(unsafe_code)] // a link section: the function it names is safe Rust
#[used]
#[unsafe(link_section = ".init_array")]
static RECORD_STDOUT: extern "C" fn() = sim::io::stdio::record_stdout_at_start;

fn main() -> std::process::ExitCode {
    sim::cli::main(generated::REGISTRY)
}
