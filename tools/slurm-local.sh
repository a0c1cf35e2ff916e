#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, to try the workflow's cluster path
# (docs/cluster.md, "Cluster"): munge, slurmctld and slurmd as root, one node on localhost with
# this machine's cores and memory, no accounting database.
#
#   tools/slurm-local.sh start    install what is missing (Debian packages), write the config,
#                                 start the daemons, wait until sinfo shows the node idle
#   tools/slurm-local.sh status   the daemons and sinfo
#   tools/slurm-local.sh stop     stop the daemons (no daemon left), keep the directory
#   tools/slurm-local.sh purge    stop, then remove the directory
#
# Every file it writes lives under one directory, $LEADERCELLS_SLURM_DIR (default
# /tmp/leadercells-slurm): slurm.conf, the munge key and socket, the daemons' state, spool,
# logs and pid files, and the job completion log (jobcomp.txt). The one file outside it is the
# symlink /etc/slurm/slurm.conf -> $DIR/slurm.conf, made at start and removed at stop: SLURM's
# commands find their config there, and SLURM_CONF cannot stand in for it, because Snakemake's
# job step executor clears every SLURM_* variable but the job's identity before its nested srun.
# A /etc/slurm/slurm.conf of another cluster is never replaced (start refuses). Ports:
# $LEADERCELLS_SLURM_PORT (slurmctld, default 6817) and the next one (slurmd).
#
# The container this project runs in has no systemd and no writable cgroups: the config uses
# proctrack/linuxproc and task/none. Without slurmdbd, sacct has nothing to read: Snakemake's
# SLURM executor must read job states with squeue (--slurm-status-command squeue), and
# MinJobAge keeps finished jobs visible to squeue for an hour so it sees every final state.
set -euo pipefail

DIR=${LEADERCELLS_SLURM_DIR:-/tmp/leadercells-slurm}
PORT=${LEADERCELLS_SLURM_PORT:-6817}
CONF=$DIR/slurm.conf
SYSCONF=/etc/slurm/slurm.conf
SOCKET=$DIR/munge/munge.socket.2
NODE=$(hostname -s)

