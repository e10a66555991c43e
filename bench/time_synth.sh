#!/usr/bin/env bash
# Times the real `tessera synth` on sample_data/bench.json (two people and furniture, 512x424,
# PNG writing included) with one thread and with one per core, and prints frames per second per
# core. Usage: bench/time_synth.sh [build dir]
set -euo pipefail
build=${1:-build/release}
tessera=$build/app/cli/tessera
out=$(mktemp -d)
frames=$("$tessera" synth --config sample_data/bench.json --out "$out/warmup" --json |
  /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["frames"])')
cores=$(nproc)
for threads in 1 "$cores"; do
  for run in 1 2 3; do
    start=$(date +%s.%N)
    "$tessera" synth --config sample_data/bench.json --out "$out/t${threads}_$run" --threads "$threads" -q
    end=$(date +%s.%N)
    /usr/bin/python3 -c "f=$frames; s=$end-$start; t=$threads
print(f'threads {t}: {f} frames in {s:.2f} s = {f/s:.1f} frames/s, {f/s/t:.1f} per core')"
  done
done
rm -rf "$out"
