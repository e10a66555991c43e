#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying the sbatch scripts and for the end-to-end
# test (docs/scaling.md, Slurm). Needs root and Debian's slurm-wlm and munge; no systemd: munged
# runs as the munge user, slurmctld and slurmd are started by hand, with process tracking by
# /proc (proctrack/linuxproc) and no task plugin, which need no cgroups.
# usage: local_cluster.sh start|stop|status [STATE_DIR]   (default /tmp/tessera-slurm)
# After start, `export SLURM_CONF=STATE_DIR/slurm.conf` points sbatch, squeue and sinfo at it.
set -euo pipefail
action=${1:?usage: local_cluster.sh start|stop|status [STATE_DIR]}
state=${2:-/tmp/tessera-slurm}
conf=$state/slurm.conf
export SLURM_CONF=$conf

# Stops what this state folder's start started, waiting until each has gone.
stop() {
  for pid_file in "$state/slurmd.pid" "$state/slurmctld.pid" "$state/munged.pid"; do
    [ -s "$pid_file" ] || continue
    local pid
    pid=$(cat "$pid_file")
    kill "$pid" 2>/dev/null || true
    for ((i = 0; i < 100 && $(kill -0 "$pid" 2>/dev/null && echo 1 || echo 0); ++i)); do sleep 0.1; done
    rm -f "$pid_file"
  done
}

start_munge() {
  for tool in munged slurmctld slurmd sbatch; do
    command -v "$tool" >/dev/null || { echo "local_cluster.sh: $tool is missing (install slurm-wlm and munge)" >&2; exit 3; }
  done
  install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge /var/log/munge
  install -d -o munge -g munge -m 0755 /run/munge
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
  fi
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi  # one is running already
  runuser -u munge -- /usr/sbin/munged --force
  pgrep -u munge -n munged >"$state/munged.pid"  # ours to stop
}

write_conf() {
  local host cpus memory
  host=$(hostname -s)
  cpus=$(nproc)
  memory=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10))
  cat >"$conf" <<CONF
ClusterName=tessera-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

case $action in
  start)
    stop
    mkdir -p "$state/ctld" "$state/d"
    start_munge
    write_conf
    /usr/sbin/slurmctld -f "$conf"
    /usr/sbin/slurmd -f "$conf"
    for ((i = 0; i < 60; ++i)); do
      if sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
        echo "local_cluster.sh: Slurm is up; export SLURM_CONF=$conf"
        exit 0
      fi
      sleep 0.5
    done
    echo "local_cluster.sh: the node did not come up (see $state/slurmctld.log, $state/slurmd.log)" >&2
    stop
    exit 3
    ;;
  stop) stop ;;
  status) sinfo ;;
  *) echo "usage: local_cluster.sh start|stop|status [STATE_DIR]" >&2; exit 2 ;;
esac
