#!/usr/bin/env bash
# One shard of `tessera features-cache` as a task of a Slurm array job (docs/scaling.md):
#   sbatch --array=0-$((N - 1)) features_cache.sbatch N DATASET CACHE_DIR SHARD_DIR [OPTION...]
# Task K computes shard K of N into SHARD_DIR; the OPTIONs (--features, --frame-step, --box,
# --theta) must be those the merge's users (train, evaluate) give. $TESSERA names the program
# (default: tessera on PATH). CACHE_DIR and SHARD_DIR must be on storage every node sees.
#SBATCH --job-name=tessera-features
#SBATCH --cpus-per-task=1
#SBATCH --output=tessera-features-%A_%a.out
set -euo pipefail
count=$1 dataset=$2 cache=$3 shards=$4
shift 4
exec "${TESSERA:-tessera}" features-cache --dataset "$dataset" --cache "$cache" \
  --shard "$SLURM_ARRAY_TASK_ID/$count" --shard-dir "$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  -q "$@"
