#!/usr/bin/env bash
# CTest (issue 17): `features-cache --shard K/N` run shard after shard and joined by `merge
# features-cache` gives the very file the unsharded run writes, for N = 1, 2, 3 and 7; a shard
# killed in the middle is named as missing, and its rerun is accepted; shards of another run, a
# renamed one and a truncated one are refused with one line, and the merged file stays as it was.
# usage: check_feature_cache_shards.sh TESSERA DATASET OUT_DIR
set -euo pipefail
tessera=$1 dataset=$2 out=$3
source "$(dirname "$(readlink -f "$0")")/shard_checks.sh"
rm -rf "$out"
mkdir -p "$out"
cd "$out"

shard() { "$tessera" features-cache --dataset "$dataset" --cache whole -q "$@" >/dev/null; }

whole=$("$tessera" features-cache --dataset "$dataset" --cache whole -q)
for n in 1 2 3 7; do
  for ((k = 0; k < n; ++k)); do shard --shard "$k/$n" --shard-dir "shards$n"; done
  merged=$("$tessera" merge features-cache --shard-dir "shards$n" --cache "merged$n")
  cmp "$whole" "$merged" || fail "the merge of $n shards differs from the unsharded file"
  echo "$n shards: the merged file equals the unsharded one"
  [ "$n" -eq 3 ] || rm -rf "shards$n" "merged$n"
done

# A shard killed while it computes leaves only its temporary file, which the merge does not take.
mkdir killed
cp shards3/*shard-0-of-3* shards3/*shard-2-of-3* killed/
"$tessera" features-cache --dataset "$dataset" --cache whole --shard 1/3 --shard-dir killed \
  --threads 1 -q >/dev/null &
kill_when "killed/.*partial*" $!
compgen -G "killed/.*partial*" >/dev/null || fail "the killed shard left no temporary file"
refuses "shard 1 of 3 has not finished" "$tessera" merge features-cache --shard-dir killed \
  --cache merged3
shard --shard 1/3 --shard-dir killed
! compgen -G "killed/.*partial*" >/dev/null || fail "the rerun left the killed one's file"
"$tessera" merge features-cache --shard-dir killed --cache killed_merged >/dev/null
cmp "$whole" killed_merged/*.f32cache || fail "the merge after a rerun differs"
echo "a killed shard is named as missing, and its rerun merges to the same file"

# Shards of another run (another frame step) beside these, one of them renamed to pass for
# these, and a truncated one: each refused, the merged file untouched.
mkdir other
shard --shard 0/2 --shard-dir other --frame-step 3
cp other/*shard-0-of-2* shards3/
refuses "different runs" "$tessera" merge features-cache --shard-dir shards3 --cache merged3
rm shards3/*shard-0-of-2*
cp shards3/*shard-1-of-3* shard1.keep
cp other/*shard-0-of-2* "$(ls shards3/*shard-1-of-3*)"
refuses "of the run its name says" "$tessera" merge features-cache --shard-dir shards3 \
  --cache merged3
cp shard1.keep shards3/*shard-1-of-3*
truncate -s 100000 shards3/*shard-2-of-3*
refuses "is incomplete" "$tessera" merge features-cache --shard-dir shards3 --cache merged3
cmp "$whole" merged3/*.f32cache || fail "a refused merge changed the merged file"
refuses "needs --shard-dir" "$tessera" features-cache --dataset "$dataset" --shard 0/2
refuses "is not K/N" "$tessera" features-cache --dataset "$dataset" --shard 2/2 --shard-dir x
echo "shards of another run, a renamed and a truncated shard are refused"
cd / && rm -rf "$out"