log() { printf 'slurm-local: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

install_packages() {
    local missing=() pkg
    for pkg in munge slurmctld slurmd slurm-client; do
        dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" \
            || missing+=("$pkg")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    [ "$(id -u)" -eq 0 ] || die "missing Debian packages ${missing[*]}; run as root to install them"
    log "installing ${missing[*]} (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    # policy-rc.d 101: the packages' scripts must not start the system daemons (they would use
    # /etc/slurm and /etc/munge, not this directory); removed again right after
    local policy=/usr/sbin/policy-rc.d own_policy=0
    if [ ! -e "$policy" ]; then
        printf '#!/bin/sh\nexit 101\n' > "$policy" && chmod 755 "$policy" && own_policy=1
    fi
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    [ "$own_policy" -eq 1 ] && rm -f "$policy"
    return 0
}

# this machine's cores (nproc) and memory (MemTotal, less 5% for the OS and the daemons)
node_line() {
    local cpus mem
    cpus=$(nproc)
    mem=$(awk '/^MemTotal:/ {printf "%d", $2 / 1024 * 0.95}' /proc/meminfo)
    printf 'NodeName=%s NodeAddr=127.0.0.1 NodeHostname=%s CPUs=%s RealMemory=%s State=UNKNOWN\n' \
        "$NODE" "$NODE" "$cpus" "$mem"
}

write_config() {
    mkdir -p "$DIR"/{munge,state,spool,log,run}
    chmod 700 "$DIR/munge"
    [ -s "$DIR/munge/munge.key" ] || {
        if command -v mungekey >/dev/null; then
            mungekey --create --keyfile="$DIR/munge/munge.key" --bits=1024
        else
            dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1 count=1024 status=none
        fi
    }
    chmod 600 "$DIR/munge/munge.key"
    cat > "$CONF" <<EOF
# Written by tools/slurm-local.sh: a one-node cluster on localhost, no accounting database.
ClusterName=leadercells
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
ReturnToService=2
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# a job that asks for no memory gets 1 GB per core, not the whole node
DefMemPerCPU=1000
# no slurmdbd: sacct has no data; the completion log keeps one line per finished job
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/log/jobcomp.txt
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=5
# finished jobs stay in squeue for an hour: the executor reads final states there
MinJobAge=3600
# SIGTERM, then SIGKILL after KillWait seconds, at a time limit or scancel
KillWait=10
OverTimeLimit=0
InactiveLimit=0
Waittime=0
$(node_line)
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

link_config() {  # /etc/slurm/slurm.conf -> $CONF, unless another cluster's config is there
    if [ -e "$SYSCONF" ] || [ -L "$SYSCONF" ]; then
        [ "$(readlink "$SYSCONF" 2>/dev/null)" = "$CONF" ] && return 0
        die "$SYSCONF exists and is not this script's link to $CONF: this machine has a SLURM \
config of its own; not replacing it"
    fi
    mkdir -p "$(dirname "$SYSCONF")"
    ln -s "$CONF" "$SYSCONF"
}

unlink_config() {
    [ -L "$SYSCONF" ] && [ "$(readlink "$SYSCONF")" = "$CONF" ] && rm -f "$SYSCONF"
    return 0
}

running() {  # pid file -> is the daemon alive
    [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

start() {
    install_packages
    if running "$DIR/run/slurmctld.pid" || running "$DIR/run/slurmd.pid"; then
        log "already running (tools/slurm-local.sh stop first to restart)"
    else
        write_config
        link_config
        if ! running "$DIR/run/munged.pid"; then
            munged --force --key-file="$DIR/munge/munge.key" --socket="$SOCKET" \
                --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" \
                --seed-file="$DIR/munge/munged.seed"
        fi
        # -i: a state file of an earlier start in this directory that cannot be read is ignored
        slurmctld -i -f "$CONF"
        slurmd -f "$CONF" -N "$NODE"
    fi
    local i state=""
    for i in $(seq 60); do
        state=$(sinfo -h -n "$NODE" -o '%T' 2>/dev/null || true)
        [ "$state" = idle ] && break
        sleep 1
    done
    [ "$state" = idle ] || {
        tail -n 20 "$DIR"/log/*.log >&2 || true
        die "node $NODE not idle after 60 s (state '${state:-none}'); logs above, in $DIR/log"
    }
    sinfo >&2
    log "up: sbatch, squeue, scancel and sinfo use $CONF (linked from $SYSCONF)"
}

stop_daemon() {  # name pidfile
    local pidfile=$2 pid i
    running "$pidfile" || { rm -f "$pidfile"; return 0; }
    pid=$(cat "$pidfile")
    kill "$pid"
    for i in $(seq 30); do
        kill -0 "$pid" 2>/dev/null || { rm -f "$pidfile"; return 0; }
        sleep 0.5
    done
    log "$1 ($pid) still alive after 15 s: SIGKILL"
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$pidfile"
}

stop() {
    if [ -s "$CONF" ] && running "$DIR/run/slurmctld.pid"; then
        # jobs still queued or running would be orphaned by slurmd's exit
        scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
    fi
    stop_daemon slurmd "$DIR/run/slurmd.pid"
    stop_daemon slurmctld "$DIR/run/slurmctld.pid"
    stop_daemon munged "$DIR/run/munged.pid"
    unlink_config
    log "stopped (files kept in $DIR)"
}

status() {
    local d rc=0
    for d in munged slurmctld slurmd; do
        if running "$DIR/run/$d.pid"; then
            printf '%-10s running (pid %s)\n' "$d" "$(cat "$DIR/run/$d.pid")"
        else
            printf '%-10s stopped\n' "$d"; rc=1
        fi
    done
    [ "$rc" -eq 0 ] && sinfo
    return "$rc"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status) status ;;
    purge) stop; rm -rf "$DIR"; log "removed $DIR" ;;
    *) printf 'usage: %s start|stop|status|purge\n' "$0" >&2; exit 2 ;;
esac
