#!/usr/bin/env bash
# One shard of `tessera evaluate` as a task of a Slurm array job (docs/scaling.md):
#   sbatch --array=0-$((N - 1)) evaluate.sbatch N DATASET CACHE_DIR SHARD_DIR [OPTION...]
# Task K runs every N-th item from K into SHARD_DIR, reading no project. The feature matrices
# should be in CACHE_DIR already (plan.sh evaluate computes them first, as shards too).
#SBATCH --job-name=tessera-evaluate
#SBATCH --cpus-per-task=1
#SBATCH --output=tessera-evaluate-%A_%a.out
set -euo pipefail
count=$1 dataset=$2 cache=$3 shards=$4
shift 4
exec "${TESSERA:-tessera}" evaluate --dataset "$dataset" --cache "$cache" \
  --shard "$SLURM_ARRAY_TASK_ID/$count" --shard-dir "$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  -q "$@"
