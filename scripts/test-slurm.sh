#!/usr/bin/env bash
# A real SLURM test of `gearwhirl slurm` on this machine (Debian, root): installs slurm-wlm
# and munge, starts a single-node controller and daemon (state under /tmp), submits a sweep
# as a 3-task job array plus the dependent merge job, waits for the merge, compares the merged
# result with an unsharded run byte for byte on every data and figure file, prints the
# timings, and stops the daemons it started.
#
#   scripts/test-slurm.sh                       # 120-point speed sweep (about 1.5 min)
#   STEPS=12 TRANSIENT=20 RECORDED=5 scripts/test-slurm.sh     # a quick check (about 10 s)
#
# Environment: GEARWHIRL (the binary; default target/release/gearwhirl, built if missing),
# STEPS (sweep points, 120), TRANSIENT / RECORDED (revolutions per point, 200 / 50),
# SHARDS (3), CPUS_PER_TASK (2: one task at a time on the 2-CPU node, each on both cores;
# 1 runs two tasks at once, one core each), WORK (scratch folder, /tmp/gearwhirl-slurm-test),
# SKIP_INSTALL=1 (slurm-wlm and munge already installed).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
STEPS=${STEPS:-120}
TRANSIENT=${TRANSIENT:-200}
RECORDED=${RECORDED:-50}
SHARDS=${SHARDS:-3}
CPUS_PER_TASK=${CPUS_PER_TASK:-2}
WORK=${WORK:-/tmp/gearwhirl-slurm-test}
STATE=$WORK/slurm-state
GEARWHIRL=${GEARWHIRL:-$ROOT/target/release/gearwhirl}
T0=$(date +%s.%N)
since() { echo "$(date +%s.%N) - $1" | bc; }

if [ ! -x "$GEARWHIRL" ]; then
  (cd "$ROOT" && cargo build --release -p gearwhirl-cli)
fi

if ! "$GEARWHIRL" slurm --help >/dev/null 2>&1; then
  echo "$GEARWHIRL has no \`slurm\` command: rebuild it (cargo build --release -p gearwhirl-cli) or set GEARWHIRL" >&2
  exit 1
fi

