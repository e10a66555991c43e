#!/usr/bin/env bash
# CTest (issue 17): `export --shard K/N` run shard after shard, reading the project as an immutable
# snapshot, and joined by `merge export` gives the very file the unsharded export writes, for
# N = 1, 2, 3 and 7; a shard killed in the middle is named as missing and its rerun is accepted;
# shards of another run, a renamed one and a truncated one are refused with one line, and the
# merged file stays as it was; a project with a write-ahead log beside it is refused.
# usage: check_export_shards.sh TESSERA TINY_PROJECT_DIR OUT_DIR
set -euo pipefail
tessera=$1 tiny=$2 out=$3
source "$(dirname "$(readlink -f "$0")")/shard_checks.sh"
rm -rf "$out"
mkdir -p "$out"
cd "$out"
# A copy: other tests read the fixture project, and a reader's -wal would be refused here.
cp "$tiny/project.db" project.db

shard() { "$tessera" export --project project.db -q "$@"; }

"$tessera" export --project project.db -q whole.h5
for n in 1 2 3 7; do
  for ((k = 0; k < n; ++k)); do shard --shard "$k/$n" --shard-dir "shards$n"; done
  "$tessera" merge export --shard-dir "shards$n" "merged$n.h5" -q
  cmp whole.h5 "merged$n.h5" || fail "the merge of $n shards differs from the unsharded file"
  echo "$n shards: the merged file equals the unsharded one, byte for byte"
  [ "$n" -eq 3 ] || rm -rf "shards$n" "merged$n.h5"
done
[ ! -e project.db-wal ] || fail "a shard left a write-ahead log beside the project"

# A shard killed while it writes leaves only its temporary file, which the merge does not take.
mkdir killed
cp shards3/*shard-0-of-3* shards3/*shard-2-of-3* killed/
"$tessera" export --project project.db -q --shard 1/3 --shard-dir killed --threads 1 --gzip 9 &
kill_when "killed/.*shard-1-of-3*" $!
compgen -G "killed/.*shard-1-of-3*" >/dev/null || fail "the killed shard left no temporary file"
refuses "shard 1 of 3 has not finished" "$tessera" merge export --shard-dir killed killed.h5
shard --shard 1/3 --shard-dir killed
"$tessera" merge export --shard-dir killed killed.h5 -q
cmp whole.h5 killed.h5 || fail "the merge after a rerun differs"
echo "a killed shard is named as missing, and its rerun merges to the same file"

# Shards of another run (another --min-votes) beside these, one renamed to pass for these and a
# truncated one: each refused, the merged file untouched.
shard --shard 0/2 --shard-dir other --min-votes 1
cp other/*shard-0-of-2* shards3/
refuses "different runs" "$tessera" merge export --shard-dir shards3 merged3.h5 --force
rm shards3/*shard-0-of-2*
cp shards3/*shard-1-of-3* shard1.keep
cp other/*shard-0-of-2* "$(ls shards3/*shard-1-of-3*)"
refuses "of the run its name says" "$tessera" merge export --shard-dir shards3 merged3.h5 --force
cp shard1.keep shards3/*shard-1-of-3*
truncate -s 100000 shards3/*shard-2-of-3*
refuses "truncated file" "$tessera" merge export --shard-dir shards3 merged3.h5 --force
refuses "exists already" "$tessera" merge export --shard-dir shards3 merged3.h5
cmp whole.h5 merged3.h5 || fail "a refused merge changed the merged file"
refuses "is for whole exports" "$tessera" export --project project.db --shard 0/2 --shard-dir x y.h5
touch project.db-wal
refuses "write-ahead log" "$tessera" export --project project.db --shard 0/2 --shard-dir x
rm project.db-wal
echo "shards of another run, a renamed and a truncated shard, and a project in use are refused"
cd / && rm -rf "$out"
