#!/usr/bin/env bash
# CTest (issue 17): `detect --shard K/N` run shard after shard, reading the project as an
# immutable snapshot, and stored by `merge detect` leaves the project as the unsharded run leaves
# it (every table, only the runs' creation times differ), for N = 1, 2, 3 and 7; a shard killed in
# the middle is named as missing and its rerun is accepted; shards of another run, a renamed one,
# a cut one and a project changed since the shards read it are refused with one line, the project
# unchanged.
# usage: check_detect_shards.sh TESSERA DETECT_PROJECT_DIR OUT_DIR
set -euo pipefail
tessera=$1 fixture=$2 out=$3
source "$(dirname "$(readlink -f "$0")")/shard_checks.sh"
rm -rf "$out"
mkdir -p "$out"
cd "$out"
model=$fixture/detector.json

shard() { "$tessera" detect --model "$model" -q "$@"; }
# same_project A B: every table of B holds what A's does.
same_project() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sqlite3, sys
def tables(path):
    db = sqlite3.connect(path)
    out = {}
    for (t,) in db.execute("select name from sqlite_master where type='table' order by name"):
        columns = [c[1] for c in db.execute(f"pragma table_info({t})") if c[1] != "created_at"]
        out[t] = db.execute(f"select {', '.join(columns)} from {t} order by rowid").fetchall()
    return out
a, b = tables(sys.argv[1]), tables(sys.argv[2])
assert a.keys() == b.keys(), "other tables"
for t in a:
    assert a[t] == b[t], f"{sys.argv[2]}: table {t} differs ({len(b[t])} rows, {len(a[t])} before)"
print(f"{sys.argv[2]}: the same {sum(len(r) for r in a.values())} rows as {sys.argv[1]}")
PY
}

cp "$fixture/project.db" whole.db
shard --project whole.db
for n in 1 2 3 7; do
  cp "$fixture/project.db" "merged$n.db"
  for ((k = 0; k < n; ++k)); do shard --project "merged$n.db" --shard "$k/$n" --shard-dir "shards$n"; done
  "$tessera" merge detect --project "merged$n.db" --shard-dir "shards$n" -q
  same_project whole.db "merged$n.db" >/dev/null || fail "the merge of $n shards differs"
  echo "$n shards: the project holds what the unsharded run stores"
  [ "$n" -eq 3 ] || rm -rf "shards$n" "merged$n.db"
done

# With --json a shard names the file it wrote.
cp "$fixture/project.db" json.db
"$tessera" detect --model "$model" --json --project json.db --shard 0/2 --shard-dir json-shards |
  /usr/bin/python3 -c '
import json, os, sys
path = json.load(sys.stdin)["shard_file"]
assert os.path.isfile(path) and "shard-0-of-2" in path, path' || fail "detect --json of a shard does not name its file"
rm -rf json.db json-shards

# A shard killed while it detects (its project open) writes nothing; the merge names it missing.
cp "$fixture/project.db" killed.db
mkdir killed
cp shards3/*shard-0-of-3* shards3/*shard-2-of-3* killed/
"$tessera" detect --model "$model" -q --project killed.db --shard 1/3 --shard-dir killed \
  --threads 1 &
writer=$!
for ((i = 0; i < 400; ++i)); do
  ls -l /proc/$writer/fd 2>/dev/null | grep -q killed.db && break
  sleep 0.01
done
kill -9 "$writer" 2>/dev/null || true
wait "$writer" 2>/dev/null || true
refuses "shard 1 of 3 has not finished" "$tessera" merge detect --project killed.db \
  --shard-dir killed
shard --project killed.db --shard 1/3 --shard-dir killed
"$tessera" merge detect --project killed.db --shard-dir killed -q
same_project whole.db killed.db >/dev/null || fail "the merge after a rerun differs"
echo "a killed shard is named as missing, and its rerun merges to the same project"

# Shards of another run (PCL's detector) beside these, one renamed to pass for these, a cut one,
# and a project changed since: each refused, the project unchanged.
cp "$fixture/project.db" refused.db
cp refused.db refused.before
shard --project refused.db --shard 0/2 --shard-dir other --detector pcl
cp other/*shard-0-of-2* shards3/
refuses "different runs" "$tessera" merge detect --project refused.db --shard-dir shards3
rm shards3/*shard-0-of-2*
cp shards3/*shard-1-of-3* shard1.keep
cp other/*shard-0-of-2* "$(ls shards3/*shard-1-of-3*)"
refuses "of the run its name says" "$tessera" merge detect --project refused.db --shard-dir shards3
cp shard1.keep shards3/*shard-1-of-3*
truncate -s 1000 shards3/*shard-2-of-3*
refuses "is not a detect shard" "$tessera" merge detect --project refused.db --shard-dir shards3
same_project refused.before refused.db >/dev/null || fail "a refused merge changed the project"
cp "$fixture/project.db" changed.db
for ((k = 0; k < 2; ++k)); do shard --project changed.db --shard "$k/2" --shard-dir changed; done
"$tessera" attributes add --project changed.db -q glasses --description "wears glasses"
refuses "has changed since the shards" "$tessera" merge detect --project changed.db \
  --shard-dir changed
refuses "needs --shard-dir" "$tessera" detect --model "$model" --project whole.db --shard 0/2
echo "shards of another run, a renamed and a cut shard, and a changed project are refused"
cd / && rm -rf "$out"
