#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for the Slurm study test
# (tests/slurm/run.sh): munged, slurmctld and one slurmd on localhost, every
# file (key, sockets, state, logs, slurm.conf) in DIR, on free ports, so
# nothing of the machine's own Slurm or munge set-up is used or changed.
#   local_cluster.sh start DIR   start it; then SLURM_CONF=DIR/slurm.conf for sbatch, squeue, ...
#   local_cluster.sh stop DIR    stop the daemons it started (by their pid files)
# start exits 3 with the reason on stderr if the machine cannot run the
# daemons (not root, no munge or Slurm programs, a daemon that dies).
set -euo pipefail
cmd="${1:-}"; dir="${2:-}"
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }


stop() {
  for pid_file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$pid_file" ] || continue
    pid="$(cat "$pid_file" 2>/dev/null || true)"
    [ -n "$pid" ] && kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    rm -f "$pid_file"
  done
}

# The reason on stderr; what was started is stopped again.
cannot() { echo "local_cluster: $*" >&2; stop; exit 3; }

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

log_tail() { [ -f "$1" ] && tail -n 5 "$1" | tr '\n' ' '; }

start() {
  [ "$(id -u)" = 0 ] || cannot "not root (slurmd runs jobs as their users: it needs root)"
  for p in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do
    command -v "$p" >/dev/null || cannot "no $p (packages munge, slurm-wlm: scripts/setup.sh installs them)"
  done
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 700 "$dir/munge"
  [ -f "$dir/munge/munge.key" ] || mungekey -c -k "$dir/munge/munge.key" >/dev/null 2>&1 \
    || cannot "mungekey could not make a key in $dir/munge"
  munged --force --socket="$dir/munge/socket" --key-file="$dir/munge/munge.key" \
         --log-file="$dir/log/munged.log" --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/seed" \
    || cannot "munged did not start: $(log_tail "$dir/log/munged.log")"
  munge -S "$dir/munge/socket" -n | unmunge -S "$dir/munge/socket" >/dev/null 2>&1 \
    || cannot "munge cannot encode and decode a credential: $(log_tail "$dir/log/munged.log")"
  local ctld_port slurmd_port
  ctld_port="$(free_port)"; slurmd_port="$(free_port)"
  local cpus mem_mb
  cpus="$(nproc)"; mem_mb="$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))"
  cat > "$dir/slurm.conf" <<CONF
# Written by tests/slurm/local_cluster.sh: one node on localhost.
ClusterName=cemcdtest
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
MinJobAge=3600
KillWait=10
NodeName=cemcdnode NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=cemcdnode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF" || cannot "slurmctld did not start: $(log_tail "$dir/log/slurmctld.log")"
  slurmd -f "$SLURM_CONF" -N cemcdnode || cannot "slurmd did not start: $(log_tail "$dir/log/slurmd.log")"
  for _ in $(seq 60); do
    state="$(sinfo -h -n cemcdnode -o %t 2>/dev/null || true)"
    [ "$state" = "idle" ] && { echo "local_cluster: node cemcdnode idle ($cpus CPUs, $mem_mb MB); SLURM_CONF=$SLURM_CONF"; return 0; }
    sleep 0.5
  done
  cannot "the node did not come up (state '${state:-none}'): slurmctld: $(log_tail "$dir/log/slurmctld.log") slurmd: $(log_tail "$dir/log/slurmd.log")"
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
