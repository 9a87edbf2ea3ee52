#!/usr/bin/env bash
# A throwaway one-node Slurm cluster for tests/slurm.rs: munged, slurmctld and slurmd
# on 127.0.0.1, no cgroups, no accounting, everything under $DIR.
#
#   local-cluster.sh start DIR   # as root; prints `SLURM_CONF=...` once the node is idle
#   local-cluster.sh stop DIR    # cancels our jobs, stops exactly the daemons start began
#
# Needs Debian's slurmctld, slurmd, slurm-client and munge. A munged already answering
# on the default socket is used and left alone. `stop` signals only the PIDs in our PID
# files, and only if /proc says they are the program we started.
set -euo pipefail

cmd=${1:?usage: local-cluster.sh start|stop DIR}
DIR=${2:?usage: local-cluster.sh start|stop DIR}
CONF=$DIR/slurm.conf
SOCKET=/run/munge/munge.socket.2
HOST=$(hostname -s)

say() { echo "[local-cluster] $*" >&2; }
fail() { say "error: $*"; exit 1; }

# The PID in file $1 if it is alive and named $2.
ours() {
    local pid
    [ -s "$1" ] || return 1
    pid=$(tr -dc 0-9 <"$1")
    [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$2" ] && echo "$pid"
}

stop_one() {
    local pid
    pid=$(ours "$1" "$2") || { rm -f "$1"; return 0; }
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do [ -d "/proc/$pid" ] || break; sleep 0.1; done
    if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$2" ]; then kill -KILL "$pid" 2>/dev/null || true; fi
    rm -f "$1"
    say "stopped $2 ($pid)"
}

munge_works() { munge -n -S "$SOCKET" 2>/dev/null | unmunge -S "$SOCKET" >/dev/null 2>&1; }

start() {
    [ "$(id -u)" = 0 ] || fail "must run as root"
    for p in munged slurmctld slurmd; do [ -x "/usr/sbin/$p" ] || fail "/usr/sbin/$p missing"; done
    if ours "$DIR/slurmctld.pid" slurmctld >/dev/null; then fail "a cluster already runs in $DIR"; fi
    rm -rf "$DIR"
    mkdir -p "$DIR/state" "$DIR/spool" "$DIR/munge"
    if ! munge_works; then
        if [ ! -s /etc/munge/munge.key ]; then
            install -d -o munge -g munge -m 0700 /etc/munge
            mungekey --create --keyfile=/etc/munge/munge.key
        fi
        chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
        install -d -o munge -g munge -m 0755 /run/munge
        install -d -o munge -g munge -m 0700 /var/lib/munge
        chown munge:munge "$DIR/munge"
        runuser -u munge -- /usr/sbin/munged --socket="$SOCKET" --pid-file="$DIR/munge/munged.pid" \
            --log-file="$DIR/munge/munged.log" || fail "munged did not start"
        for _ in $(seq 50); do munge_works && break; sleep 0.1; done
        munge_works || fail "munge round trip fails (see $DIR/munge/munged.log)"
    fi
    # The node as slurmd sees it, so that it registers without complaint.
    local node
    node=$(/usr/sbin/slurmd -C | grep -m1 '^NodeName=' | sed -e "s/^NodeName=[^ ]*/NodeName=$HOST/" -e 's/ UpTime=.*//')
    [ -n "$node" ] || node="NodeName=$HOST CPUs=$(nproc)"
    cat >"$CONF" <<EOF
ClusterName=cellsort-test
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
InactiveLimit=0
KillWait=5
MinJobAge=300
MaxArraySize=10001
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    /usr/sbin/slurmctld -f "$CONF" || fail "slurmctld did not start (see $DIR/slurmctld.log)"
    /usr/sbin/slurmd -f "$CONF" -N "$HOST" || fail "slurmd did not start (see $DIR/slurmd.log)"
    local state=""
    for _ in $(seq 120); do
        state=$(SLURM_CONF=$CONF sinfo -h -N -n "$HOST" -o %T 2>/dev/null | head -n1 || true)
        [ "$state" = idle ] && break
        sleep 0.5
    done
    if [ "$state" != idle ]; then
        tail -n 20 "$DIR/slurmctld.log" "$DIR/slurmd.log" >&2 || true
        fail "node $HOST is '$state', not idle, after 60 s"
    fi
    say "node $HOST idle"
    echo "SLURM_CONF=$CONF"
}

stop() {
    if ours "$DIR/slurmctld.pid" slurmctld >/dev/null; then
        SLURM_CONF=$CONF scancel --quiet --partition=test 2>/dev/null || true
    fi
    stop_one "$DIR/slurmd.pid" slurmd
    stop_one "$DIR/slurmctld.pid" slurmctld
    stop_one "$DIR/munge/munged.pid" munged
}

case $cmd in
    start) start ;;
    stop) stop ;;
    *) fail "unknown command $cmd" ;;
esac
