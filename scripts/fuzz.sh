#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for SECONDS each (default 60), with AddressSanitizer
# and UBSan, from the seed corpora of tests/fuzz/corpus/ plus the real files of ../shared/realdata
# where present (docs/RELIABILITY.md, Fuzzing), built by the sanitize preset (clang-16). A finding
# stops the run with the target's name and the input saved as
# build/sanitize/fuzz/findings/<target>/crash-*; keep it under
# tests/fuzz/regressions/<target>/ once fixed, and every later run replays it first.
# FUZZ_SEED=N fixes libFuzzer's seed for a short run (the test command's 5 s per target); the
# inputs it reaches still follow the build and the machine's speed. Unset, every run explores anew.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
scripts/install-deps.sh sanitize
[ -f build/sanitize/build.ninja ] || cmake --preset sanitize >/dev/null
cmake --build build/sanitize --target tessera_fuzzers
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(pcd vote_csv synth_config model_file srl_files image_header grabber_xml recordings cad60
    pcl_svm dataset feature_cache)
fi
shared=../shared/realdata
work=build/sanitize/fuzz
bin=build/sanitize/tests/fuzz
mkdir -p "$work"
for t in "${targets[@]}"; do
  corpus=$work/corpus/$t
  mkdir -p "$corpus" "$work/findings/$t"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  case $t in
    pcd) [ -d "$shared" ] && cp -n "$shared"/srl/test_cloud.pcd "$shared"/pcl-grabber/*.pcd "$corpus"/ ;;
    synth_config) cp -n sample_data/*.json "$corpus"/ ;;
    model_file) [ -d "$shared" ] && cp -n "$shared"/srl/models/*.yaml "$corpus"/ ;;
    srl_files) [ -d "$shared" ] && cp -n "$shared"/srl/groundtruth.txt "$shared"/srl/example_*.txt "$corpus"/ ;;
    image_header) [ -d "$shared" ] && cp -n "$shared"/pcl-grabber/*.tiff "$corpus"/ ;;
    pcl_svm) [ -d "$shared" ] && cp -n "$shared"/pcl-people/*.yaml "$corpus"/ ;;
  esac
  # The dataset target (tests/fuzz/dataset_fuzz.cc): a dataset file is mostly HDF5 metadata,
  # ~90 kB even for one sample; libhdf5 allocates the size a metadata block claims before its
  # read, bounded by the file's length, fails, so the memory used (-rss_limit_mb) is the measure
  # there, not the size asked for; and libhdf5's own leaks (its caches, 56 bytes of a failed open)
  # are not ours: the target checks that no HDF5 object is left open instead (docs/RELIABILITY.md,
  # Fuzzing).
  max_len=65536 leaks=1 malloc_limit=512 may_return_null=0
  if [ "$t" = dataset ]; then
    max_len=131072 leaks=0 malloc_limit=100000000 may_return_null=1
  fi
  export ASAN_OPTIONS=allocator_may_return_null=$may_return_null:detect_leaks=$leaks
  regressions=()
  [ -d tests/fuzz/regressions/"$t" ] && regressions=(tests/fuzz/regressions/"$t"/*)
  if [ ${#regressions[@]} -gt 0 ]; then
    "$bin/$t"_fuzz -rss_limit_mb=2048 -malloc_limit_mb="$malloc_limit" \
      -detect_leaks="$leaks" "${regressions[@]}" 2>"$work/$t.regressions.log" ||
      { tail -40 "$work/$t.regressions.log" >&2
        echo "fuzz: $t fails on a past finding, see $work/$t.regressions.log" >&2; exit 1; }
    echo "fuzz: $t: ${#regressions[@]} past findings replayed"
  fi
  echo "fuzz: $t for ${seconds}s"
  "$bin/$t"_fuzz -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb="$malloc_limit" -max_len="$max_len" -detect_leaks="$leaks" \
    ${FUZZ_SEED:+-seed="$FUZZ_SEED"} -print_final_stats=1 -artifact_prefix="$work/findings/$t/" \
    "$corpus" 2>"$work/$t.log" ||
    { tail -40 "$work/$t.log" >&2
      echo "fuzz: $t found a fault, see $work/$t.log and $work/findings/$t/" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" | sed "s/^/fuzz: $t: /"
done
