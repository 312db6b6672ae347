#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for testing `tplan bench --slurm`.
# Usage: scripts/slurm/local-cluster.sh start|stop|status
#  start: installs Debian's slurm-wlm and munge with apt-get when missing, writes
#         /etc/slurm/slurm.conf for this host (ProctrackType=proctrack/linuxproc,
#         TaskPlugin=task/none, SelectType=select/cons_tres), starts munged, slurmctld
#         and slurmd as root, waits until the node is idle. Idempotent.
#  stop:  stops the three daemons (by their pid files).
#  status: says what runs and shows sinfo.
# Needs root. Logs: /var/log/slurm/.
set -euo pipefail
CONF_DIR=/etc/slurm
CONF=$CONF_DIR/slurm.conf
RUN=/run/tplan-slurm
mkdir -p "$RUN"

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

install() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null; then
    return
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq slurm-wlm munge >/dev/null
}

write_conf() {
  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  mkdir -p "$CONF_DIR" /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
  cat > "$CONF.tmp" <<CONF
# Written by scripts/slurm/local-cluster.sh: one node, everything as root.
ClusterName=tplan-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  mv "$CONF.tmp" "$CONF"
}

start_munge() {
  if alive "$RUN/munged.pid"; then return; fi
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    if command -v mungekey >/dev/null; then mungekey --create --force >/dev/null
    else dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none; fi
  fi
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown -R root:root /etc/munge /run/munge /var/lib/munge /var/log/munge
  chmod 700 /etc/munge /var/lib/munge /var/log/munge; chmod 755 /run/munge
  chmod 400 /etc/munge/munge.key
  munged --force --pid-file="$RUN/munged.pid" 2>/dev/null || munged --force
  for _ in $(seq 50); do [ -f "$RUN/munged.pid" ] && break; sleep 0.1; done
  [ -f "$RUN/munged.pid" ] || pgrep -x munged | head -1 > "$RUN/munged.pid"
}

start() {
  install
  write_conf
  start_munge
  if ! alive "$RUN/slurmctld.pid"; then slurmctld; fi
  if ! alive "$RUN/slurmd.pid"; then slurmd; fi
  for _ in $(seq 60); do
    state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
    case "$state" in idle|mixed|allocated) echo "slurm up: node $(hostname -s) $state"; return;; esac
    sleep 1
  done
  scontrol update nodename="$(hostname -s)" state=resume 2>/dev/null || true
  sinfo || true
  echo "slurm did not come up: see /var/log/slurm/" >&2
  exit 1
}

stop_one() {
  local pid_file=$RUN/$1.pid
  if alive "$pid_file"; then
    kill "$(cat "$pid_file")"
    for _ in $(seq 50); do alive "$pid_file" || break; sleep 0.1; done
  fi
  rm -f "$pid_file"
}

status() {
  for d in munged slurmctld slurmd; do
    if alive "$RUN/$d.pid"; then echo "$d: running (pid $(cat "$RUN/$d.pid"))"; else echo "$d: stopped"; fi
  done
  sinfo 2>/dev/null || true
}

case "${1:-}" in
  start) start ;;
  stop) stop_one slurmd; stop_one slurmctld; stop_one munged ;;
  status) status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
