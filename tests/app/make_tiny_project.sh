#!/usr/bin/env bash
# CTest fixture: the tiny synthetic set, imported with its votes, and exported as tiny.h5, for
# the export, training and evaluation tests.
# usage: make_tiny_project.sh TESSERA SOURCE_DIR OUT_DIR
set -euo pipefail
tessera=$1 source=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
"$tessera" synth --config "$source/sample_data/tiny.json" --out "$out/synth" -q
"$tessera" init "$out/project.db" -q
"$tessera" import --project "$out/project.db" -q "$out"/synth/recordings/*
"$tessera" votes import --project "$out/project.db" -q "$out/synth/votes.csv"
"$tessera" export --project "$out/project.db" -q "$out/tiny.h5"
touch "$out/complete"
