#!/bin/bash
# A single-node Slurm on this machine, for trying `tinopt tiles slurm` and for the tests that submit jobs
# (TilesSlurm.SubmitsToARealController). Needs root, and the Debian packages slurm-wlm and munge
# (scripts/common.sh installs them).
#   bash bench/slurm-local.sh          start munged, slurmctld and slurmd; wait until the node is idle
#   bash bench/slurm-local.sh stop     stop them (the state in $TINOPT_SLURM_DIR stays for the next start)
#   bash bench/slurm-local.sh status   sinfo and squeue
#
# Chosen to work without systemd or cgroups (containers, gVisor): the daemons are started directly,
# processes are tracked by parent pid (proctrack/linuxproc), no task binding or limits (task/none), no
# accounting (jobacct_gather/none, accounting_storage/none). Memory is still scheduled (cons_tres with
# CR_Core_Memory), so a job's --mem must fit this machine's RealMemory; it is not enforced.
set -euo pipefail

STATE=${TINOPT_SLURM_DIR:-/tmp/tinopt-slurm}
CONF=$STATE/slurm.conf
MARK="# tinopt-slurm-local: written by bench/slurm-local.sh"
SYSTEM_CONF=/etc/slurm/slurm.conf

say() { echo "slurm-local: $*"; }
die() { echo "slurm-local: error: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "run as root (sudo bash $0 ${1:-start}): slurmd starts the jobs as their users"
for b in munged slurmctld slurmd sinfo; do
  command -v "$b" >/dev/null || die "$b not found: apt-get install slurm-wlm (it brings munge)"
done

# The pid in a pid file, if that process is alive.
alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_one() {  # NAME PIDFILE
  if alive "$2"; then
    local pid
    pid=$(cat "$2")
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    say "stopped $1 ($pid)"
  fi
  rm -f "$2"
}

stop() {
  stop_one slurmd "$STATE/slurmd.pid"
  stop_one slurmctld "$STATE/slurmctld.pid"
  stop_one munged /run/munge/munged.pid
}

start_munge() {
  local key=/etc/munge/munge.key
  if [ ! -s "$key" ]; then
    install -d -o munge -g munge -m 0700 /etc/munge
    if command -v mungekey >/dev/null; then mungekey --create --keyfile="$key"; else
      dd if=/dev/urandom of="$key" bs=1 count=1024 status=none; fi
    chown munge:munge "$key"
    chmod 0400 "$key"
    say "generated $key"
  fi
  install -d -o munge -g munge -m 0755 /run/munge
  install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
  if ! alive /run/munge/munged.pid; then
    rm -f /run/munge/munge.socket.2 /run/munge/munge.socket.2.lock
    runuser -u munge -- munged || die "munged did not start: see /var/log/munge/munged.log"
  fi
  munge -n | unmunge >/dev/null || die "munge does not work (see /var/log/munge/munged.log)"
}

write_conf() {
  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)  # MiB, as slurmd counts it
  cat >"$CONF.tmp" <<EOF
$MARK
ClusterName=tinopt-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MaxArraySize=100001
MaxJobCount=200000
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
  # The client commands read /etc/slurm/slurm.conf unless SLURM_CONF says otherwise. Never replace a
  # configuration that this script did not write.
  if [ ! -e "$SYSTEM_CONF" ] || grep -qxF "$MARK" "$SYSTEM_CONF" 2>/dev/null; then
    mkdir -p "$(dirname "$SYSTEM_CONF")"
    cp "$CONF" "$SYSTEM_CONF"
  else
    say "$SYSTEM_CONF exists and is not ours: use 'export SLURM_CONF=$CONF' for sbatch, sinfo and the tests"
  fi
}

start() {
  mkdir -p "$STATE/ctld" "$STATE/d"
  start_munge
  write_conf
  export SLURM_CONF=$CONF
  if ! alive "$STATE/slurmctld.pid"; then
    slurmctld -f "$CONF" || die "slurmctld did not start: see $STATE/slurmctld.log"
  fi
  if ! alive "$STATE/slurmd.pid"; then
    slurmd -f "$CONF" || die "slurmd did not start: see $STATE/slurmd.log"
  fi
  local state=""
  for _ in $(seq 60); do
    state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
    case $state in idle | mixed | allocated) break ;; esac
    sleep 1
  done
  case $state in
    idle | mixed | allocated) say "node $(hostname -s) is $state: $(nproc) CPUs; logs and state in $STATE" ;;
    *) die "the node is '${state:-unknown}' after 60 s: see $STATE/slurmctld.log and $STATE/slurmd.log" ;;
  esac
}

case ${1:-start} in
  start) start ;;
  stop) stop ;;
  status) export SLURM_CONF=$CONF; sinfo; squeue ;;
  *) die "usage: $0 [start|stop|status]" ;;
esac
