#!/usr/bin/env bash
# CTest (issue 5's check): on the demo set (sample_data/demo.json, the main job's data) the
# random_label control of `tessera evaluate --grid demo --rounds 2` lies within the binomial 99%
# band around 50% for the number of test persons, in every cell the report measured. A leak
# between training and test (a subject on both sides, a label the data gives away) shows up here.
# usage: check_random_label_band.sh SOURCE_DIR TESSERA OUT_DIR
set -euo pipefail
source=$1 tessera=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
"$tessera" synth --config "$source/sample_data/demo.json" --out "$out/synth" -q
"$tessera" init "$out/demo.db" >/dev/null
"$tessera" import --project "$out/demo.db" -q "$out"/synth/recordings/*
"$tessera" votes import --project "$out/demo.db" "$out/synth/votes.csv" >/dev/null
"$tessera" export --project "$out/demo.db" "$out/demo.h5" -q
rm -rf "$out/synth/recordings"  # the dataset file holds what evaluate needs
"$tessera" evaluate --project "$out/demo.db" --dataset "$out/demo.h5" --cache "$out/cache" \
  --attributes random_label --grid demo --rounds 2 --name control -q
"$tessera" report --project "$out/demo.db" control --out "$out/report" -q
/usr/bin/python3 - "$out/report/report.json" <<'PY'
import json, sys
checks = json.load(open(sys.argv[1]))["checks"]["random_label"]
measured = [c for c in checks if "within" in c]
for c in checks:
    print(f'{c["cell"]}: {100 * c["mean"]:.1f}% over {c["n_persons"]} test persons, band '
          f'{100 * c.get("low", 0):.1f}-{100 * c.get("high", 0):.1f}%')
assert len(measured) >= 4, f"only {len(measured)} random_label cells were measured"
outside = [c["cell"] for c in measured if not c["within"]]
assert not outside, f"random_label outside the 99% band in {outside}"
PY
# The dataset and its two feature caches take 5 GB; a passed check keeps only its report, so the
# suite fits on a CI disk (docs/design.md, Build pitfalls). A failed one leaves them for a look.
rm -rf "$out/cache" "$out/demo.h5" "$out/synth"
