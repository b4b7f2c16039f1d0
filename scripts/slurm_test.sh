#!/usr/bin/env bash
# A real Slurm cluster on localhost, one node (Debian's slurm-wlm and munge,
# installed by scripts/setup.sh): `hstbench slurm` submits a small campaign
# as a preparation job, a 3-task array and a merge that depends on it; the
# merged folder must hold the same runs with the same results as the
# unsharded run, timing columns aside. The daemons run from a temporary
# folder (their own munge key and socket, ports, state and logs) and are
# stopped by their pids at the end, so nothing else on the machine is
# touched. Needs root (slurmd runs jobs as their user) and the release build.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
hstbench=$repo/build/release/benchmarks/hstbench
[ -x "$hstbench" ] || { echo "slurm_test: build the release preset first" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "slurm_test: needs root (slurmd)" >&2; exit 2; }

work=$(mktemp -d /tmp/hstbench-slurm.XXXXXX)
started=()  # pid files of what this script started
stop_cluster() {
  for pid_file in "${started[@]}"; do
    if [ -s "$pid_file" ]; then kill "$(cat "$pid_file")" 2>/dev/null || true; fi
  done
  sleep 1
  rm -rf "$work"
}
trap stop_cluster EXIT

# munge: a key of its own, a socket in the folder (--force: as root).
mkdir -m 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
socket=$work/munge/munge.socket
munged --force --socket="$socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" \
  --log-file="$work/munge/munged.log"
started+=("$work/munge/munged.pid")

# slurm: ports of this run's own, no cgroups (a container has none to give).
host=$(hostname -s)
port=$((20000 + ($$ % 5000) * 2))
mkdir -p "$work/state" "$work/spool" "$work/log"
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=hstbench
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld
started+=("$work/slurmctld.pid")
slurmd
started+=("$work/slurmd.pid")
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || { echo "slurm_test: the node never became idle" >&2; tail -20 "$work"/log/*.log >&2; exit 1; }

# A small campaign: three closed-loop runs (one per seed) and an open-loop
# problem set, which the preparation job builds for the shards to reuse.
cat >"$work/campaign.yaml" <<EOF
campaign: slurm_smoke
output: unused
seeds: [1, 2, 3]
controllers:
  - name: newton
    solver: projected_newton
scenarios:
  - file: $repo/configs/scenarios/velocity_constant.yaml
    set: {duration_s: 0.3, settling_time_s: 0.1}
open_loop:
  repeats: 1
  problem_sets:
    - name: random
      random: {count: 2, seed: 5}
EOF
submitted=$("$hstbench" slurm "$work/campaign.yaml" --shards 3 -o "$work/study" --time 10:00 2>&1)
echo "$submitted"
merge_job=$(echo "$submitted" | sed -n 's/.*merge \([0-9][0-9]*\).*/\1/p')
[ -n "$merge_job" ] || { echo "slurm_test: no merge job was submitted" >&2; exit 1; }
state=
for _ in $(seq 300); do
  state=$(scontrol show job "$merge_job" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case "$state" in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) break ;; esac
  sleep 1
done
if [ "$state" != COMPLETED ]; then
  echo "slurm_test: the merge job ended $state" >&2
  squeue >&2 || true
  cat "$work"/study/slurm/*.out >&2 || true
  exit 1
fi

# The same campaign, unsharded, on this machine.
"$hstbench" run "$work/campaign.yaml" -o "$work/whole" 2>/dev/null
# The columns that hold times differ between any two runs.
without_times() {
  awk 'BEGIN { FS = OFS = "," }
       NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = ($i !~ /(time|wall|deadline)/) }
       { line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line (line == "" ? "" : OFS) $i
         print line }' "$1"
}
status=0
diff <(cd "$work/study/merged" && ls runs open_loop) <(cd "$work/whole" && ls runs open_loop) ||
  status=1
for file in summary.csv open_loop_summary.csv; do
  diff <(without_times "$work/study/merged/$file") <(without_times "$work/whole/$file") || status=1
done
grep -q '"status": "complete"' "$work/study/merged/manifest.json" || status=1
for shard in 1 2 3; do  # each shard took the prepared set instead of building it
  ! grep -q '"problem set random' "$work/study/slurm/shard-$shard-"*.out || status=1
done
if [ "$status" -ne 0 ]; then
  echo "slurm_test: the merged study differs from the unsharded run" >&2
  exit 1
fi
echo "slurm_test: 3 shards on Slurm, merged after the array, equal the unsharded run"
