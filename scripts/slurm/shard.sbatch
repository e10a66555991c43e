#!/usr/bin/env bash
# One shard of `tessera synth`, `export` or `detect` as a task of a Slurm array job
# (docs/scaling.md):
#   sbatch --array=0-$((N - 1)) shard.sbatch JOB N SHARD_DIR [OPTION...]
# Task K runs `tessera JOB OPTION... --shard K/N --shard-dir SHARD_DIR`; export and detect read
# the project as an immutable snapshot and do not write it. $TESSERA names the program (default:
# tessera on PATH). SHARD_DIR and every input must be on storage every node sees.
#SBATCH --job-name=tessera-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=tessera-shard-%A_%a.out
set -euo pipefail
job=$1 count=$2 shards=$3
shift 3
exec "${TESSERA:-tessera}" "$job" "$@" --shard "$SLURM_ARRAY_TASK_ID/$count" --shard-dir "$shards" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" -q
