#!/usr/bin/env bash
# The merge after the array job of evaluate.sbatch (--dependency=afterok:<array job id>): one
# experiment in the project, the only job that writes it. SQLite needs working locks where the
# project lives: run it where the project is local, not over NFS (docs/scaling.md).
#   sbatch --dependency=afterok:JOB merge_evaluate.sbatch PROJECT SHARD_DIR NAME
#SBATCH --job-name=tessera-evaluate-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=tessera-evaluate-merge-%j.out
set -euo pipefail
exec "${TESSERA:-tessera}" merge evaluate --project "$1" --shard-dir "$2" --name "$3" -q
