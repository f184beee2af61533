#!/usr/bin/env bash
# CI for the Python module (sim/python): run from the repository's root.
#
#   bash sim/python/ci.sh
#
# Formats and lints the crate (it is its own Cargo workspace, so the workspace's
# `cargo fmt --all` and `cargo clippy --workspace` do not see it), installs the module with
# `python -m pip install ./sim/python` into a virtualenv under target/, builds the command
# line the tests compare against, and runs the pytest suite. Any failure, including a
# missing tool (python3, its venv module, cargo, rustfmt, clippy), stops it with a non-zero
# status: nothing is skipped (CI=true is set for the tests).
#
# The command line compared against is $KANESIM_BIN when set (e.g. target/release/kanesim
# after `cargo build --release -p kanesim`); otherwise this crate's `kanesim-reference-cli`,
# the same `main` as the `kanesim` binary, linked from the module's own release build (the
# module's numpy dependency changes a feature of a crate the simulator uses, so the
# workspace's release build cannot be shared, and a second one would double the time).
#
# Environment: KANESIM_BIN (above); CARGO_TARGET_DIR (default target/python: this
# workspace's builds); PYTHON (default python3), the interpreter the virtualenv is made from.
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$PWD"
export CI="${CI:-true}"
# No __pycache__ folders in the checkout.
export PYTHONDONTWRITEBYTECODE=1
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target/python}"
python="${PYTHON:-python3}"
venv="$root/target/python-ci-venv"
started=$(date +%s)
step() { echo "== sim/python/ci.sh: $* ($(($(date +%s) - started)) s)"; }

for tool in "$python" cargo rustc; do
    command -v "$tool" >/dev/null || { echo "sim/python/ci.sh: $tool is missing" >&2; exit 1; }
done
cargo fmt --version >/dev/null || { echo "sim/python/ci.sh: rustfmt is missing (rustup component add rustfmt)" >&2; exit 1; }
cargo clippy --version >/dev/null || { echo "sim/python/ci.sh: clippy is missing (rustup component add clippy)" >&2; exit 1; }

step "virtualenv $venv"
if [[ ! -x "$venv/bin/python" ]]; then
    "$python" -m venv "$venv" || { echo "sim/python/ci.sh: '$python -m venv' failed (Debian: apt-get install python3-venv)" >&2; exit 1; }
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    "maturin==1.16.0" "numpy==2.4.6" "pytest==9.2.0"
# PyO3's build script asks this interpreter for the Python it builds against; maturin's
# build backend runs the venv's `maturin`.
export PYO3_PYTHON="$venv/bin/python"
export PATH="$venv/bin:$PATH"

step "cargo fmt --check"
cargo fmt --manifest-path sim/python/Cargo.toml --check

step "python -m pip install ./sim/python"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps \
    --no-build-isolation ./sim/python

step "cargo clippy -D warnings"
cargo clippy --manifest-path sim/python/Cargo.toml --release --all-targets -- -D warnings

if [[ -z "${KANESIM_BIN:-}" ]]; then
    step "the command line to compare with: kanesim-reference-cli"
    cargo build --manifest-path sim/python/Cargo.toml --release --bin kanesim-reference-cli
    export KANESIM_BIN="$CARGO_TARGET_DIR/release/kanesim-reference-cli"
fi
[[ -x "$KANESIM_BIN" ]] || { echo "sim/python/ci.sh: KANESIM_BIN=$KANESIM_BIN is not an executable" >&2; exit 1; }

step "pytest"
"$venv/bin/python" -m pytest sim/python/tests -q -p no:cacheprovider
step "done"
