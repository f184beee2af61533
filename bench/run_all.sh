#!/usr/bin/env bash
# One benchmark run for BENCHMARKS.md: the machine, the load, the commit, then the five
# criterion benches (derivation, right-hand side, calibre3 simulation, solve, ANFIS), the
# peers in the same run (sympy KanesMethod; PyDy's generated C core against kanesim's
# generated code from one C driver, and PyDy's right-hand side as a user calls it, also
# against kanesim's from Python, bench/python_rhs.py;
# anfis-toolbox on Jang's Example 4), kanesim's CSE'd equations counted with sympy's
# count_ops, and the Markdown tables of the medians of THIS run (tables.md, peers.md).
#
# Usage (from anywhere):  bench/run_all.sh [OUT_DIR]      default OUT_DIR: bench/results
# Environment:
#   NICE=-10   run the measurements at that nice level (root only; default 0). On a shared
#              machine this keeps other processes from taking the benchmark's core.
#   SYMPY_NS="1 2 4 8 16"  link counts for sympy (default: 1 2 4 8 16 32, capped by CAP)
#   CAP=120    seconds allowed per sympy link count (bench/run_sympy.sh)
#   ANFIS_REPEATS=3  anfis-toolbox's 500-epoch runs (about 10 s each on a quiet machine)
#   KANESIM_COMMIT  the commit to record when the tree is not a git checkout
#   CARGO_TARGET_DIR  as usual; criterion's output goes to $OUT_DIR/criterion
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
out="${1:-$here/results}"
nice_level="${NICE:-0}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
rm -rf "$out/criterion" "$out/cse_dump"
mkdir -p "$out/criterion" "$out/cse_dump"
cd "$root"

{
    echo "date: $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    echo "commit: ${KANESIM_COMMIT:-$(git rev-parse HEAD 2>/dev/null || echo unknown)}"
    echo "nproc: $(nproc)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
    echo "rustc: $(rustc --version)"
    echo "nice: $nice_level"
} | tee "$out/machine.txt"

load() { echo "load $1: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt"; }

"$here/peers/install.sh"
cargo bench -p codegen --bench derive --no-run
cargo bench -p kanesim --bench rhs --bench simulate --bench solve --no-run
cargo bench -p sim --bench anfis --no-run

export CRITERION_HOME="$out/criterion"
load "before derive"
KANESIM_CSE_DUMP="$out/cse_dump" nice -n "$nice_level" cargo bench -p codegen --bench derive | tee "$out/derive.txt"
load "before rhs"
nice -n "$nice_level" cargo bench -p kanesim --bench rhs | tee "$out/rhs.txt"
load "before simulate"
nice -n "$nice_level" cargo bench -p kanesim --bench simulate | tee "$out/simulate.txt"
load "before solve"
nice -n "$nice_level" cargo bench -p kanesim --bench solve | tee "$out/solve.txt"
load "before anfis"
nice -n "$nice_level" cargo bench -p sim --bench anfis -- anfis_full_run | tee "$out/anfis.txt"
load "before anfis-toolbox"
OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 nice -n "$nice_level" "$here/.venv/bin/python" \
    "$here/peers/anfis_peer.py" "${ANFIS_REPEATS:-3}" | tee "$out/anfis_peer.json"
load "before pydy"
NICE="$nice_level" "$here/peers/c_core.sh" "$out" 3 8
load "before python"
# kanesim from Python (bench/python_rhs.py): Model.rhs and rhs_batch against PyDy's rhs, and
# calibre3's simulation against the command line's; the module goes into bench/.venv.
cargo build --release -p kanesim
CARGO_TARGET_DIR="$root/target/python" "$here/.venv/bin/python" -m pip install --quiet \
    --disable-pip-version-check "$root/sim/python"
nice -n "$nice_level" "$here/.venv/bin/python" "$here/python_rhs.py" \
    "${CARGO_TARGET_DIR:-$root/target}/release/kanesim" | tee "$out/python.json"
load "before sympy"
# shellcheck disable=SC2086
nice -n "$nice_level" "$here/run_sympy.sh" ${SYMPY_NS:-1 2 4 8 16 32} 2>"$out/sympy_notes.txt" | tee "$out/sympy.jsonl"
cat "$out/sympy_notes.txt"
load "after sympy"
"$here/.venv/bin/python" "$here/count_kanesim_ops.py" "$out"/cse_dump/*.txt | tee "$out/kanesim_ops_sympy_measure.jsonl"

python3 "$here/criterion_medians.py" --criterion "$out/criterion" --sympy "$out/sympy.jsonl" \
    --derive-log "$out/derive.txt" --kanesim-sympy-ops "$out/kanesim_ops_sympy_measure.jsonl" | tee "$out/tables.md"
python3 "$here/peers/tables.py" "$out" | tee "$out/peers.md"
