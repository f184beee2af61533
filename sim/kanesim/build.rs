//! Probes for the outside programs this package's tests run (FMPy, Slurm, Python,
//! Chromium), so that a test whose program is missing shows as ignored (see
//! `kanesim-test-tools`). The binary itself does not depend on the result.

fn main() {
    let manifest =
        std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    kanesim_test_tools::declare(
        &[
            kanesim_test_tools::Tool::Fmpy,
            kanesim_test_tools::Tool::Slurm,
            kanesim_test_tools::Tool::Python,
            kanesim_test_tools::Tool::Chromium,
        ],
        &manifest.join("../.."),
    );
}
