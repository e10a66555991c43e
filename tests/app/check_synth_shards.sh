#!/usr/bin/env bash
# CTest (issue 17): `synth --shard K/N` run shard after shard and joined by `merge synth` gives,
# byte for byte, the folder the unsharded run writes, for N = 1, 2, 3 and 7; a shard killed in the
# middle is named as missing and its rerun is accepted; shards of another run, a renamed one, a
# cut one and overlapping ones are refused with one line, and no merged folder appears.
# usage: check_synth_shards.sh TESSERA SOURCE_DIR OUT_DIR
set -euo pipefail
tessera=$1 source=$2 out=$3
source "$(dirname "$(readlink -f "$0")")/shard_checks.sh"
config=$source/sample_data/tiny.json
rm -rf "$out"
mkdir -p "$out"
cd "$out"

synth() { "$tessera" synth --config "$config" -q "$@"; }

synth --out whole
for n in 1 2 3 7; do
  for ((k = 0; k < n; ++k)); do synth --shard "$k/$n" --shard-dir "shards$n"; done
  "$tessera" merge synth --shard-dir "shards$n" --out "merged$n" -q
  diff -r whole "merged$n" >/dev/null || fail "the merge of $n shards differs from the unsharded folder"
  echo "$n shards: the merged folder equals the unsharded one, file for file"
  [ "$n" -eq 3 ] || rm -rf "shards$n" "merged$n"
done
rm -rf merged3

# A shard killed while it renders leaves only its .partial folder, which the merge does not take.
mkdir killed
cp -r shards3/*shard-0-of-3 shards3/*shard-2-of-3 killed/
"$tessera" synth --config "$config" -q --shard 1/3 --shard-dir killed --threads 1 &
kill_when "killed/*.partial/recordings/*" $!
compgen -G "killed/*.partial" >/dev/null || fail "the killed shard left no partial folder"
refuses "shard 1 of 3 has not finished" "$tessera" merge synth --shard-dir killed --out merged
synth --shard 1/3 --shard-dir killed
! compgen -G "killed/*.partial" >/dev/null || fail "the rerun left the killed one's folder"
"$tessera" merge synth --shard-dir killed --out merged -q
diff -r whole merged >/dev/null || fail "the merge after a rerun differs"
rm -rf merged
echo "a killed shard is named as missing, and its rerun merges to the same folder"

# Shards of another run (another seed) beside these, one renamed to pass for these, a cut
# shard.json, and a recording in two shards: each refused, and no merged folder left.
synth --shard 0/2 --shard-dir other --seed 7
cp -r other/*shard-0-of-2 shards3/
refuses "different runs" "$tessera" merge synth --shard-dir shards3 --out merged
rm -rf shards3/*shard-0-of-2
one=$(ls -d shards3/*shard-1-of-3)
mv "$one" one.keep
cp -r other/*shard-0-of-2 "$one"
refuses "of the run its name says" "$tessera" merge synth --shard-dir shards3 --out merged
rm -rf "$one" && mv one.keep "$one"
cp "$one/shard.json" shard.json.keep
truncate -s 200 "$one/shard.json"
refuses "is not a synth shard" "$tessera" merge synth --shard-dir shards3 --out merged
cp shard.json.keep "$one/shard.json"
recording=$(ls -d shards3/*shard-0-of-3/recordings/* | head -1)
cp -r "$recording" "$one/recordings/"
refuses "the shards overlap" "$tessera" merge synth --shard-dir shards3 --out merged
[ ! -e merged ] && ! compgen -G "merged.partial" >/dev/null || fail "a refused merge left a folder"
refuses "is for whole runs" "$tessera" synth --config "$config" --out x --shard 0/2 --shard-dir y
refuses "needs --shard-dir" "$tessera" synth --config "$config" --shard 0/2
echo "shards of another run, a renamed, a cut and overlapping shards are refused"
cd / && rm -rf "$out"
