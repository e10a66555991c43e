#!/usr/bin/env bash
# The merge after the array job of shard.sbatch, submitted with --dependency=afterok:<array job
# id> so that it runs once every shard has succeeded:
#   sbatch --dependency=afterok:JOB merge.sbatch JOB SHARD_DIR [OPTION...]
# runs `tessera merge JOB --shard-dir SHARD_DIR OPTION...` (synth: --out DIR; export: OUT.h5;
# detect: --project P, which it writes: run it where SQLite's locks work, docs/scaling.md).
#SBATCH --job-name=tessera-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=tessera-merge-%j.out
set -euo pipefail
job=$1 shards=$2
shift 2
exec "${TESSERA:-tessera}" merge "$job" --shard-dir "$shards" "$@" -q
