#!/usr/bin/env bash
# CTest: installs the core as a CMake package, builds examples/classify_pcd against it as an
# outside project would, and checks that it classifies the real SRL cloud as `tessera classify`
# does, and refuses a missing file. Exit 77 (skipped) without ../shared/realdata.
# usage: check_sdk_example.sh BUILD_DIR SOURCE_DIR TESSERA OUT_DIR
set -euo pipefail
build=$1 source=$2 tessera=$3 out=$4
cloud=$source/../shared/realdata/srl/test_cloud.pcd
if [ ! -f "$cloud" ]; then
  echo "../shared/realdata/srl/test_cloud.pcd is absent: skipped"
  exit 77
fi
rm -rf "$out"
cmake --install "$build" --prefix "$out/prefix" --component tessera_sdk >/dev/null
cmake -S "$source/examples/classify_pcd" -B "$out/example" -G Ninja \
  -DCMAKE_PREFIX_PATH="$out/prefix" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$out/example" >/dev/null
model=$source/examples/classify_pcd/example_model.json
got=$("$out/example/classify_pcd" "$model" "$cloud")
echo "$got"
want=$("$tessera" classify --json --model "$model" "$cloud" |
  /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["clouds"][0]["results"][0]["score"])')
/usr/bin/python3 - "$got" "$want" <<'PY'
import re, sys
got = float(re.search(r"score (\S+),", sys.argv[1]).group(1))
want = float(sys.argv[2])
assert abs(got - want) <= 1e-9 * max(1.0, abs(want)), (got, want)
PY
if "$out/example/classify_pcd" "$model" "$out/none.pcd" 2>"$out/err"; then
  echo "a missing file was accepted"; exit 1
fi
[ "$(wc -l <"$out/err")" -eq 1 ] && grep -q "none.pcd" "$out/err"
