#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for SECONDS each (default 60), with AddressSanitizer
# and UBSan, from the seed corpora of tests/fuzz/corpus/ plus the real files of ../shared/realdata
# where present (docs/RELIABILITY.md, Fuzzing). A finding stops the run with the target's name
# and the input saved as build/fuzz/findings/<target>/crash-*; keep it under
# tests/fuzz/regressions/<target>/ once fixed, and every later run replays it first.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
scripts/install-deps.sh fuzz
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(pcd vote_csv synth_config model_file srl_files image_header grabber_xml recordings cad60
    pcl_svm)
fi
shared=../shared/realdata
work=build/fuzz/work
mkdir -p "$work"
for t in "${targets[@]}"; do
  corpus=$work/corpus/$t
  mkdir -p "$corpus" "build/fuzz/findings/$t"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  case $t in
    pcd) [ -d "$shared" ] && cp -n "$shared"/srl/test_cloud.pcd "$shared"/pcl-grabber/*.pcd "$corpus"/ ;;
    synth_config) cp -n sample_data/*.json "$corpus"/ ;;
    model_file) [ -d "$shared" ] && cp -n "$shared"/srl/models/*.yaml "$corpus"/ ;;
    srl_files) [ -d "$shared" ] && cp -n "$shared"/srl/groundtruth.txt "$shared"/srl/example_*.txt "$corpus"/ ;;
    image_header) [ -d "$shared" ] && cp -n "$shared"/pcl-grabber/*.tiff "$corpus"/ ;;
    pcl_svm) [ -d "$shared" ] && cp -n "$shared"/pcl-people/*.yaml "$corpus"/ ;;
  esac
  regressions=()
  [ -d tests/fuzz/regressions/"$t" ] && regressions=(tests/fuzz/regressions/"$t"/*)
  if [ ${#regressions[@]} -gt 0 ]; then
    build/fuzz/tests/fuzz/"$t"_fuzz -rss_limit_mb=2048 -malloc_limit_mb=512 "${regressions[@]}"
  fi
  echo "fuzz: $t for ${seconds}s"
  build/fuzz/tests/fuzz/"$t"_fuzz -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=512 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="build/fuzz/findings/$t/" "$corpus" 2>"$work/$t.log" ||
    { echo "fuzz: $t found a fault, see $work/$t.log and build/fuzz/findings/$t/" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" | sed "s/^/fuzz: $t: /"
done
