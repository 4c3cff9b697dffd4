#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for tests and trying sweeps out (docs/sweeps.md):
# munged (Debian's munge, with its /etc/munge/munge.key), slurmctld and slurmd (slurm-wlm) with
# their configuration, state, spool and logs under STATE_DIR, on ports 16817/16818 so that a
# machine's own Slurm is not disturbed. Needs root (slurmd starts the jobs as their user).
#   scripts/slurm_local.sh start STATE_DIR    # then: export SLURM_CONF=STATE_DIR/slurm.conf
#   scripts/slurm_local.sh stop STATE_DIR     # ends the daemons it started, by their pid files
set -euo pipefail
command=${1:?usage: slurm_local.sh start|stop STATE_DIR}
state=${2:?usage: slurm_local.sh start|stop STATE_DIR}
mkdir -p "$state"
state=$(cd "$state" && pwd)
conf="$state/slurm.conf"

stop_pid() {  # the process in pid file $1, if it still runs
  local file=$1 pid
  [[ -f $file ]] || return 0
  pid=$(cat "$file")
  if [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  fi
  rm -f "$file"
}

case "$command" in
  start)
    if ((EUID != 0)); then echo "slurm_local.sh: needs root (slurmd runs jobs as their user)" >&2; exit 77; fi
    for p in munged slurmctld slurmd sbatch; do
      command -v "$p" > /dev/null || { echo "slurm_local.sh: $p not found (Debian packages munge, slurm-wlm)" >&2; exit 1; }
    done
    mkdir -p "$state/state" "$state/spool" "$state/log" /run/munge
    if ! munge -n 2>/dev/null | unmunge > /dev/null 2>&1; then
      [[ -f /etc/munge/munge.key ]] || mungekey --create --keyfile=/etc/munge/munge.key
      chown munge:munge /etc/munge/munge.key /run/munge
      chmod 0400 /etc/munge/munge.key
      # munged writes its pid file as the munge user: into /run/munge, then copied beside the rest.
      runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/omnisim-munged.pid
      for _ in $(seq 50); do munge -n 2>/dev/null | unmunge > /dev/null 2>&1 && break; sleep 0.1; done
      cp /run/munge/omnisim-munged.pid "$state/munged.pid"
    fi
    host=$(hostname -s)
    cat > "$conf" <<CONF
# Written by scripts/slurm_local.sh: one node, this machine.
ClusterName=omnisim
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$state/state
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MaxArraySize=100001
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=omnisim Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$conf"
    slurmctld -f "$conf"
    slurmd -f "$conf"
    for _ in $(seq 100); do
      if [[ $(sinfo -h -o %T 2>/dev/null) == idle* ]]; then
        echo "slurm_local.sh: one-node Slurm up ($host, $(nproc) CPUs); export SLURM_CONF=$conf"
        exit 0
      fi
      sleep 0.2
    done
    echo "slurm_local.sh: the node did not come up; $state/log holds the daemons' logs:" >&2
    tail -n 20 "$state/log/"*.log >&2 || true
    exit 1
    ;;
  stop)
    stop_pid "$state/slurmd.pid"
    stop_pid "$state/slurmctld.pid"
    stop_pid "$state/munged.pid"  # only when start started it
    ;;
  *)
    echo "usage: slurm_local.sh start|stop STATE_DIR" >&2
    exit 2
    ;;
esac
