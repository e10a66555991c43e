#!/usr/bin/env bash
# The quick start's first command: installs what is missing, builds, and runs the main job on the
# bundled sample data: generates the synthetic `demo` set (sample_data/demo.json: about 40 persons
# in all four SRL sequences and home scenes), imports its recordings and the simulated annotators'
# votes into a project, prints the project summary, the labels with their agreement figures and
# the conflict queue, exports the person crops as an HDF5 dataset, summarises it, renders frames
# to look at, and runs the paper's evaluation (all five attributes and the random-label control,
# ours with Y'CbCr features and the HOG baseline, the geometry-only baseline on sequence 1, 2
# rounds) with its report, which says per attribute whether the paper's ordering holds. Then the
# person detector: Kinect v1 home scenes generated for it (sample_data/detect.json), a detector
# trained on them, its evaluation beside PCL's people detector (the second paper's Table 2), and
# detection with tracks stored in that project.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
tessera=build/release/app/cli/tessera
out=${TESSERA_DEMO_DIR:-build/demo}
# Only what an earlier demo wrote is removed, never a folder the user named by mistake.
rm -rf "$out/synth" "$out/synth.partial" "$out/demo.db" "$out/demo.db-wal" "$out/demo.db-shm" \
  "$out"/frame_*.png "$out/demo.h5" "$out/demo.json" "$out/report" \
  "$out/detect_synth" "$out/detect_synth.partial" "$out/detect.db" "$out/detect.db-wal" \
  "$out/detect.db-shm" "$out/detector.json"
mkdir -p "$out"

"$tessera" --version
"$tessera" synth --config sample_data/demo.json --out "$out/synth"
"$tessera" init "$out/demo.db"
"$tessera" import --project "$out/demo.db" -q "$out/synth"
"$tessera" votes import --project "$out/demo.db" "$out/synth/votes.csv"
"$tessera" info --project "$out/demo.db"
"$tessera" labels --project "$out/demo.db"
"$tessera" conflicts --project "$out/demo.db" --limit 10
"$tessera" export --project "$out/demo.db" "$out/demo.h5"
"$tessera" dataset info "$out/demo.h5"
home=$("$tessera" info --project "$out/demo.db" --json | /usr/bin/python3 -c '
import json, sys
print([r["id"] for r in json.load(sys.stdin)["recordings"] if r["sequence_kind"] == "home"][0])')
for view in rgb depth cloud; do
  "$tessera" render-frame --project "$out/demo.db" --recording "$home" --frame 20 --view "$view" \
    --out "$out/frame_$view.png"
done
# The feature cache is keyed by the dataset's content, so a rerun on the same data reuses it. The
# twin's distances are the sensor's; the paper's d > 0.8 m is 1.2 m from it (docs/evaluation.md).
"$tessera" evaluate --project "$out/demo.db" --dataset "$out/demo.h5" --cache "$out/cache" \
  --grid demo --rounds 2 --far-distance 1.2 --name demo
"$tessera" report --project "$out/demo.db" demo --out "$out/report"
"$tessera" train --dataset "$out/demo.h5" --attribute long_sleeves --cache "$out/cache" \
  --out "$out/demo.json" -q
"$tessera" classify --model "$out/demo.json" "$out/demo.h5" --repeat 3 | tail -2

# The person detector (docs/detection.md).
"$tessera" synth --config sample_data/detect.json --out "$out/detect_synth"
"$tessera" init "$out/detect.db"
"$tessera" import --project "$out/detect.db" -q "$out/detect_synth"
"$tessera" train-detector --project "$out/detect.db" --out "$out/detector.json"
"$tessera" evaluate-detector --project "$out/detect.db"
"$tessera" detect --project "$out/detect.db" --model "$out/detector.json" | tail -1
echo "demo: generated data in $out/synth, project $out/demo.db, dataset $out/demo.h5," \
  "frames $out/frame_*.png, model $out/demo.json, report $out/report/report.html;" \
  "detector $out/detector.json, its project $out/detect.db"
