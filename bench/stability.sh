#!/usr/bin/env bash
# The Calibre 3 studies' speed, measured side by side in one run:
#   - `kanesim study vibration` end to end, three times (median), and whether the runs
#     wrote the same bytes;
#   - one 15 x 15 stability map (inertia_imbalance_paper_literal, the slowest: many points have no
#     periodic orbit, so the shooting runs to its limit) on 2 threads, whole, and as two
#     shares merged (the merged bytes must equal the whole map's);
#   - `kanesim study stability` with its defaults (six 7 x 7 maps).
# Usage: bench/stability.sh [OUT_DIR]   (from the root of a checkout; builds the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/bench-stability}
mkdir -p "$out"
cargo build --release -q --bin kanesim
bin=target/release/kanesim
. bench/timing.sh
echo "load before: $(cut -d' ' -f1 /proc/loadavg)"
runs=()
for k in 1 2 3; do
    runs+=("$(secs "$bin" study vibration --threads 2 --out "$out/vibration_$k")")
done
echo "study vibration, 2 threads: ${runs[*]} s; median $(median3 "${runs[@]}") s"
diff -r -q "$out/vibration_1" "$out/vibration_2" >/dev/null && echo "study vibration: identical bytes across runs"
map=$(secs "$bin" stability map inertia_imbalance_paper_literal --points 15 --threads 2 --out "$out/map15.json")
echo "stability map inertia_imbalance_paper_literal, 15 x 15 = 225 points, 2 threads: $map s"
a=$(secs "$bin" stability map inertia_imbalance_paper_literal --points 15 --threads 1 --shard 1/2 --out "$out/map15_p1.json")
b=$(secs "$bin" stability map inertia_imbalance_paper_literal --points 15 --threads 1 --shard 2/2 --out "$out/map15_p2.json")
"$bin" stability merge "$out/map15_p1.json" "$out/map15_p2.json" --out "$out/map15_merged.json"
echo "two shares on 1 thread each: $a s and $b s"
cmp -s "$out/map15.json" "$out/map15_merged.json" && echo "merged shares: identical bytes to the whole map"
st=$(secs "$bin" study stability --threads 2 --out "$out/stability")
echo "study stability (six 7 x 7 maps), 2 threads: $st s"
echo "load after: $(cut -d' ' -f1 /proc/loadavg)"
