//! Probes for the outside programs the integration tests run (Octave, sympy), so that a test
//! whose program is missing shows as ignored (see `kanesim-test-tools`).

fn main() {
    let manifest =
        std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    kanesim_test_tools::declare(
        &[
            kanesim_test_tools::Tool::Octave,
            kanesim_test_tools::Tool::Sympy,
        ],
        &manifest.join(".."),
    );
}
