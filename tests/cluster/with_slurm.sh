#!/usr/bin/env bash
# Runs COMMAND... against a real single-node Slurm started for it, then stops it.
#
#   tests/cluster/with_slurm.sh COMMAND [ARGS...]
#
# Starts, as root, Debian 12's munged, slurmctld and slurmd (slurm-wlm 22.05) for
# this host, with the machine's CPUs, ProctrackType=proctrack/linuxproc and no
# cgroups, every file (keys, sockets, state, spool, logs) in one temporary folder,
# on free TCP ports, so it touches nothing of the system's own configuration.
# COMMAND sees SLURM_CONF (so sbatch, squeue, scancel, ... talk to this cluster),
# HRCSCAN_TEST_SLURM_DIR (the folder) and HRCSCAN_TEST_SLURM_PARTITION.
# Everything is stopped at the end whatever happens: an EXIT/INT/TERM trap, and a
# watchdog in its own session for a SIGKILL of this script (ctest's timeout).
# Exit status: COMMAND's; 1 if the cluster could not be started (with the daemon's
# log). Without root or the packages it exits 1 naming what is missing when CI is
# set (.ci/run sets it), and 77 (ctest's SKIP_RETURN_CODE, "skipped") otherwise.
set -euo pipefail

fail_setup() {
  echo "with_slurm: $*" >&2
  if [ "${CI:-}" = "true" ]; then exit 1; fi
  echo "with_slurm: skipped (outside CI); CI=true makes this a failure" >&2
  exit 77
}

[ $# -ge 1 ] || { echo "usage: with_slurm.sh COMMAND [ARGS...]" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || fail_setup "needs root to start slurmd (id -u is $(id -u))"
for b in /usr/sbin/munged /usr/sbin/mungekey /usr/sbin/slurmctld /usr/sbin/slurmd /usr/bin/sbatch /usr/bin/scontrol; do
  [ -x "$b" ] || fail_setup "$b missing: install slurm-wlm and munge (scripts/setup)"
done

DIR="$(mktemp -d /tmp/hrcscan-slurm.XXXXXX)"
chmod 0755 "$DIR"
mkdir -p "$DIR/munge" "$DIR/state" "$DIR/spool" "$DIR/log"
chmod 0700 "$DIR/munge"

stop_cluster() {
  # Jobs first (linuxproc: killing slurmd leaves them running), then the daemons.
  if [ -f "$DIR/slurm.conf" ] && [ -f "$DIR/slurmctld.pid" ]; then
    SLURM_CONF="$DIR/slurm.conf" timeout 5 scancel --quiet --full --user=root 2>/dev/null || true
    for _ in 1 2 3 4 5 6 7 8 9 10; do
      [ -z "$(SLURM_CONF="$DIR/slurm.conf" timeout 5 squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  for f in slurmd slurmctld munged; do
    local pidfile="$DIR/$f.pid"
    [ "$f" = munged ] && pidfile="$DIR/munge/munged.pid"
    if [ -f "$pidfile" ]; then
      local pid; pid="$(cat "$pidfile")"
      kill "$pid" 2>/dev/null || true
      for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  # A job step that outlived scancel (none expected): its slurmstepd names our spool.
  for pid in $(pgrep -f "slurmstepd.*" 2>/dev/null || true); do
    if tr '\0' ' ' < "/proc/$pid/environ" 2>/dev/null | grep -q "SLURM_CONF=$DIR/slurm.conf"; then kill -9 "$pid" 2>/dev/null || true; fi
  done
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_cluster
  if [ -n "${WATCHDOG:-}" ]; then kill "$WATCHDOG" 2>/dev/null || true; fi
  if [ "${HRCSCAN_TEST_SLURM_KEEP:-0}" = 1 ]; then echo "with_slurm: kept $DIR" >&2; else rm -rf "$DIR"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Two free ports (bind to 0, read what the kernel gave, release).
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
CPUS="$(nproc)"
MEM_MB="$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)"
NODE="$(hostname -s)"

/usr/sbin/mungekey --create --keyfile="$DIR/munge/munge.key" --force
chmod 0400 "$DIR/munge/munge.key"
cat > "$DIR/slurm.conf" <<EOF
# A throwaway single-node cluster for hrcscan's tests (tests/cluster/with_slurm.sh).
ClusterName=hrcscan-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
MinJobAge=300
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$DIR/slurm.conf"
export HRCSCAN_TEST_SLURM_DIR="$DIR"
export HRCSCAN_TEST_SLURM_PARTITION=test

# The watchdog: if this script dies without running its trap (SIGKILL), stop the cluster.
SELF=$$
setsid bash -c '
  while kill -0 '"$SELF"' 2>/dev/null; do sleep 1; done
  [ -d "'"$DIR"'" ] || exit 0
  export SLURM_CONF="'"$DIR"'/slurm.conf"
  timeout 5 scancel --quiet --full --user=root 2>/dev/null; sleep 1
  for p in "'"$DIR"'/slurmd.pid" "'"$DIR"'/slurmctld.pid" "'"$DIR"'/munge/munged.pid"; do
    [ -f "$p" ] && kill -9 "$(cat "$p")" 2>/dev/null
  done
  rm -rf "'"$DIR"'"' </dev/null >/dev/null 2>&1 &
WATCHDOG=$!

started() { echo "with_slurm: $1 did not start; its log:" >&2; tail -20 "$2" >&2 || true; exit 1; }
/usr/sbin/munged --force --key-file="$DIR/munge/munge.key" --socket="$DIR/munge/munge.socket" \
  --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/munged.seed" \
  || started munged "$DIR/log/munged.log"
/usr/sbin/slurmctld -f "$SLURM_CONF" -i || started slurmctld "$DIR/log/slurmctld.log"
/usr/sbin/slurmd -f "$SLURM_CONF" -N "$NODE" || started slurmd "$DIR/log/slurmd.log"

# Ready when the node is idle (slurmd registered): at most 30 s.
for i in $(seq 1 60); do
  state="$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null || true)"
  [ "$state" = "idle" ] && break
  [ "$i" -eq 60 ] && { echo "with_slurm: node $NODE is '$state' after 30 s" >&2; tail -20 "$DIR/log/slurmctld.log" "$DIR/log/slurmd.log" >&2; exit 1; }
  sleep 0.5
done
echo "with_slurm: cluster up in $DIR (node $NODE, $CPUS CPUs, slurmctld port $CTLD_PORT)" >&2

set +e
"$@"
rc=$?
set -e
exit "$rc"
