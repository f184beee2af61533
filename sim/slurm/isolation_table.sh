#!/usr/bin/env bash
# Compute the isolation table on a Slurm cluster: a job array of N shards, then one
# merge job that runs once every shard succeeded.
#
#   isolation_table.sh --shards N --out TABLE.json [--kanesim PATH] [--workdir DIR]
#                      [--sbatch-opt OPT]... [--wait] [-- EXTRA TABLE ARGS...]
#
# Task K (1..=N) runs  KANESIM isolation table --shard K/N --out WORKDIR/parts/part_K.json EXTRA...
# the merge job runs   KANESIM isolation merge WORKDIR/parts/part_1.json ... part_N.json --out TABLE.json
# (parts in shard order) under --dependency=afterok:<array job>. The job scripts are
# written to WORKDIR (table_task.sbatch, merge.sbatch), logs to WORKDIR/logs, each job's
# exit status to WORKDIR/status. WORKDIR, TABLE.json's folder and KANESIM must be
# visible to the compute nodes at the same paths (a shared file system).
#
#   --kanesim PATH   the kanesim binary (default: `kanesim` on PATH)
#   --workdir DIR    default: TABLE.json's path without .json, plus .slurm
#   --sbatch-opt OPT passed to both sbatch calls (e.g. --sbatch-opt=--partition=short);
#                    SBATCH_* environment variables work too
#   --wait           block until the merge job ends; exit non-zero, printing the
#                    failing jobs' logs, if any job failed
set -euo pipefail

prog=${0##*/}
usage() {
    sed -n '2,20s/^# \{0,1\}//p' "$0" >&2
    exit 2
}
die() {
    echo "$prog: error: $*" >&2
    exit 1
}

shards="" out="" kanesim=kanesim workdir="" wait=0
sbatch_opts=() extra=()
while [[ $# -gt 0 ]]; do
    case $1 in
    --shards) shards=${2-}; shift 2 || usage ;;
    --shards=*) shards=${1#*=}; shift ;;
    --out) out=${2-}; shift 2 || usage ;;
    --out=*) out=${1#*=}; shift ;;
    --kanesim) kanesim=${2-}; shift 2 || usage ;;
    --kanesim=*) kanesim=${1#*=}; shift ;;
    --workdir) workdir=${2-}; shift 2 || usage ;;
    --workdir=*) workdir=${1#*=}; shift ;;
    --sbatch-opt) sbatch_opts+=("${2-}"); shift 2 || usage ;;
    --sbatch-opt=*) sbatch_opts+=("${1#*=}"); shift ;;
    --wait) wait=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h | --help) usage ;;
    *) echo "$prog: unknown argument: $1" >&2; usage ;;
    esac
done

[[ $shards =~ ^[1-9][0-9]*$ ]] || die "--shards wants a positive integer, got '${shards}'"
[[ -n $out ]] || die "--out TABLE.json is required"
command -v sbatch >/dev/null || die "sbatch not found: is this a Slurm login node?"

# Absolute path of $1, whose parent folder is created if need be.
abs_path() {
    local d
    d=$(dirname -- "$1")
    mkdir -p -- "$d"
    printf '%s/%s\n' "$(cd -- "$d" && pwd -P)" "$(basename -- "$1")"
}

