#!/usr/bin/env bash
# CTest fixture: a small set of the detector's Kinect v1 home scenes (sample_data/detect.json with
# fewer and shorter recordings), imported, and a detector trained on it, for the detector tests.
# usage: make_detect_project.sh TESSERA SOURCE_DIR OUT_DIR
set -euo pipefail
tessera=$1 source=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
/usr/bin/python3 - "$source/sample_data/detect.json" "$out/detect_small.json" <<'PY'
import json, sys
config = json.load(open(sys.argv[1]))
config["home"].update({"recordings": 6, "frames": 9, "step": 3})
json.dump(config, open(sys.argv[2], "w"), indent=1)
PY
"$tessera" synth --config "$out/detect_small.json" --out "$out/synth" -q
"$tessera" init "$out/project.db" -q
"$tessera" import --project "$out/project.db" -q "$out"/synth/recordings/*
"$tessera" train-detector --project "$out/project.db" --out "$out/detector.json" -q
touch "$out/complete"
