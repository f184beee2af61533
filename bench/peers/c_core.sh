#!/usr/bin/env bash
# The C-to-C benchmark (BENCHMARKS.md): PyDy's generated C core against kanesim's
# generated code on the n-link pendulum on a cart, both called from one C program, plus
# PyDy's right-hand side as a user calls it from Python.
#
# Usage: bench/peers/c_core.sh OUT_DIR [N ...]        default N: 3 8
# Needs bench/.venv with sympy, pydy, cython and numpy (bench/peers/install.sh), gcc.
# Writes OUT_DIR/pydy.jsonl (PyDy as a user calls it, one line per N) and
# OUT_DIR/c_core.jsonl (the C-to-C timings and checks, one line per N); exits non-zero if
# the two tools' udot differ by more than 1e-12 at the test point.
# Environment: NICE (default 0) for the timed runs; CABI_TARGET_DIR (default
# target/peers-cabi) for the C-ABI build of kanesim's generated code.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$(dirname "$here")")"
out="${1:?usage: c_core.sh OUT_DIR [N ...]}"
shift
if [[ $# -eq 0 ]]; then
    set -- 3 8
fi
nice_level="${NICE:-0}"
py="$root/bench/.venv/bin/python"
mkdir -p "$out/peers/models"
out="$(cd "$out" && pwd)"
work="$out/peers"

python3 "$here/pendulum_cart_mdl.py" "$work/models" "$@"
(cd "$work" && nice -n "$nice_level" "$py" "$here/pydy_peer.py" "$work" "$@") | tee "$out/pydy.jsonl"

target="${CABI_TARGET_DIR:-$root/target/peers-cabi}"
KANESIM_MODELS_DIR="$work/models" cargo build --release --quiet \
    --manifest-path "$root/generated/cabi/Cargo.toml" --target-dir "$target"
lib="$target/release/libkanesim_cabi.a"

: >"$out/c_core.jsonl"
for n in "$@"; do
    # PyDy's C with the flags Python builds its extensions with (sysconfig's OPT), in its
    # own object so that the driver calls it like kanesim's, without inlining.
    gcc -O3 -fwrapv -c "$work/pydy_pc_$n.c" -o "$work/pydy_pc_$n.o"
    gcc -O3 -std=c11 -D_POSIX_C_SOURCE=199309L -ffp-contract=off -fno-tree-vectorize \
        -fno-tree-slp-vectorize -DPC_N="$n" -DPOINT_H="\"point_$n.h\"" -I"$work" "$here/c_core.c" "$work/pydy_pc_$n.o" \
        "$lib" -lm -lpthread -ldl -o "$work/c_core_$n"
    nice -n "$nice_level" "$work/c_core_$n" | tee -a "$out/c_core.jsonl"
done
