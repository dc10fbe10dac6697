#!/usr/bin/env bash
# A single-node Slurm cluster on localhost, for CI and for trying sweep.sbatch on one machine.
#   scripts/slurm/local-cluster.sh start   # writes /etc/slurm/slurm.conf, starts munged, slurmctld, slurmd
#   scripts/slurm/local-cluster.sh stop    # stops them (by the PIDs recorded at start)
# Needs root and Debian's slurm-wlm and munge (scripts/install-deps.sh installs them).
set -euo pipefail
state_dir=/var/run/warmstart-slurm
action=${1:-}

start() {
  local host cpus
  host=$(hostname)
  cpus=$(nproc)
  mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm "$state_dir" \
           /etc/munge /var/lib/munge /var/log/munge /run/munge
  cat > /etc/slurm/slurm.conf <<CONF
ClusterName=warmstart-local
SlurmctldHost=${host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=${state_dir}/slurmctld.pid
SlurmdPidFile=${state_dir}/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
MpiDefault=none
NodeName=${host} CPUs=${cpus} State=UNKNOWN
PartitionName=local Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge 2>/dev/null || true
  chmod 0400 /etc/munge/munge.key
  if ! pgrep -x munged >/dev/null; then
    if id munge >/dev/null 2>&1; then
      su -s /bin/sh munge -c "munged --force" || munged --force
    else
      munged --force
    fi
  fi
  slurmctld
  slurmd
  # Wait until the node accepts work.
  for _ in $(seq 1 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
      echo "local-cluster: up (node ${host}, ${cpus} CPUs)"
      return 0
    fi
    scontrol update nodename="${host}" state=resume >/dev/null 2>&1 || true
    sleep 1
  done
  echo "local-cluster: slurm did not come up; see /var/log/slurm" >&2
  return 1
}

stop() {
  for daemon in slurmd slurmctld; do
    if [ -s "$state_dir/$daemon.pid" ]; then
      kill "$(cat "$state_dir/$daemon.pid")" 2>/dev/null || true
      rm -f "$state_dir/$daemon.pid"
    fi
  done
  pkill -x munged 2>/dev/null || true
  echo "local-cluster: stopped"
}

case "$action" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
