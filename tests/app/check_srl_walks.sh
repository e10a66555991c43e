#!/usr/bin/env bash
# docs/accuracy.md, The walking pattern of sequence 2: scripts/srl_walks.py recovers from the SRL
# authors' per-frame results the figures the generator's sequence-2 plan rests on (core/synth/
# motion.cc): the recordings' length, the share of frames nearer than 0.8 m, the path's turns, the
# origin of the positions and sequence 4's legs; and a file that is not such a table is refused with
# one line. Exit 77 (skipped) without ../shared/realdata.
# usage: check_srl_walks.sh SOURCE_DIR
set -euo pipefail
source "$(dirname "$(readlink -f "$0")")/srl_results_checks.sh"
source=$1
results=$source/../shared/realdata/srl/models/jacket-not-a-model.yaml
if [[ ! -f $results ]]; then
  echo "../shared/realdata/srl/models/jacket-not-a-model.yaml is absent: skipped"
  exit 77
fi
out=$(/usr/bin/python3 "$source/scripts/srl_walks.py" "$results")
echo "$out"
for expected in "sequence 2: 137 recordings, last frame median 370" \
  "0.0-0.8 m:  8.7% of frames, median 0.47 m/s" \
  "straight away          3.76 (3.57-3.86), +0.05" \
  "far left               3.07 (2.90-3.22), +1.82" \
  "middle right, the end  1.54 (1.32-1.79), -1.16" \
  "3.50-3.75 m 0.71" \
  "first 9 frames: 56% slower than 0.3 m/s" \
  "sequence 3: 136 recordings, last frame median 290" \
  "sequence 4: 121 recordings, last frame median 200" \
  "sequence 4 distances (m), 10th/25th/50th/75th/90th percentile: 0.21 / 0.36 / 0.82 / 1.85 / 2.41" \
  "sequence 4 orientations: 52% 0 (median 0.17 m/s); of the others 31% within 45 degrees of facing the sensor, 60% facing away" \
  "sensor 0.0 m behind the origin: 12.7% of the frames of sequences 2-4 outside its view,  7.8% nearer than 0.5 m" \
  "both below 1% from 0.400 m behind the origin" \
  "sequence 4 from the sensor: 95 recordings seen from their start at 2.85 m (quartiles 2.61-3.07)" \
  "17 recordings seen stepping out and back: median frame of arriving nearer than 1.0 m 41, leaving 66, farthest 102 at 2.77 m, back 145"; do
  grep -qF -- "$expected" <<<"$out" || {
    echo "missing: $expected"
    exit 1
  }
done
[[ $(grep -c "persons$" <<<"$out") -eq 11 ]] || {
  echo "sequence 2's path does not have 11 turns"
  exit 1
}
refuses_a_file_that_is_not_the_results "$source/scripts/srl_walks.py"
