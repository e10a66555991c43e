#!/usr/bin/env bash
# CTest (issue 17): `evaluate --shard K/N` run shard after shard and joined by `merge evaluate`
# stores the experiment the unsharded run stores (the same results and options, the same
# predictions in the same order), for N = 1, 2, 3 and 7; a shard killed in the middle is named as
# missing and its rerun accepted; shards of another run, a renamed or cut shard, a changed dataset
# and a taken name are refused with one line, leaving the project as it was.
# usage: check_evaluate_shards.sh TESSERA TINY_PROJECT_DIR OUT_DIR
set -euo pipefail
tessera=$1 tiny=$2 out=$3
source "$(dirname "$(readlink -f "$0")")/shard_checks.sh"
rm -rf "$out"
mkdir -p "$out"
cd "$out"
cp "$tiny/project.db" p.db
cp "$tiny/tiny.h5" tiny.h5

options=(--dataset tiny.h5 --cache cache --grid demo --rounds 2)
shard() { "$tessera" evaluate "${options[@]}" -q "$@" >/dev/null; }
merge() { "$tessera" merge evaluate --project p.db -q "$@" >/dev/null; }
"$tessera" evaluate --project p.db "${options[@]}" --name whole -q >/dev/null
for n in 1 2 3 7; do
  for ((k = 0; k < n; ++k)); do shard --shard "$k/$n" --shard-dir "shards$n"; done
  merge --shard-dir "shards$n" --name "merged$n"
  same_experiment p.db whole "merged$n"
done

# A shard killed while it trains leaves no shard file; the merge names it, its rerun is taken.
# It is killed as soon as it has kept the dataset's hash in the folder, before it trains: a fixed
# delay let a fast machine finish the shard first.
mkdir killed
cp shards3/*shard-0-of-3* shards3/*shard-2-of-3* killed/
"$tessera" evaluate "${options[@]}" --shard 1/3 --shard-dir killed --threads 1 -q >/dev/null &
kill_when "killed/hash-*.txt" $!
refuses "shard 1 of 3 has not finished" merge --shard-dir killed --name after_kill
shard --shard 1/3 --shard-dir killed
merge --shard-dir killed --name after_kill
same_experiment p.db whole after_kill

before=$(md5sum p.db)
mkdir other
shard --shard 0/2 --shard-dir other --seed 9
cp other/*shard-0-of-2* shards3/
refuses "different runs" merge --shard-dir shards3 --name mixed
rm shards3/*shard-0-of-2*
cp shards3/*shard-1-of-3* shard1.keep
cp other/*shard-0-of-2* "$(ls shards3/*shard-1-of-3*)"
refuses "of the run its name says" merge --shard-dir shards3 --name renamed
cp shard1.keep "$(ls shards3/*shard-1-of-3*)"
head -c 1000 shard1.keep >"$(ls shards3/*shard-1-of-3*)"
refuses "is not an evaluate shard" merge --shard-dir shards3 --name cut
cp shard1.keep "$(ls shards3/*shard-1-of-3*)"
refuses "already an experiment named 'merged3'" merge --shard-dir shards3 --name merged3
printf 'x' >>tiny.h5
refuses "tiny.h5" merge --shard-dir shards3 --name changed
[ "$(md5sum p.db)" = "$before" ] || fail "a refused merge changed the project"
refuses "needs --shard-dir" "$tessera" evaluate "${options[@]}" --shard 0/2
refuses "give --cache DIR" "$tessera" evaluate --dataset tiny.h5 --shard 0/2 --shard-dir s
echo "shards of another run, a renamed or cut shard, a changed dataset and a taken name are refused"
cd / && rm -rf "$out"
