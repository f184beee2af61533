# Timing helpers the bench scripts source (`. bench/timing.sh`).
# secs CMD...: wall time of CMD in seconds (its output discarded; a failure stops the script).
secs() {
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc
}
# median3 A B C: the median of three numbers.
median3() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
