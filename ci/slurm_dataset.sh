#!/usr/bin/env bash
# A real Slurm run in CI: starts a single-node cluster from Debian's packages (munge,
# slurmctld and slurmd as root, a minimal slurm.conf in a temporary directory: a few
# seconds), generates a dataset with the array job ci/examples/slurm_dataset.sbatch
# (SHARDS tasks) and a finalize job depending on it, and checks that the merged
# result is, file for file, the dataset one process makes. Stops the daemons at the end.
#
# Usage: ci/slurm_dataset.sh [COUNT] [SHARDS]   (default 200 items in 4 shards)
# Needs build/tools/handloop (ci/build.sh; HANDLOOP=PATH for another). Run as root (CI is).
set -euo pipefail
cd "$(dirname "$0")/.."
count="${1:-200}"
shards="${2:-4}"
handloop="${HANDLOOP:-$PWD/build/tools/handloop}"
[ -x "$handloop" ] || { echo "slurm_dataset: build first (bash ci/build.sh)" >&2; exit 2; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurm-wlm munge >/dev/null
fi

work="$(mktemp -d /tmp/handloop-slurm.XXXXXX)"
export SLURM_CONF="$work/slurm.conf"
# The daemons stop with the script, however it ends (the work directory stays on a
# failure, for its logs).
stop() {
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid"; do
    if [ -f "$pid_file" ]; then kill "$(cat "$pid_file")" 2>/dev/null || true; fi
  done
  if [ -n "${munge_pid:-}" ]; then kill "$munge_pid" 2>/dev/null || true; fi
  sleep 1
}
trap stop EXIT

mkdir -p "$work/state" "$work/spool" "$work/munge"
cat >"$SLURM_CONF" <<CONF
ClusterName=handloop
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost CPUs=$(nproc) State=UNKNOWN
PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF

# munge: a key of our own, its socket in the work directory.
key="$work/munge/munge.key"
dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 400 "$key"
socket="$work/munge/munge.socket"
munged --force --key-file="$key" --socket="$socket" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/seed"
munge_pid="$(cat "$work/munge/munged.pid")"
# Slurm's munge plugin finds the socket through its config.
sed -i "s|^AuthType=auth/munge|AuthType=auth/munge\nAuthInfo=socket=$socket|" "$SLURM_CONF"

started=$(date +%s%N)
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N localhost
for _ in $(seq 1 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o %T | grep -q idle || { echo "slurm_dataset: the node never became idle" >&2; cat "$work"/*.log >&2; exit 1; }
echo "slurm_dataset: cluster up in $(( ($(date +%s%N) - started) / 1000000 )) ms"

out="$work/dataset"
array=$(sbatch --parsable --array="1-$shards" --output="$work/task-%a.log" \
  --export=ALL,HANDLOOP="$handloop",DATASET_DIR="$out",COUNT="$count" \
  ci/examples/slurm_dataset.sbatch)
# A failed task cancels the finalize job instead of leaving it pending forever.
final=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$work/finalize.log" \
  --wrap="$handloop dataset --finalize --verify --out $out")
for _ in $(seq 1 300); do
  squeue -h | grep -q . || break
  sleep 1
done
if squeue -h | grep -q .; then echo "slurm_dataset: jobs still queued after 5 min" >&2; exit 1; fi
cat "$work"/task-*.log
cat "$work/finalize.log"
sharded=$(grep -o 'checksum xxh3:[0-9a-f]*' "$work/finalize.log" || true)
[ -n "$sharded" ] || { echo "slurm_dataset: the finalize job ($final) did not finish" >&2; exit 1; }

"$handloop" dataset --count "$count" --out "$work/single" --threads "$(nproc)" >"$work/single.log"
single=$(grep -o 'checksum xxh3:[0-9a-f]*' "$work/single.log")
cmp "$out/manifest.jsonl" "$work/single/manifest.jsonl"
cmp "$out/annotations.jsonl" "$work/single/annotations.jsonl"
if [ "$sharded" != "$single" ]; then
  echo "slurm_dataset: the Slurm dataset ($sharded) differs from one process's ($single)" >&2
  exit 1
fi
echo "slurm_dataset: $shards Slurm array tasks made the $count items one process makes ($single)"
stop
trap - EXIT
rm -rf "$work"
