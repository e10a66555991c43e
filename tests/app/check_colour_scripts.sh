#!/usr/bin/env bash
# docs/accuracy.md, Pattern contrast and distance, and Colour across the sequences: on the tiny
# fixture's export, scripts/pattern_contrast.py prints the luma spread per garment pattern and
# distance band, and scripts/colour_by_sequence.py compares a person's colour between sequences;
# files that are not what they should be are refused with one line naming the file.
# usage: check_colour_scripts.sh SOURCE_DIR TINY_PROJECT_DIR
set -euo pipefail
source=$1 project=$2
script=$source/scripts/pattern_contrast.py
dataset=$project/tiny.h5 persons=$project/synth/persons.json
out=$(/usr/bin/python3 "$script" "$dataset" "$persons")
echo "$out"
for band in torso thighs; do
  grep -qx "$band:" <<<"$out" || {
    echo "no $band section"
    exit 1
  }
done
# Every row: a pattern name, then four distance bands with a median in 0-255 or "-".
rows=$(grep -E '^  [a-z_]+ +0\.0-1\.2 m' <<<"$out" | wc -l)
[[ $rows -ge 2 ]] || {
  echo "expected a row per pattern of each band, got $rows"
  exit 1
}
grep -qE '^  plain +0\.0-1\.2 m .* m +[0-9]+\.[0-9] +\( *[0-9]+\)' <<<"$out" || {
  echo "no plain row with a median"
  exit 1
}

bad=$(mktemp -d)
trap "rm -rf '$bad'" EXIT
echo '{"persons": []}' >"$bad/persons.json"
echo "not hdf5" >"$bad/not.h5"
# refused_with_one_line SCRIPT EXPECTED ARGS...: SCRIPT fails with the one line EXPECTED begins.
refused_with_one_line() {
  local script=$1 expected=$2 err
  shift 2
  if err=$(/usr/bin/python3 "$script" "$@" 2>&1); then
    echo "accepted: $*"
    exit 1
  fi
  [[ $(wc -l <<<"$err") -eq 1 && $err == "$(basename "$script"): $expected"* ]] || {
    echo "refusal was not one line naming $expected: $err"
    exit 1
  }
}
refused_with_one_line "$script" "$bad/persons.json: has no person" "$dataset" "$bad/persons.json"
refused_with_one_line "$script" "$bad/not.h5: not an HDF5 file" "$bad/not.h5" "$persons"
refused_with_one_line "$script" "$bad/not.h5: not a synth persons.json" "$dataset" "$bad/not.h5"

by_sequence=$source/scripts/colour_by_sequence.py
out=$(/usr/bin/python3 "$by_sequence" "$dataset")
echo "$out"
for channel in "Y'" Cb Cr; do
  grep -qx "$channel:" <<<"$out" || {
    echo "no $channel section"
    exit 1
  }
done
[[ $(grep -cE "^  a person's mean, sequence 1 against [234]: r = -?[01]\.[0-9]{2}" <<<"$out") -eq 9 ]] || {
  echo "expected sequence 1 against 2, 3 and 4 for each of Y', Cb and Cr"
  exit 1
}
[[ $(grep -cE "^  [0-9]\.[0-9]-[0-9]\.[0-9] m: seq 1 " <<<"$out") -eq 10 ]] || {
  echo "expected men - women by height in 10 bands"
  exit 1
}
grep -qF "Y' at 1.4-1.6 m by orientation" <<<"$out" || {
  echo "no head band by orientation"
  exit 1
}
refused_with_one_line "$by_sequence" "$bad/not.h5: not an HDF5 file" "$bad/not.h5"
refused_with_one_line "$by_sequence" "$bad/absent.h5: no such file" "$bad/absent.h5"
