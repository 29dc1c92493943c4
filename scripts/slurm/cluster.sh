#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for trying the templates and for tests/slurm/.
#
#   bash scripts/slurm/cluster.sh start DIR  # munged, slurmctld, slurmd; waits for the idle node
#   export SLURM_CONF=DIR/slurm.conf         # what every client (sbatch, squeue, ...) needs
#   bash scripts/slurm/cluster.sh stop DIR   # cancels its jobs, stops exactly its daemons
#
# Needs root and Debian's slurm-wlm 22.05 and munge (scripts/setup.sh). Everything lives in DIR:
# the munge key, socket, log and seed (DIR/munge/), slurm.conf, state, spool, pid and log files;
# nothing is written to /etc (munged gets --key-file and --socket, Slurm AuthInfo=socket=...).
# DIR/pids lists the daemons' process ids; `stop` kills only those.
# Environment: CTLD_PORT, SLURMD_PORT (default: two free ports, so that clusters in two folders
# coexist), CPUS (default: nproc), REAL_MEMORY (MB, default: the machine's, at most 16000),
# START_TIMEOUT (60 s: the bound on waiting for munged and the idle node).
set -euo pipefail

die() { echo "cluster.sh: $*" >&2; exit 1; }
[[ $# -eq 2 && ( $1 == start || $1 == stop ) ]] || die "usage: cluster.sh start|stop DIR"
cmd=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
conf=$dir/slurm.conf
export SLURM_CONF=$conf
timeout_s=${START_TIMEOUT:-60}

# Kill the process ids recorded in DIR/pids (TERM, then KILL after a bounded wait).
stop_daemons() {
  [[ -f $dir/pids ]] || return 0
  local name pid pids=()
  while read -r name pid; do
    if [[ -d /proc/$pid && $(cat "/proc/$pid/comm" 2>/dev/null) == "$name"* ]]; then
      kill -TERM "$pid" 2>/dev/null && pids+=("$pid")
    fi
  done < "$dir/pids"
  for _ in $(seq 1 100); do  # 10 s
    local alive=0
    for pid in "${pids[@]}"; do [[ -d /proc/$pid ]] && alive=1; done
    [[ $alive == 0 ]] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  rm -f "$dir/pids"
}

if [[ $cmd == stop ]]; then
  if [[ -f $dir/pids ]] && command -v scancel > /dev/null; then
    scancel --full --quiet --user=root 2>/dev/null || true  # only this cluster's jobs (SLURM_CONF)
    for _ in $(seq 1 50); do  # up to 5 s for their steps to end
      [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.1
    done
  fi
  stop_daemons
  echo "cluster.sh: stopped the cluster in $dir"
  exit 0
fi

# --- start ---
[[ $(id -u) == 0 ]] || die "needs root (slurmd runs jobs as root here; CI runs as root)"
for p in munged slurmctld slurmd sinfo sbatch; do
  command -v "$p" > /dev/null || die "'$p' not found: install slurm-wlm, munge (scripts/setup.sh)"
done
id munge > /dev/null 2>&1 || die "no user 'munge' (the munge package creates it)"
[[ -f $dir/pids ]] && die "$dir/pids exists: a cluster runs there (cluster.sh stop $dir first)"

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])'
}
ctld_port=${CTLD_PORT:-$(free_port)}
slurmd_port=${SLURMD_PORT:-$(free_port)}
[[ $ctld_port != "$slurmd_port" ]] || slurmd_port=$(free_port)
host=$(hostname -s)
cpus=${CPUS:-$(nproc)}
mem_mb=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 ))
real_memory=${REAL_MEMORY:-$(( mem_mb < 16000 ? mem_mb : 16000 ))}

chmod 755 "$dir"  # munged runs as user munge and must reach DIR/munge
mkdir -p "$dir"/{munge,state,spool,log,tmp}
chown munge:munge "$dir/munge"
chmod 755 "$dir/munge"  # munged: clients need to reach its socket
if [[ ! -s $dir/munge/munge.key ]]; then
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
fi
chown munge:munge "$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
: > "$dir/plugstack.conf"  # no SPANK plugins (instead of /etc/slurm/plugstack.conf)
runuser -u munge -- test -r "$dir/munge/munge.key" \
  || die "user munge cannot reach $dir/munge: make every folder above it searchable (chmod o+x)"
socket=$dir/munge/munge.socket
(( ${#socket} < 108 )) || die "$socket: longer than a Unix socket's path may be: use a shorter DIR"

cat > "$conf" <<EOF
# Written by scripts/slurm/cluster.sh: a single-node cluster in $dir.
ClusterName=decobench
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# Finished jobs stay visible to 'scontrol show job' (state and exit code) for a day.
MinJobAge=86400
KillWait=5
PlugStackConfig=$dir/plugstack.conf
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
TmpFS=$dir/tmp
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$real_memory State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

# Wait (bounded) until CHECK succeeds; on time-out print the log and fail.
wait_for() {
  local what=$1 log=$2; shift 2
  local end=$((SECONDS + timeout_s))
  until "$@"; do
    if (( SECONDS >= end )); then
      [[ -f $log ]] && tail -n 20 "$log" >&2
      stop_daemons
      die "$what not ready after ${timeout_s} s (log: $log)"
    fi
    sleep 0.2
  done
}
pid_of() { [[ -s $1 ]]; }
record() {  # NAME PIDFILE: append the daemon's process id to DIR/pids
  local pid
  wait_for "$1's pid file" "$dir/log/$1.log" pid_of "$2"
  pid=$(cat "$2")
  echo "$1 $pid" >> "$dir/pids"
}

: > "$dir/pids"
runuser -u munge -- munged --key-file="$dir/munge/munge.key" --socket="$socket" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed" \
  || { stop_daemons; die "munged failed (log: $dir/munge/munged.log)"; }
record munged "$dir/munge/munged.pid"
wait_for "munged" "$dir/munge/munged.log" \
  bash -c "munge -n -S '$socket' | unmunge -S '$socket' > /dev/null 2>&1"

slurmctld -f "$conf" || { stop_daemons; die "slurmctld failed (log: $dir/log/slurmctld.log)"; }
record slurmctld "$dir/slurmctld.pid"
slurmd -f "$conf" || { stop_daemons; die "slurmd failed (log: $dir/log/slurmd.log)"; }
record slurmd "$dir/slurmd.pid"

node_idle() { [[ $(sinfo -h -n "$host" -o %T 2>/dev/null) == idle ]]; }
wait_for "node $host" "$dir/log/slurmctld.log" node_idle
echo "cluster.sh: node $host idle ($cpus CPUs) in $dir; export SLURM_CONF=$conf"
