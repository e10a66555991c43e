#!/usr/bin/env bash
# What sharding costs (docs/scaling.md, What limits the speed-up): each job run whole and as N
# shards one after another, one thread each, and the CPU time (user + system) of each summed;
# then the merge. Jobs: the feature cache and evaluate (gender, --grid demo, 2 rounds) on DATASET
# (the demo set's demo.h5), synth of CONFIG, export and detect of PROJECT with MODEL.
# usage: bench/time_shards.sh TESSERA WORK_DIR N DATASET CONFIG PROJECT MODEL
set -euo pipefail
tessera=$(readlink -f "$1") work=$2 n=$3
dataset=$(readlink -f "$4") config=$(readlink -f "$5") project=$(readlink -f "$6")
model=$(readlink -f "$7")
# JOBS (default all): which of features-cache evaluate synth export detect to time.
jobs=${JOBS:-features-cache evaluate synth export detect}
wanted() { [[ " $jobs " == *" $1 "* ]]; }
rm -rf "$work"
mkdir -p "$work"
cd "$work"
TIMEFORMAT='%U %S %R'
# cpu LABEL COMMAND...: runs it, prints LABEL with its CPU and wall seconds.
cpu() {
  local label=$1 times
  shift
  times=$({ time "$@" >/dev/null; } 2>&1 | tail -1)
  read -r user system wall <<<"$times"
  printf '%-34s cpu %7.2f s  wall %7.2f s\n' "$label" "$(awk "BEGIN { print $user + $system }")" "$wall"
}
# shards LABEL COMMAND...: N shards of the command in turn, their CPU summed.
shards() {
  local label=$1 sum=0 times
  shift
  for ((k = 0; k < n; ++k)); do
    times=$({ time "$@" --shard "$k/$n" >/dev/null; } 2>&1 | tail -1)
    read -r user system wall <<<"$times"
    sum=$(awk "BEGIN { print $sum + $user + $system }")
  done
  printf '%-34s cpu %7.2f s  (%d shards in turn)\n' "$label" "$sum" "$n"
}

if wanted features-cache; then
cpu "features-cache whole" "$tessera" features-cache --dataset "$dataset" --cache whole_cache \
  --threads 1 -q
shards "features-cache shards" "$tessera" features-cache --dataset "$dataset" --cache sharded \
  --shard-dir fc --threads 1 -q
cpu "merge features-cache" "$tessera" merge features-cache --shard-dir fc --cache sharded
rm -rf sharded fc
fi
if wanted evaluate; then
# Both matrices in the cache first, as plan.sh evaluate computes them.
for features in ycbcr baseline; do
  "$tessera" features-cache --dataset "$dataset" --cache whole_cache --features $features -q >/dev/null
done
evaluate=(evaluate --dataset "$dataset" --cache whole_cache --attributes gender --grid demo
  --rounds 2 --threads 1 -q)
cp "$project" p.db
cpu "evaluate whole" "$tessera" "${evaluate[@]}" --project p.db --name whole
rm -f whole_cache/hog-*.f32  # the shards compute the HOG descriptors as the whole run did
shards "evaluate shards" "$tessera" "${evaluate[@]}" --shard-dir ev
cpu "merge evaluate" "$tessera" merge evaluate --project p.db --shard-dir ev --name merged -q
fi

if wanted synth; then
cpu "synth whole" "$tessera" synth --config "$config" --out synth_whole --threads 1 -q
shards "synth shards" "$tessera" synth --config "$config" --shard-dir sy --threads 1 -q
cpu "merge synth" "$tessera" merge synth --shard-dir sy --out synth_merged -q
rm -rf synth_whole synth_merged sy
fi

if wanted export; then
cpu "export whole" "$tessera" export --project "$project" whole.h5 --threads 1 -q
shards "export shards" "$tessera" export --project "$project" --shard-dir ex --threads 1 -q
cpu "merge export" "$tessera" merge export --shard-dir ex merged.h5 -q
rm -rf whole.h5 merged.h5 ex
fi

if wanted detect; then
cp "$project" d_whole.db
cp "$project" d_merged.db
cpu "detect whole" "$tessera" detect --project d_whole.db --model "$model" --threads 1 -q
shards "detect shards" "$tessera" detect --project d_merged.db --model "$model" --shard-dir de \
  --threads 1 -q
cpu "merge detect" "$tessera" merge detect --project d_merged.db --shard-dir de -q
fi
