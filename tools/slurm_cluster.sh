#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the tests of the Slurm
# backend (`cddr sweep --backend slurm`) and for trying it by hand:
#
#   tools/slurm_cluster.sh start  [--dir D]   # prints the SLURM_CONF to export
#   tools/slurm_cluster.sh status [--dir D]   # exit 0 if both daemons answer
#   tools/slurm_cluster.sh stop   [--dir D]
#
# Debian's munged, slurmctld and slurmd (tools/deps.sh installs them), run as
# root without systemd. Everything lives in D (default /tmp/cddr-slurm): the
# generated slurm.conf, a munge key, socket and log of its own, the state,
# spool and log folders (the Unix sockets and the spool in a short
# /tmp/cddr-slurm.N when D is deep), and the pid files that `stop` kills by (it kills
# only the daemons whose pid files are in D). Its ports are picked free at
# each start, so clusters in different folders do not clash; a second
# `start` of a running cluster does nothing.
#
# A finished task frees its CPU for the next at once (batch_sched_delay=0,
# not the 3 s default that batches a busy cluster's launches): 4 trivial
# tasks on 2 CPUs take 1.8 s instead of 6 s.
#
# Job states without a database: there is no slurmdbd here, so no sacct.
# The controller keeps finished jobs in memory for MinJobAge (set to a day)
# and `scontrol show job` reports each array task's JobState and ExitCode;
# jobcomp/filetxt also logs every finished job to D/jobcomp.log for reading
# by hand.
#
# Exit status: 0 done (status: the cluster is up), 1 failed (or down), 2 bad
# usage, 77 Slurm or munge not installed.
set -euo pipefail

die() { echo "slurm_cluster.sh: $*" >&2; exit 1; }

usage() { echo "usage: tools/slurm_cluster.sh start|stop|status [--dir D]" >&2; exit 2; }

