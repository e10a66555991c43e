#!/usr/bin/env bash
# The merge after the array job of features_cache.sbatch, submitted with
# --dependency=afterok:<array job id> so that it runs once every shard has succeeded:
#   sbatch --dependency=afterok:JOB merge_features_cache.sbatch CACHE_DIR SHARD_DIR
#SBATCH --job-name=tessera-features-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=tessera-features-merge-%j.out
set -euo pipefail
exec "${TESSERA:-tessera}" merge features-cache --shard-dir "$2" --cache "$1"
