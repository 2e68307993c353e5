#!/usr/bin/env bash
# A single-node Slurm on this machine, for trying a sweep's workflow with `--executor slurm`:
#
#   scripts/slurm_local.sh start DIR   # as root: munged, slurmctld and slurmd, state and logs in DIR
#   sinfo; sbatch …; snakemake --executor slurm …
#   scripts/slurm_local.sh stop DIR    # stops what start started (by process id), removes the config
#
# Needs Debian's slurm-wlm and munge (scripts/test.sh installs them). The configuration goes to
# /etc/slurm/slurm.conf, where every Slurm command looks (snakemake's Slurm executor clears
# SLURM_CONF inside jobs); one that this script did not write is left alone and start refuses.
# Accounting is off, so job states come from squeue/scontrol (snakemake:
# --slurm-status-command squeue --slurm-no-account).
set -euo pipefail
action=${1:-}; dir=${2:-}
[[ -n $action && -n $dir ]] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
conf=/etc/slurm/slurm.conf
marker="# written by ptt-sph scripts/slurm_local.sh for $dir"

stop() {
    for name in slurmd slurmctld munged; do
        [[ -f $dir/$name.pid ]] || continue
        pid=$(cat "$dir/$name.pid")
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
        rm -f "$dir/$name.pid"
    done
    if [[ -f $conf ]] && head -1 "$conf" | grep -qxF "$marker"; then rm -f "$conf"; fi
}

start() {
    [[ $(id -u) == 0 ]] || { echo "$0: starting Slurm needs root (its daemons run as root here)" >&2; exit 1; }
    for tool in munged slurmctld slurmd sinfo; do
        command -v "$tool" >/dev/null || [[ -x /usr/sbin/$tool ]] || {
            echo "$0: $tool not found; install Slurm with: apt-get install -y slurm-wlm munge (or run scripts/test.sh as root)" >&2
            exit 1
        }
    done
    if [[ -f $conf ]] && ! head -1 "$conf" | grep -qxF "$marker"; then
        echo "$0: $conf exists and is not this script's; stop that Slurm or move its configuration" >&2
        exit 1
    fi
    local host mem
    mkdir -p /etc/slurm
    host=$(hostname -s)
    mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
    mkdir -p "$dir/spool/ctld" "$dir/spool/d" "$dir/munge" "$dir/log"
    # munge: its own socket, key and pid file under DIR, so that a system munged is not touched.
    chown munge:munge "$dir/munge"
    su -s /bin/sh munge -c "/usr/sbin/munged --socket=$dir/munge/munge.socket --pid-file=$dir/munge/munged.pid --log-file=$dir/munge/munged.log --seed-file=$dir/munge/munged.seed"
    cp "$dir/munge/munged.pid" "$dir/munged.pid"
    cat > "$conf" <<CONF
$marker
ClusterName=ptt-sph-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=6917
SlurmdPort=6918
ReturnToService=2
MinJobAge=3600
NodeName=$host CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    /usr/sbin/slurmctld
    /usr/sbin/slurmd
    for _ in $(seq 100); do
        if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
            echo "slurm up: $(sinfo -h -o '%P %D %c %m')"
            return 0
        fi
        sleep 0.5
    done
    echo "$0: the node did not come up; logs in $dir/log" >&2
    tail -5 "$dir/log/"*.log >&2 || true
    stop
    exit 1
}

case $action in
    start) start ;;
    stop) stop ;;
    *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
