#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the end-to-end test of `mcrt slurm`
# (scripts/slurm-e2e.sh) and for trying the commands by hand.
#
#   scripts/slurm-cluster.sh start   # installs slurm-wlm and munge if missing (apt, as root),
#                                    # starts munged, slurmctld and slurmd; prints the
#                                    # `export SLURM_CONF=…` the clients need
#   scripts/slurm-cluster.sh stop    # stops the three daemons it started, removes its state
#   scripts/slurm-cluster.sh env     # prints the export line again
#
# Everything lives under $MCRT_SLURM_ROOT (default /var/tmp/mcrt-slurm): the configuration,
# the controller's state, the spool, logs and pid files; nothing under /etc/slurm is
# changed, and the clients find the cluster through SLURM_CONF. The node has the machine's
# CPUs ($MCRT_SLURM_CPUS to give fewer) and one partition, `debug`. Needs root (slurmd
# starts jobs as their user, and munged is started as the munge user).
set -euo pipefail

ROOT=${MCRT_SLURM_ROOT:-/var/tmp/mcrt-slurm}
CONF=$ROOT/slurm.conf
NODE=$(hostname -s)
CPUS=${MCRT_SLURM_CPUS:-$(nproc)}

log() { echo "slurm-cluster: $*" >&2; }

install_packages() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null && command -v sbatch >/dev/null; then
        return
    fi
    log "installing slurm-wlm and munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq slurm-wlm munge >/dev/null
}

start_munge() {
    if [ ! -s /etc/munge/munge.key ]; then
        log "creating /etc/munge/munge.key"
        mkdir -p /etc/munge
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
        chown munge:munge /etc/munge/munge.key
        chmod 400 /etc/munge/munge.key
    fi
    mkdir -p /run/munge /var/lib/munge /var/log/munge
    chown munge:munge /run/munge /var/lib/munge /var/log/munge
    chmod 755 /run/munge
    if munge -n </dev/null >/dev/null 2>&1; then
        return
    fi
    # the pid file where the munge user may write it; its pid is kept in $ROOT for stop
    runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/mcrt-munged.pid
    cp /run/munge/mcrt-munged.pid "$ROOT/munged.pid"
    for _ in $(seq 50); do
        munge -n </dev/null >/dev/null 2>&1 && return
        sleep 0.1
    done
    log "munged did not start"
    exit 1
}

write_conf() {
    mkdir -p "$ROOT/state" "$ROOT/spool" "$ROOT/log"
    cat >"$CONF" <<EOF
# one node, one partition; written by scripts/slurm-cluster.sh
ClusterName=mcrt
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$ROOT/state
SlurmdSpoolDir=$ROOT/spool
SlurmctldPidFile=$ROOT/slurmctld.pid
SlurmdPidFile=$ROOT/slurmd.pid
SlurmctldLogFile=$ROOT/log/slurmctld.log
SlurmdLogFile=$ROOT/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
# dependent jobs (the merge) start within a second or two of the last part
SchedulerParameters=sched_interval=1,bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
JobRequeue=1
KillWait=30
MinJobAge=600
SlurmdTimeout=60
InactiveLimit=0
NodeName=$NODE CPUs=$CPUS State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

stop_pid() {
    local f=$1
    [ -f "$f" ] || return 0
    local pid
    pid=$(cat "$f")
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$f"
}

case ${1:-} in
start)
    install_packages
    if [ -f "$ROOT/slurmctld.pid" ] && kill -0 "$(cat "$ROOT/slurmctld.pid")" 2>/dev/null; then
        log "already running (scripts/slurm-cluster.sh stop first)"
        echo "export SLURM_CONF=$CONF"
        exit 0
    fi
    rm -rf "$ROOT"
    mkdir -p "$ROOT"
    start_munge
    write_conf
    export SLURM_CONF=$CONF
    # -c: a clean start, no jobs of an earlier cluster
    slurmctld -c -f "$CONF"
    slurmd -f "$CONF"
    for _ in $(seq 100); do
        if sinfo -h -o %t 2>/dev/null | grep -qx idle; then
            log "up: node $NODE with $CPUS CPUs, partition debug"
            echo "export SLURM_CONF=$CONF"
            exit 0
        fi
        sleep 0.2
    done
    log "the node did not come up; logs in $ROOT/log"
    sinfo >&2 || true
    tail -n 20 "$ROOT/log/slurmctld.log" "$ROOT/log/slurmd.log" >&2 || true
    exit 1
    ;;
stop)
    # jobs first, so that no step outlives its daemon
    if [ -f "$CONF" ] && [ -f "$ROOT/slurmctld.pid" ]; then
        SLURM_CONF=$CONF scancel --quiet --user=root 2>/dev/null || true
    fi
    stop_pid "$ROOT/slurmd.pid"
    stop_pid "$ROOT/slurmctld.pid"
    stop_pid "$ROOT/munged.pid"
    rm -rf "$ROOT"
    log "stopped"
    ;;
env)
    echo "export SLURM_CONF=$CONF"
    ;;
*)
    echo "usage: $0 start|stop|env" >&2
    exit 2
    ;;
esac