[ $# -ge 1 ] || usage
action=$1; shift
dir=/tmp/cddr-slurm
while [ $# -gt 0 ]; do
  case $1 in
    --dir) [ $# -ge 2 ] || usage; dir=$2; shift 2 ;;
    --dir=*) dir=${1#--dir=}; shift ;;
    *) usage ;;
  esac
done
case $action in start|stop|status) ;; *) usage ;; esac
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
conf=$dir/slurm.conf
munge_dir=$dir/munge
# The Unix sockets (munged's, and slurmd's spool where slurmstepd puts one
# per job step, named <host>_<job>.<step>) must have paths of at most 107
# bytes: a deep folder's go to a short folder of their own in /tmp.
run_dir=$dir
if [ $((${#dir} + $(hostname | wc -c))) -gt 60 ]; then
  run_dir=/tmp/cddr-slurm.$(printf '%s' "$dir" | cksum | cut -d' ' -f1)
fi
socket=$run_dir/munge-socket/munge.socket
spool=$run_dir/spool

# The pid in a pid file if that process is alive and is the daemon named
# (a stale file's pid may belong to another process by now), else nothing.
live_pid() {
  local file=$1 name=$2 pid
  [ -s "$file" ] || return 1
  pid=$(tr -dc '0-9' <"$file")
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 1
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] || return 1
  echo "$pid"
}

# Both daemons answer: the controller takes a ping, the node is up.
cluster_answers() {
  SLURM_CONF=$conf scontrol ping 2>/dev/null | grep -q "is UP" || return 1
  SLURM_CONF=$conf sinfo --noheader --format=%t 2>/dev/null | grep -Eq "^(idle|mix|alloc)"
}

# Stops the daemons named (name=pid file pairs) together: each takes ~2 s
# to save its state and exit after SIGTERM; SIGKILL after 10 s.
stop_daemons() {
  local pair name file pid pids=() names=()
  for pair in "$@"; do
    name=${pair%%=*} file=${pair#*=}
    if pid=$(live_pid "$file" "$name"); then kill "$pid"; pids+=("$pid"); names+=("$name"); fi
    rm -f "$file"
  done
  local i
  for i in "${!pids[@]}"; do
    for _ in $(seq 100); do kill -0 "${pids[$i]}" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "${pids[$i]}" 2>/dev/null; then kill -9 "${pids[$i]}" 2>/dev/null || true; fi
    echo "slurm_cluster.sh: stopped ${names[$i]} (pid ${pids[$i]})"
  done
}

do_stop() {
  stop_daemons "slurmd=$dir/slurmd.pid" "slurmctld=$dir/slurmctld.pid"
  stop_daemons "munged=$munge_dir/munged.pid"
  if [ "$run_dir" != "$dir" ]; then rm -rf "$run_dir"; fi
}

do_status() {
  local name file state=0
  for name in munged slurmctld slurmd; do
    file=$dir/$name.pid
    [ $name = munged ] && file=$munge_dir/munged.pid
    if pid=$(live_pid "$file" $name); then echo "$name: running (pid $pid)"; else echo "$name: not running"; state=1; fi
  done
  if [ $state -eq 0 ] && cluster_answers; then
    echo "cluster: up (SLURM_CONF=$conf)"
  else
    echo "cluster: down"; return 1
  fi
}

# Ports that nothing listens on (from /proc/net/tcp*, state 0A = LISTEN),
# from a start derived from the folder's name.
free_ports() {
  local count=$1 used port found=0
  used=$(awk 'NR > 1 && $4 == "0A" { split($2, a, ":"); print strtonum("0x" a[2]) }' \
         /proc/net/tcp /proc/net/tcp6 2>/dev/null | sort -un)
  port=$((20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000))
  while [ $found -lt "$count" ]; do
    if ! grep -qx "$port" <<<"$used"; then echo "$port"; found=$((found + 1)); fi
    port=$((port + 1))
  done
}

write_conf() {
  local host cpus mem_mb
  host=$(hostname)
  cpus=$(nproc)
  # Half the memory: slurmd drains a node that has less than it is said to.
  mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 / 2 }' /proc/meminfo)
  # shellcheck disable=SC2046
  set -- $(free_ports 2)
  cat >"$conf" <<EOF
ClusterName=cddr-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$1
SlurmdPort=$2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
MinJobAge=86400
KillWait=2
InactiveLimit=0
SlurmdTimeout=60
NodeName=$host NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munged() {
  if live_pid "$munge_dir/munged.pid" munged >/dev/null; then return 0; fi
  install -d -o munge -g munge -m 0755 "$munge_dir" "$(dirname "$socket")"
  if [ ! -s "$munge_dir/munge.key" ]; then
    if command -v mungekey >/dev/null; then
      mungekey --create --keyfile="$munge_dir/munge.key" 2>/dev/null || true
    fi
    [ -s "$munge_dir/munge.key" ] || dd if=/dev/urandom of="$munge_dir/munge.key" bs=1024 count=1 status=none
  fi
  chown munge:munge "$munge_dir/munge.key"
  chmod 0400 "$munge_dir/munge.key"
  runuser -u munge -- munged --socket="$socket" --key-file="$munge_dir/munge.key" \
    --pid-file="$munge_dir/munged.pid" --log-file="$munge_dir/munged.log" \
    --seed-file="$munge_dir/munged.seed" \
    || die "munged did not start: see $munge_dir/munged.log"
}

do_start() {
  [ "$(id -u)" -eq 0 ] || die "start needs root (munged runs as the munge user, the Slurm daemons as root)"
  local missing=() cmd
  for cmd in munged slurmctld slurmd scontrol sinfo sbatch runuser; do
    command -v $cmd >/dev/null || missing+=("$cmd")
  done
  if [ ${#missing[@]} -ne 0 ]; then
    # 77: the tests' fixture reports this as skipped (tests/slurm/CMakeLists.txt).
    echo "slurm_cluster.sh: not installed: ${missing[*]} (Debian packages munge slurmctld slurmd slurm-client: tools/deps.sh)" >&2
    exit 77
  fi
  id munge >/dev/null 2>&1 || die "no munge user (the munge package creates it)"

  if live_pid "$dir/slurmctld.pid" slurmctld >/dev/null && live_pid "$dir/slurmd.pid" slurmd >/dev/null &&
     cluster_answers; then
    echo "slurm_cluster.sh: already running in $dir"
    echo "SLURM_CONF=$conf"
    return 0
  fi
  do_stop >/dev/null
  mkdir -p "$dir/state" "$spool" "$dir/log"
  write_conf
  start_munged
  for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
  [ -S "$socket" ] || die "munged gave no socket at $socket: see $munge_dir/munged.log"

  SLURM_CONF=$conf slurmctld -i || die "slurmctld did not start: see $dir/log/slurmctld.log"
  SLURM_CONF=$conf slurmd || die "slurmd did not start: see $dir/log/slurmd.log"
  local i
  for i in $(seq 300); do
    cluster_answers && break
    sleep 0.1
  done
  if ! cluster_answers; then
    echo "slurm_cluster.sh: the cluster did not come up within 30 s; the logs' last lines:" >&2
    tail -n 5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
    SLURM_CONF=$conf sinfo -N -l >&2 || true
    exit 1
  fi
  echo "slurm_cluster.sh: up in $dir"
  echo "SLURM_CONF=$conf"
}

case $action in
  start) do_start ;;
  stop) do_stop ;;
  status) do_status ;;
esac
