#!/usr/bin/env bash
# A labelled dataset generated as a Slurm array job: task K of N makes shard K/N
# (items i with i % N == K - 1) into one directory on a shared filesystem. After the
# whole array, `handloop dataset --finalize --verify --out DIR` joins the manifests
# (ci/slurm_dataset.sh submits that as a job depending on this one).
#
#   sbatch --array=1-N [--export=ALL,HANDLOOP=...,DATASET_DIR=...,COUNT=...,CONFIG=...] \
#     ci/examples/slurm_dataset.sbatch
#
# Every task is a pure function of (config, seed, item): a task that fails or is
# preempted is simply run again (`scontrol requeue`), and it resumes its shard.
#SBATCH --job-name=handloop-dataset
#SBATCH --cpus-per-task=1
#SBATCH --requeue
set -euo pipefail
handloop="${HANDLOOP:-handloop}"
config=()
if [ -n "${CONFIG:-}" ]; then config=(--config "$CONFIG"); fi
"$handloop" dataset "${config[@]}" --count "${COUNT:?COUNT: items in the dataset}" \
  --out "${DATASET_DIR:?DATASET_DIR: the shared output directory}" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
