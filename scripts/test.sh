#!/usr/bin/env bash
# The quick start's second command: installs what is missing, builds, and runs every test: the
# suite (release preset), then the core and io tests under AddressSanitizer and UBSan and every
# libFuzzer target for FUZZ_SECONDS each (sanitize preset, clang-16; docs/RELIABILITY.md).
# Usage: scripts/test.sh [release|sanitize]   (one stage only; FUZZ_SECONDS defaults to 5)
set -euo pipefail
cd "$(dirname "$0")/.."
stage=${1:-all}
case $stage in
  all | release | sanitize) ;;
  *) echo "test.sh: unknown stage '$stage' (release or sanitize)" >&2; exit 2 ;;
esac
if [ "$stage" != sanitize ]; then
  scripts/install-deps.sh
  scripts/build.sh release
  ctest --preset release
  echo "test.sh: release build and suite done at ${SECONDS}s"
fi
if [ "$stage" != release ]; then
  scripts/install-deps.sh sanitize
  scripts/build.sh sanitize
  ctest --preset sanitize
  echo "test.sh: sanitize build and core and io tests done at ${SECONDS}s"
  # A fixed seed keeps the short exploration close from run to run, though not repeatable across
  # builds and machines (docs/RELIABILITY.md, Fuzzing); longer scripts/fuzz.sh runs explore anew.
  FUZZ_SEED=${FUZZ_SEED:-1} scripts/fuzz.sh "${FUZZ_SECONDS:-5}"
  echo "test.sh: every fuzz target done at ${SECONDS}s"
fi
