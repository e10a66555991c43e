#!/usr/bin/env bash
# Prints the sbatch commands that run a Tessera job as N shards and merge them (docs/scaling.md,
# Slurm); pipe them to `sh` to submit. The last command prints the id of the final merge job.
#   plan.sh features-cache N DATASET CACHE_DIR SHARD_DIR [FEATURES-CACHE OPTION...]
#   plan.sh evaluate N DATASET CACHE_DIR SHARD_DIR PROJECT NAME [EVALUATE OPTION...]
#   plan.sh synth N SHARD_DIR OUT [SYNTH OPTION...]
#   plan.sh export N SHARD_DIR PROJECT OUT.h5 [EXPORT OPTION...]
#   plan.sh detect N SHARD_DIR PROJECT [DETECT OPTION...]
# evaluate first computes both feature matrices (with and without the z scaling) as N shards
# each and merges them into CACHE_DIR, then runs the evaluation's N shards and merges them into
# experiment NAME of PROJECT; each step waits for the one before (afterok).
set -euo pipefail
usage="usage: plan.sh features-cache N DATASET CACHE_DIR SHARD_DIR [OPTION...]
       plan.sh evaluate N DATASET CACHE_DIR SHARD_DIR PROJECT NAME [OPTION...]
       plan.sh synth N SHARD_DIR OUT [OPTION...]
       plan.sh export N SHARD_DIR PROJECT OUT.h5 [OPTION...]
       plan.sh detect N SHARD_DIR PROJECT [OPTION...]"
here=$(cd "$(dirname "$0")" && pwd)
job=${1:-}
[ $# -ge 4 ] || { echo "$usage" >&2; exit 2; }
count=$2
[[ $count =~ ^[1-9][0-9]*$ ]] || { echo "plan.sh: N must be a positive number, not '$count'" >&2; exit 2; }
last=$((count - 1))

quoted() { local a out=""; for a in "$@"; do out+=" $(printf '%q' "$a")"; done; printf '%s' "$out"; }
# The array job of shard.sbatch and its merge: shard_jobs JOB SHARD_DIR "MERGE OPTIONS" OPTION...
shard_jobs() {
  local name=$1 shard_dir=$2 merge_options=$3
  shift 3
  printf 'array=$(sbatch --parsable --array=0-%d%s)\n' "$last" \
    "$(quoted "$here/shard.sbatch" "$name" "$count" "$shard_dir" "$@")"
  printf 'sbatch --parsable --dependency=afterok:"${array%%%%;*}"%s%s\n' \
    "$(quoted "$here/merge.sbatch" "$name" "$shard_dir")" "$merge_options"
}
# The array job and its merge for one feature matrix; sets the shell variable $2 to the merge's id.
cache_jobs() {
  local shard_dir=$1 variable=$2
  shift 2
  printf 'array=$(sbatch --parsable --array=0-%d%s)\n' "$last" \
    "$(quoted "$here/features_cache.sbatch" "$count" "$dataset" "$cache" "$shard_dir" "$@")"
  printf '%s=$(sbatch --parsable --dependency=afterok:"${array%%%%;*}"%s)\n' "$variable" \
    "$(quoted "$here/merge_features_cache.sbatch" "$cache" "$shard_dir")"
}

case $job in
  synth)
    shards=$3 out=$4
    shift 4
    shard_jobs synth "$shards" "$(quoted --out "$out")" "$@"
    exit 0
    ;;
  export)
    [ $# -ge 5 ] || { echo "$usage" >&2; exit 2; }
    shards=$3 project=$4 out=$5
    shift 5
    shard_jobs export "$shards" "$(quoted "$out")" --project "$project" "$@"
    exit 0
    ;;
  detect)
    shards=$3 project=$4
    shift 4
    shard_jobs detect "$shards" "$(quoted --project "$project")" --project "$project" "$@"
    exit 0
    ;;
esac
[ $# -ge 5 ] || { echo "$usage" >&2; exit 2; }
dataset=$3 cache=$4 shards=$5
case $job in
  features-cache)
    shift 5
    cache_jobs "$shards" merged "$@"
    printf 'echo "$merged"\n'
    ;;
  evaluate)
    [ $# -ge 7 ] || { echo "$usage" >&2; exit 2; }
    project=$6 name=$7
    shift 7
    # What the matrices depend on, taken from the evaluation's options.
    matrix=()
    while [ $# -gt 0 ]; do
      case $1 in
        --frame-step | --box | --theta) matrix+=("$1" "${2:?$1 needs a value}"); rest+=("$1" "$2"); shift 2 ;;
        --frame-step=* | --box=* | --theta=*) matrix+=("$1"); rest+=("$1"); shift ;;
        *) rest+=("$1"); shift ;;
      esac
    done
    cache_jobs "$shards/cache-scaled" scaled --features ycbcr ${matrix[@]+"${matrix[@]}"}
    cache_jobs "$shards/cache-plain" plain --features baseline ${matrix[@]+"${matrix[@]}"}
    printf 'array=$(sbatch --parsable --dependency=afterok:"${scaled%%%%;*}":"${plain%%%%;*}" --array=0-%d%s)\n' \
      "$last" "$(quoted "$here/evaluate.sbatch" "$count" "$dataset" "$cache" "$shards/evaluate" ${rest[@]+"${rest[@]}"})"
    printf 'sbatch --parsable --dependency=afterok:"${array%%%%;*}"%s\n' \
      "$(quoted "$here/merge_evaluate.sbatch" "$project" "$shards/evaluate" "$name")"
    ;;
  *) echo "plan.sh: no sharded job '$job' (synth, export, detect, features-cache and evaluate are)" >&2; exit 2 ;;
esac
