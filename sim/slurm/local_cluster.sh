#!/usr/bin/env bash
# A throwaway single-node Slurm cluster on this machine, for tests and for trying
# isolation_table.sh without a real cluster.
#
#   local_cluster.sh start DIR   bring it up; everything (config, munge key, state,
#                                spool, logs, pid files) lives under DIR
#   local_cluster.sh stop DIR    bring it down (idempotent; keeps DIR for its logs)
#   local_cluster.sh env DIR     print the `export SLURM_CONF=...` line for DIR
#
# Needs root and Debian's slurm-wlm (slurmctld, slurmd, the client commands and munge).
# One node, named after `hostname -s`, with the CPU layout and memory `slurmd -C`
# reports; no cgroups (proctrack/linuxproc, task/none); no accounting database.
# The daemons bind to 127.0.0.1 on a free port pair, so several clusters (say, two test
# runs) can coexist. Clients find the cluster through SLURM_CONF=DIR/etc/slurm.conf.
#
# Environment: LOCAL_CLUSTER_TIMEOUT  seconds to wait for the node to be idle (60).
set -euo pipefail

usage() {
    echo "usage: $0 start|stop|env DIR" >&2
    exit 2
}

[[ $# -eq 2 ]] || usage
cmd=$1
dir=$2
timeout=${LOCAL_CLUSTER_TIMEOUT:-60}

log() { echo "local_cluster: $*" >&2; }
die() {
    log "error: $*"
    exit 1
}

# The absolute form of DIR (it need not exist yet).
abs_dir() {
    case $1 in
    /*) printf '%s\n' "$1" ;;
    *) printf '%s/%s\n' "$PWD" "$1" ;;
    esac
}

dir=$(abs_dir "$dir")
conf=$dir/etc/slurm.conf

# Is the process in pid file $1 alive and named $2 (so a recycled pid is left alone)?
pid_alive() {
    local pidfile=$1 name=$2 pid comm
    [[ -s $pidfile ]] || return 1
    pid=$(<"$pidfile")
    [[ $pid =~ ^[0-9]+$ ]] || return 1
    comm=$(cat "/proc/$pid/comm" 2>/dev/null) || return 1
    [[ $comm == "$name" ]] || return 1
    # A zombie has exited; init has yet to reap it.
    [[ $(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null) != Z ]]
}

# Stop the daemon in pid file $1 named $2: TERM, up to 10 s, then KILL.
stop_daemon() {
    local pidfile=$1 name=$2 pid i
    if ! pid_alive "$pidfile" "$name"; then
        rm -f "$pidfile"
        return 0
    fi
    pid=$(<"$pidfile")
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 100; i++)); do
        pid_alive "$pidfile" "$name" || break
        sleep 0.1
    done
    if pid_alive "$pidfile" "$name"; then
        log "$name ($pid) ignored SIGTERM; killing it"
        kill -KILL "$pid" 2>/dev/null || true
        sleep 0.2
    fi
    rm -f "$pidfile"
    log "stopped $name ($pid)"
}

# slurmstepd processes started by this cluster's slurmd (their environment carries our
# SLURM_CONF); normally gone once the jobs are cancelled, this catches stragglers.
kill_stepds() {
    local p pid
    for p in /proc/[0-9]*; do
        pid=${p#/proc/}
        [[ $(cat "$p/comm" 2>/dev/null) == slurmstepd ]] || continue
        if { tr '\0' '\n' <"$p/environ"; } 2>/dev/null | grep -qxF "SLURM_CONF=$conf"; then
            log "killing leftover slurmstepd ($pid)"
            kill -KILL "$pid" 2>/dev/null || true
        fi
    done
}

stop() {
    if [[ ! -d $dir ]]; then
        log "nothing to stop: $dir does not exist"
        return 0
    fi
    export SLURM_CONF=$conf
    if pid_alive "$dir/run/slurmctld.pid" slurmctld; then
        # Cancel every job of this cluster so slurmd's steps end before slurmd does.
        scancel --partition=local >/dev/null 2>&1 || true
        local i
        for ((i = 0; i < 50; i++)); do
            [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
            sleep 0.2
        done
    fi
    stop_daemon "$dir/run/slurmd.pid" slurmd
    stop_daemon "$dir/run/slurmctld.pid" slurmctld
    kill_stepds
    stop_daemon "$dir/run/munged.pid" munged
    log "down; logs are in $dir/log"
}

port_busy() {
    ss -Hltn "sport = :$1" 2>/dev/null | grep -q . && return 0
    # Also taken if anything answers (covers a missing or unhelpful ss).
    (: </dev/tcp/127.0.0.1/"$1") 2>/dev/null
}

# Two free consecutive ports, for slurmctld and slurmd.
pick_ports() {
    local base i p
    base=$((20000 + (RANDOM % 4000) * 2))
    for ((i = 0; i < 200; i++)); do
        p=$((base + 2 * i))
        if ! port_busy "$p" && ! port_busy "$((p + 1))"; then
            echo "$p"
            return 0
        fi
    done
    die "no free port pair found near $base"
}

show_logs() {
    local f
    for f in "$dir"/log/*; do
        [[ -f $f ]] || continue
        echo "----- tail of $f -----" >&2
        tail -n 30 "$f" >&2
    done
}

fail_start() {
    log "error: $*"
    show_logs
    stop
    exit 1
}

start() {
    [[ $(id -u) -eq 0 ]] || die "must run as root (slurmd and munged run as root here)"
    local tool
    for tool in munged munge unmunge slurmctld slurmd sinfo sbatch squeue scancel scontrol; do
        command -v "$tool" >/dev/null || die "$tool not found (apt-get install slurm-wlm)"
    done
    # A second start on the same DIR replaces the first cluster.
    stop 2>/dev/null
    local t0=$SECONDS
    mkdir -p "$dir"/{etc,key,run,log,state,spool}
    # munged wants its socket directory reachable by all and its key private.
    chmod 755 "$dir" "$dir"/{etc,run,log}
    chmod 700 "$dir"/{key,state,spool}
    rm -f "$dir"/log/*

    local key=$dir/key/munge.key sock=$dir/run/munge.socket
    if [[ ! -s $key ]]; then
        dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
        chmod 400 "$key"
    fi
    # --force: DIR may sit below a private (0700) temp dir, which munged otherwise
    # refuses; only root uses this cluster, so that is harmless.
    munged --force --key-file="$key" --socket="$sock" --pid-file="$dir/run/munged.pid" \
        --log-file="$dir/log/munged.log" --seed-file="$dir/key/munged.seed" \
        2>>"$dir/log/munged.log" || fail_start "munged did not start"
    local i
    for ((i = 0; i < 50; i++)); do
        munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 && break
        sleep 0.1
    done
    munge -n -S "$sock" | unmunge -S "$sock" >/dev/null || fail_start "munge does not answer on $sock"

    local node ports hw
    node=$(hostname -s)
    ports=$(pick_ports)
    # CPU layout and memory exactly as slurmd will find them, else the node is INVAL.
    hw=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')
    [[ $hw == *CPUs=* ]] || fail_start "slurmd -C gave no hardware line"
    : >"$dir/etc/plugstack.conf"
    cat >"$conf" <<EOF
# Written by sim/slurm/local_cluster.sh: a throwaway single-node cluster.
ClusterName=kanesim-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ports
SlurmdPort=$((ports + 1))
# Bind to 127.0.0.1 rather than to every address.
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
PlugStackConfig=$dir/etc/plugstack.conf
MailProg=/bin/true
# No cgroups: track processes through /proc, bind no tasks.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdTimeout=30
# Finished jobs are forgotten after 4 s (default 300). Below 5 s, sbatch --wait polls
# every 2 s instead of backing off to 8 s and more.
MinJobAge=4
# Start jobs as soon as the background loop sees them (default: up to 3 s later).
SchedulerParameters=batch_sched_delay=0
NodeName=$node NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF=$conf
    slurmctld -c -f "$conf" >>"$dir/log/slurmctld.stderr" 2>&1 ||
        fail_start "slurmctld did not start"
    slurmd -f "$conf" -N "$node" >>"$dir/log/slurmd.stderr" 2>&1 ||
        fail_start "slurmd did not start"

    local state=""
    while ((SECONDS - t0 < timeout)); do
        state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
        [[ $state == idle ]] && break
        pid_alive "$dir/run/slurmctld.pid" slurmctld || [[ $((SECONDS - t0)) -lt 5 ]] ||
            fail_start "slurmctld died"
        sleep 0.5
    done
    [[ $state == idle ]] ||
        fail_start "node $node not idle after ${timeout}s (state: '${state:-none}')"
    log "up in $((SECONDS - t0))s: node $node idle, slurmctld on 127.0.0.1:$ports"
    log "logs are in $dir/log"
    echo "export SLURM_CONF=$conf"
}

case $cmd in
start) start ;;
stop) stop ;;
env) echo "export SLURM_CONF=$conf" ;;
*) usage ;;
esac
