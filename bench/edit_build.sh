#!/usr/bin/env bash
# The edit → build loop: edit one parameter of models/calibre3.mdl, rebuild, restore.
# Times, side by side in one run (three edits each, median):
#   - `cargo build --release --bin kanesim` (the README's path) after the edit;
#   - `cargo test --workspace --no-run` (the test build) after the edit;
# and lists which crates each rebuild compiled (the simulator library must not be one).
# The model file is restored byte for byte afterwards, also on failure or Ctrl-C.
# Usage: bench/edit_build.sh   (from the root of a checkout)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/timing.sh
model=models/calibre3.mdl
backup=$(mktemp)
cp -p "$model" "$backup"
# A fresh modification time: restoring the old one would hide the change from cargo.
restore() { cp "$backup" "$model" && rm -f "$backup"; }
trap restore EXIT
# Edit k: the fuselage roll inertia 0.022 → 0.022k (k = 1, 2, 3), a value nothing else uses.
edit() { sed "s/^param Ixx_f = 0\.022 /param Ixx_f = 0.022$1 /" "$backup" >"$model"; grep -q "Ixx_f = 0.022$1 " "$model"; }
# compiled CMD...: the crates CMD compiled (from cargo's "Compiling" lines), one line.
compiled() { "$@" 2>&1 | sed -n 's/^ *Compiling \([^ ]*\) .*/\1/p' | sort | tr '\n' ' '; }
build=(cargo build --release --bin kanesim)
tests=(cargo test --workspace --no-run)
echo "load before: $(cut -d' ' -f1 /proc/loadavg)"
"${build[@]}" -q && "${tests[@]}" -q >/dev/null 2>&1   # warm: both up to date
b=() t=()
for k in 1 2 3; do
    edit "$k"
    b+=("$(secs "${build[@]}")")
    t+=("$(secs "${tests[@]}")")
done
edit 4
echo "release build compiles: $(compiled "${build[@]}")"
echo "test build compiles: $(compiled "${tests[@]}")"
echo "edit → cargo build --release --bin kanesim: ${b[*]} s; median $(median3 "${b[@]}") s"
echo "edit → cargo test --workspace --no-run: ${t[*]} s; median $(median3 "${t[@]}") s"
restore
trap - EXIT
"${build[@]}" -q
echo "load after: $(cut -d' ' -f1 /proc/loadavg)"