out=$(abs_path "$out")
[[ -n $workdir ]] || workdir=${out%.json}.slurm
mkdir -p -- "$workdir"
workdir=$(cd -- "$workdir" && pwd -P)
if [[ $kanesim == */* ]]; then
    kanesim=$(abs_path "$kanesim")
else
    kanesim=$(command -v -- "$kanesim") || die "kanesim not found on PATH (use --kanesim)"
fi
[[ -x $kanesim ]] || die "$kanesim is not executable"

mkdir -p -- "$workdir"/{parts,logs,status}
# Leftovers of an earlier run would be mistaken for this run's results.
rm -f -- "$workdir"/parts/part_*.json "$workdir"/status/*.rc "$workdir"/logs/*.log

q() { printf '%q' "$1"; }
extra_q=""
for a in ${extra[@]+"${extra[@]}"}; do extra_q+=" $(q "$a")"; done
opts_q=""
for a in ${sbatch_opts[@]+"${sbatch_opts[@]}"}; do opts_q+=" $(q "$a")"; done
parts_q=""
for ((k = 1; k <= shards; k++)); do parts_q+=" $(q "$workdir/parts/part_$k.json")"; done

task_script=$workdir/table_task.sbatch
merge_script=$workdir/merge.sbatch
task_script_q=$(q "$task_script")

cat >"$task_script" <<EOF
#!/usr/bin/env bash
# One shard of the isolation table: array task K of 1..$shards.
# Submitted by $prog as:
#   sbatch --array=1-$shards --job-name=isolation-table \\
#          --chdir=$(q "$workdir") --output=$(q "$workdir")/logs/part_%a.log$opts_q \\
#          $task_script_q
set -uo pipefail
k=\${SLURM_ARRAY_TASK_ID:?not a Slurm array task}
echo "shard \$k/$shards on \$(hostname) (job \${SLURM_JOB_ID-?})"
rc=0
$(q "$kanesim") isolation table --shard "\$k/$shards" --out $(q "$workdir")/parts/"part_\$k.json"$extra_q || rc=\$?
echo "\$rc" >$(q "$workdir")/status/"part_\$k.rc"
echo "shard \$k/$shards exited \$rc"
exit "\$rc"
EOF

cat >"$merge_script" <<EOF
#!/usr/bin/env bash
# Merge the $shards shards of the isolation table into $(q "$out").
# Submitted by $prog with --dependency=afterok:<the table array job> --kill-on-invalid-dep=yes.
set -uo pipefail
rc=0
$(q "$kanesim") isolation merge$parts_q --out $(q "$out") || rc=\$?
echo "\$rc" >$(q "$workdir")/status/merge.rc
echo "merge exited \$rc (output: $(q "$out"))"
exit "\$rc"
EOF
chmod +x "$task_script" "$merge_script"

array_id=$(sbatch --parsable --array="1-$shards" --job-name=isolation-table \
    --chdir="$workdir" --output="$workdir/logs/part_%a.log" ${sbatch_opts[@]+"${sbatch_opts[@]}"} "$task_script")
array_id=${array_id%%;*}
[[ $array_id =~ ^[0-9]+$ ]] || die "sbatch gave no job id: '$array_id'"
echo "$prog: submitted table array job $array_id ($shards tasks); logs in $workdir/logs"

merge_args=(--parsable --job-name=isolation-merge --chdir="$workdir" --output="$workdir/logs/merge.log"
    --dependency="afterok:$array_id" --kill-on-invalid-dep=yes)
if [[ $wait -eq 0 ]]; then
    merge_id=$(sbatch "${merge_args[@]}" ${sbatch_opts[@]+"${sbatch_opts[@]}"} "$merge_script")
    echo "$prog: submitted merge job ${merge_id%%;*} (after array job $array_id); it writes $out"
    echo "$prog: watch with: squeue -j $array_id,${merge_id%%;*}"
    exit 0
fi

echo "$prog: submitting the merge job and waiting for it"
merge_rc=0
sbatch --wait "${merge_args[@]}" ${sbatch_opts[@]+"${sbatch_opts[@]}"} "$merge_script" >/dev/null ||
    merge_rc=$?

# sbatch --wait exits 0 for a job cancelled by its dependency, so success is what the
# merge script recorded of its own exit status.
if [[ $(cat "$workdir/status/merge.rc" 2>/dev/null) == 0 ]]; then
    [[ $merge_rc -eq 0 ]] || echo "$prog: warning: sbatch --wait exited $merge_rc" >&2
    echo "$prog: done: $out"
    exit 0
fi

# The merge was cancelled (a shard failed) or failed itself. Let the shards still
# running finish, so that the report below is complete.
if [[ -n $(squeue -h -j "$array_id" -o %i 2>/dev/null) ]]; then
    echo "$prog: the merge did not succeed; waiting for the rest of array job $array_id" \
        "(scancel $array_id to stop it)" >&2
fi
while [[ -n $(squeue -h -j "$array_id" -o %i 2>/dev/null) ]]; do sleep 2; done

failed=0
for ((k = 1; k <= shards; k++)); do
    rc_file=$workdir/status/part_$k.rc
    rc=$(cat "$rc_file" 2>/dev/null || echo "none")
    [[ $rc == 0 ]] && continue
    failed=$((failed + 1))
    if [[ $rc == none ]]; then
        echo "$prog: shard $k/$shards recorded no exit status (cancelled, timed out or killed?)" >&2
    else
        echo "$prog: shard $k/$shards exited $rc" >&2
    fi
    echo "----- $workdir/logs/part_$k.log -----" >&2
    cat "$workdir/logs/part_$k.log" >&2 2>/dev/null || echo "(no log)" >&2
done
if [[ $failed -eq 0 ]]; then
    echo "$prog: every shard succeeded but the merge job failed (merge status: $(cat "$workdir/status/merge.rc" 2>/dev/null || echo none))" >&2
    echo "----- $workdir/logs/merge.log -----" >&2
    cat "$workdir/logs/merge.log" >&2 2>/dev/null || echo "(no log)" >&2
else
    echo "$prog: $failed of $shards shards failed; the merge did not run, $out not (re)written" >&2
fi
exit 1
