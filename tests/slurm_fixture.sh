#!/usr/bin/env bash
# A one-node Slurm on this machine for the tests, without systemd, as root:
# munged, slurmctld and slurmd with their key, socket, config, state, pid
# files and logs all in DIR. `stop` kills only the daemons `start` wrote pid
# files for. The node and controller talk over 127.0.0.1 (a container's host
# name may not resolve). Commands against it need SLURM_CONF=DIR/slurm.conf.
# Usage: slurm_fixture.sh start|stop DIR
set -euo pipefail
verb="${1:?usage: slurm_fixture.sh start|stop DIR}"
dir="$(cd "${2:?usage: slurm_fixture.sh start|stop DIR}" && pwd)"

stop() {
  for name in slurmd slurmctld munged; do
    pidfile="$dir/$name.pid"
    [ -s "$pidfile" ] || continue
    pid="$(cat "$pidfile")"
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$pidfile"
  done
}

start() {
  node="$(hostname -s)"
  # the node's memory in MB, so that --mem requests can be met
  mem_mb="$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)"
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  # a key of its own: the system's /etc/munge is left as it is
  [ -s "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key"
  chmod 600 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed"
  cat > "$dir/slurm.conf" <<EOF
ClusterName=beamguide-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=$((20000 + RANDOM % 20000))
SlurmdPort=$((40001 + RANDOM % 20000))
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF"
  for _ in $(seq 100); do
    if sinfo -h -N -o '%T' 2>/dev/null | grep -qx idle; then echo "slurm fixture: node $node idle"; return 0; fi
    sleep 0.3
  done
  echo "slurm fixture: node $node not idle after 30 s (logs in $dir):"
  sinfo -N 2>&1 || true
  tail -n 5 "$dir/slurmctld.log" "$dir/slurmd.log" 2>/dev/null || true
  stop
  return 1
}

case "$verb" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: slurm_fixture.sh start|stop DIR"; exit 2 ;;
esac
