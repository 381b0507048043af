#!/usr/bin/env bash
# A throwaway Slurm cluster of this one machine, entirely inside DIR, for
# trying `cotransport campaign slurm --submit` on a laptop without Slurm
# (and for the test campaign_slurm):
#
#   export SLURM_CONF=$(scripts/slurm-single-node-cluster.sh start /tmp/slurm-try)
#   build/cotransport campaign slurm PLAN.json --out DIR --tasks 4 --submit
#   squeue                                    # until the jobs are gone
#   scripts/slurm-single-node-cluster.sh stop /tmp/slurm-try
#
# Needs the Debian packages slurmctld slurmd slurm-client munge
# (scripts/install-dependencies.sh installs them) and no root: every daemon
# runs as you. Keep DIR short (munged's socket path, DIR/munge/munge.socket,
# must fit a Unix socket's 108 bytes), and stop the cluster with the same DIR.
#
# `start` writes DIR/slurm.conf (this host as controller and only node, with
# the CPUs and memory `slurmd -C` reports, one default partition `test`,
# state and spool folders under DIR, the current user as SlurmUser, two free
# ports, no accounting, no cgroups; a job whose dependency failed is
# cancelled rather than left pending, so that a failed test ends), starts
# munged with a key of its own and slurmctld and slurmd in the foreground
# (-D) as background processes, records their PIDs in DIR/pids, and returns
# once `sinfo` shows the node idle, printing the SLURM_CONF to export. `stop`
# ends exactly those PIDs (TERM, then KILL after 10 s) and nothing else. A
# failed `start` stops what it started before it exits (2: bad usage or a
# cluster already running in DIR; 3: a tool missing; 1: a daemon failed, with
# the daemons' logs on stderr).
# Clients (sbatch, squeue, sinfo) find the cluster through SLURM_CONF=DIR/slurm.conf.
set -euo pipefail

usage() {
  echo "usage: $0 start|stop DIR" >&2
  exit 2
}
(($# == 2)) || usage
command=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
pids_file=$dir/pids

# Every PID this helper started, one per line, so that `stop` (or a failed
# `start`) ends those processes and no others.
stop_cluster() {
  [ -f "$pids_file" ] || return 0
  local pid pids=()
  while read -r pid; do
    [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null && pids+=("$pid")
  done <"$pids_file"
  if ((${#pids[@]})); then
    kill -TERM "${pids[@]}" 2>/dev/null || true
    for _ in $(seq 100); do
      local alive=()
      for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive+=("$pid"); done
      ((${#alive[@]})) || break
      sleep 0.1
    done
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null; done
  fi
  rm -f "$pids_file"
}

# Whether any TCP socket of this machine has local port $1 (from the
# kernel's tables, so that no tool beyond awk is needed).
port_in_use() {
  local hex
  hex=$(printf '%04X' "$1")
  awk -v port="$hex" 'FNR > 1 { split($2, local_address, ":"); if (local_address[2] == port) used = 1 }
    END { exit !used }' /proc/net/tcp /proc/net/tcp6 2>/dev/null
}

# A TCP port no socket uses, from the dynamic range; `taken` are ports
# already chosen in this run.
free_port() {
  local port
  for _ in $(seq 200); do
    port=$((20000 + RANDOM % 40000))
    if ! port_in_use "$port" && [[ " ${taken:-} " != *" $port "* ]]; then
      taken="${taken:-} $port"
      echo "$port"
      return 0
    fi
  done
  echo "no free TCP port found" >&2
  return 1
}

show_logs() {
  local log
  for log in "$dir"/log/*; do
    [ -f "$log" ] || continue
    echo "---- $log" >&2
    tail -n 40 "$log" >&2
  done
}

start_cluster() {
  for tool in slurmctld slurmd sinfo munged mungekey; do
    command -v "$tool" >/dev/null 2>&1 || {
      echo "$tool not found (Debian packages slurmctld slurmd slurm-client munge)" >&2
      exit 3
    }
  done
  [ ! -s "$pids_file" ] || {
    echo "$dir already has a cluster running (stop it first)" >&2
    exit 2
  }
  # Whatever stops `start` early (set -e included) ends what it started.
  trap 'stop_cluster; show_logs' EXIT
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"

  # munged refuses a socket folder others may write to, a key others may
  # read, and a socket others cannot reach (every folder above it must be
  # searchable by all; mktemp -d makes 700).
  chmod go+x "$dir"
  chmod 711 "$dir/munge"
  mungekey -c -k "$dir/munge/munge.key"
  chmod 600 "$dir/munge/munge.key"
  munged -F --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
    --log-file="$dir/log/munged.log" </dev/null >>"$dir/log/munged.out" 2>&1 &
  echo $! >>"$pids_file"
  for _ in $(seq 50); do
    [ -S "$dir/munge/munge.socket" ] && break
    sleep 0.1
  done
  [ -S "$dir/munge/munge.socket" ] || {
    echo "munged did not open its socket" >&2
    false
  }

  local host node user ctld_port slurmd_port
  host=$(hostname -s)
  # "NodeName=vm CPUs=2 Boards=1 ... RealMemory=24105": this machine as the
  # node, so that Slurm hands out the CPUs it really has.
  node=$(slurmd -C | head -n 1)
  [[ $node == NodeName=* ]] || {
    echo "slurmd -C printed no node line: $node" >&2
    false
  }
  node="NodeName=$host ${node#NodeName=* }"
  user=$(id -un)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)

  cat >"$dir/slurm.conf.tmp" <<EOF
# Written by scripts/slurm-single-node-cluster.sh: a cluster of one node.
ClusterName=cotransport-test
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0
DependencyParameters=kill_invalid_depend
ReturnToService=2
MpiDefault=none
$node State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$dir/slurm.conf.tmp" "$dir/slurm.conf"
  export SLURM_CONF=$dir/slurm.conf

  slurmctld -D -i -f "$SLURM_CONF" </dev/null >>"$dir/log/slurmctld.out" 2>&1 &
  echo $! >>"$pids_file"
  slurmd -D -f "$SLURM_CONF" </dev/null >>"$dir/log/slurmd.out" 2>&1 &
  echo $! >>"$pids_file"

  for _ in $(seq 300); do
    if [ "$(sinfo -h -n "$host" -o %T 2>/dev/null)" = idle ]; then
      trap - EXIT
      echo "$SLURM_CONF"
      return 0
    fi
    sleep 0.1
  done
  echo "the node did not become idle within 30 s" >&2
  false
}

case $command in
  start) start_cluster ;;
  stop) stop_cluster ;;
  *) usage ;;
esac
