#!/usr/bin/env bash
# The isolation study's speed targets, measured side by side in one run:
#   - the 900-cell steady-state reference table with 13 candidates and no refinement
#     (11,700 steady responses, each two platform runs of 0.5 s: the forced run from the
#     equilibrium and the run on the orbit) on 2 threads, three times (median), and once
#     on 1 thread (responses per second per core);
#   - the same table from rest (11,700 runs of 2 s), once, side by side;
#   - the default table (13 candidates + 6 golden-section evaluations per cell);
#   - `kanesim study isolation` end to end, twice (median), and whether the two runs
#     wrote the same bytes.
# Usage: bench/isolation.sh [OUT_DIR]   (from the root of a checkout; builds the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/bench-isolation}
mkdir -p "$out"
cargo build --release -q --bin kanesim
bin=target/release/kanesim
. bench/timing.sh
echo "load before: $(cut -d' ' -f1 /proc/loadavg)"
runs=()
for k in 1 2 3; do
    runs+=("$(secs "$bin" isolation table --refine 0 --threads 2 --out "$out/table_scan_$k.json")")
done
med=$(median3 "${runs[@]}")
echo "steady table, 13 candidates, 2 threads: ${runs[*]} s; median $med s; $(echo "11700 / $med / 2" | bc) responses/s per core"
one=$(secs "$bin" isolation table --refine 0 --threads 1 --out "$out/table_scan_1thread.json")
echo "steady table, 13 candidates, 1 thread: $one s; $(echo "11700 / $one" | bc) responses/s on one core"
rest=$(secs "$bin" isolation table --refine 0 --threads 2 --response from-rest --out "$out/table_rest.json")
echo "table from rest (2 s runs), 13 candidates, 2 threads: $rest s"
cmp -s "$out/table_scan_1.json" "$out/table_scan_1thread.json" && echo "1 and 2 threads: identical bytes"
full=$(secs "$bin" isolation table --threads 2 --out "$out/table_default.json")
echo "default steady table (13 + 6 per cell, 17,100 responses), 2 threads: $full s"
s1=$(secs "$bin" study isolation --out "$out/study1")
s2=$(secs "$bin" study isolation --out "$out/study2")
echo "study isolation end to end: $s1 s, $s2 s"
if diff -rq "$out/study1" "$out/study2" >/dev/null; then echo "the two studies wrote identical files"; else echo "the two studies DIFFER"; fi
echo "load after: $(cut -d' ' -f1 /proc/loadavg)"