if [ "${SKIP_INSTALL:-0}" != 1 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq slurm-wlm munge bc >/dev/null
fi

if pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null; then
  echo "a slurmctld or slurmd is already running: stop it first (this script starts its own)" >&2
  exit 1
fi
rm -rf "$WORK"
mkdir -p "$STATE"/{ctld,slurmd} "$WORK"

# --- munge -----------------------------------------------------------------------------
mkdir -p /run/munge /var/log/munge /var/lib/munge /etc/munge
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown -R munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge
chmod 0700 /etc/munge /var/lib/munge /var/log/munge
chmod 0400 /etc/munge/munge.key
chmod 0755 /run/munge
MUNGE_PID=
if ! munge -n >/dev/null 2>&1; then
  runuser -u munge -- /usr/sbin/munged
  sleep 1
  MUNGE_PID=$(cat /run/munge/munged.pid)
fi
munge -n | unmunge >/dev/null

# --- a single-node cluster -----------------------------------------------------------------
CONF=$STATE/slurm.conf
cat >"$CONF" <<EOF
ClusterName=gearwhirl-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=${SCHEDULER_PARAMETERS:-batch_sched_delay=0,sched_min_interval=0}
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$CONF
CTLD_PID=
SLURMD_PID=
stop() {
  # The daemons this script started, by their pid files' ids; wait until they are gone.
  for pid in $SLURMD_PID $CTLD_PID $MUNGE_PID; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in $SLURMD_PID $CTLD_PID $MUNGE_PID; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
  done
}
trap stop EXIT
T_START=$(date +%s.%N)
slurmctld -f "$CONF"
sleep 1
CTLD_PID=$(cat "$STATE/slurmctld.pid")
slurmd -f "$CONF" -N localhost
for _ in $(seq 60); do
  [ -s "$STATE/slurmd.pid" ] && sinfo -h -N -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.5
done
SLURMD_PID=$(cat "$STATE/slurmd.pid")
sinfo -N
echo "daemons up in $(since "$T_START") s"

# --- the study -------------------------------------------------------------------------
STUDY=$WORK/sweep.toml
cat >"$STUDY" <<EOF
preset = "water-gear-rotor"
title = "SLURM test sweep"

[integration]
transient_revolutions = $TRANSIENT
recorded_revolutions = $RECORDED

[[analysis]]
kind = "bifurcation"
param = "s"
from = 0.10
to = 6.10
steps = $STEPS
signals = ["x_b", "x_g", "x_r"]
EOF

# --- one 2-core run ------------------------------------------------------------------------
T=$(date +%s.%N)
"$GEARWHIRL" run "$STUDY" --threads 2 --out "$WORK/unsharded" 2>"$WORK/unsharded.log"
SINGLE=$(since "$T")
echo "unsharded 2-core run: $SINGLE s"

# --- the sharded run through SLURM -------------------------------------------------------------
T=$(date +%s.%N)
SUBMIT=$("$GEARWHIRL" slurm "$STUDY" --shards "$SHARDS" --cpus-per-task "$CPUS_PER_TASK" \
  --partition debug --time 01:00:00 --out "$WORK/cluster" --submit --json)
echo "$SUBMIT"
MERGE_JOB=$(echo "$SUBMIT" | sed -E 's/.*"merge_job":([0-9]+).*/\1/')
ARRAY_JOB=$(echo "$SUBMIT" | sed -E 's/.*"array_job":([0-9]+).*/\1/')
while squeue -h -j "$ARRAY_JOB,$MERGE_JOB" 2>/dev/null | grep -q .; do sleep 0.5; done
SHARDED=$(since "$T")
echo "job timeline (submitted at $(date -d @"${T%.*}" +%T)):"
for j in "$ARRAY_JOB" "$MERGE_JOB"; do
  scontrol -o show job "$j" 2>/dev/null | grep -oE '(^| )(JobId|StartTime|EndTime)=[^ ]*' \
    | paste -d' ' - - - || true
done
STATE_OF_MERGE=$(scontrol show job "$MERGE_JOB" 2>/dev/null | grep -o 'JobState=[A-Z_]*' || true)
echo "sharded SLURM run ($SHARDS tasks + merge): $SHARDED s (merge job $MERGE_JOB ${STATE_OF_MERGE:-})"
if [ ! -f "$WORK/cluster/result/manifest.json" ]; then
  echo "FAIL: no merged result; logs:" >&2
  tail -n 20 "$WORK"/cluster/logs/* "$STATE"/slurmctld.log >&2 || true
  exit 1
fi

# --- compare -----------------------------------------------------------------------------
FAILED=0
COMPARED=0
cd "$WORK/unsharded"
for f in $(find . -type f ! -name manifest.json ! -path './points/*' | sort); do
  if cmp -s "$f" "$WORK/cluster/result/$f"; then
    COMPARED=$((COMPARED + 1))
  else
    echo "DIFFERS: $f" >&2
    FAILED=1
  fi
done
N_POINTS=$(find ./points -type f | wc -l)
N_MERGED=$(find "$WORK/cluster/result/points" -type f | wc -l)
[ "$N_POINTS" = "$N_MERGED" ] || { echo "point files: $N_POINTS vs $N_MERGED" >&2; FAILED=1; }
cd - >/dev/null
echo "compared $COMPARED data and figure files byte for byte (cmp), $N_POINTS point files counted"
for k in $(seq "$SHARDS"); do
  grep -h "shard $k/" "$WORK/cluster/logs/shard-$k.out" || true
done
echo "timings: unsharded 2-core $SINGLE s; sharded via SLURM $SHARDED s (ratio $(echo "scale=2; $SHARDED / $SINGLE" | bc)); total script $(since "$T0") s"
if [ "$FAILED" = 0 ]; then
  echo "PASS: the merged SLURM result equals the unsharded run"
else
  echo "FAIL: the merged result differs" >&2
  exit 1
fi
