#!/usr/bin/env bash
# The full reliability budgets behind the figures of docs/RELIABILITY.md: 30 kill trials per job,
# the full-disk and read-only checks, and every fuzz target for FUZZ_SECONDS (default 300).
# CI (scripts/test.sh) runs the same harnesses with small budgets: tests/reliability/, the
# fuzz_replay tests, and every fuzz target for 5 s.
# Usage: scripts/reliability.sh [TRIALS] [FUZZ_SECONDS]   (as root: the full-disk check mounts a tmpfs)
set -euo pipefail
cd "$(dirname "$0")/.."
trials=${1:-30}
fuzz_seconds=${2:-300}
scripts/install-deps.sh
scripts/build.sh release
out=build/reliability
mkdir -p "$out"
tessera=build/release/app/cli/tessera
echo "reliability: $trials kill trials per job (log: $out/kill_trials.log)"
/usr/bin/python3 tests/reliability/kill_trials.py --tessera "$tessera" --source . \
  --work "$out/kill_work" --trials "$trials" --seed "${KILL_SEED:-20261224}" |
  tee "$out/kill_trials.log"
echo "reliability: full disk and read-only project (log: $out/full_disk.log)"
/usr/bin/python3 tests/reliability/full_disk.py --tessera "$tessera" --source . \
  --work "$out/full_disk_work" | tee "$out/full_disk.log"
echo "reliability: every fuzz target for ${fuzz_seconds}s (log: $out/fuzz.log)"
scripts/fuzz.sh "$fuzz_seconds" 2>&1 | tee "$out/fuzz.log" | grep -E "^fuzz:|stat::number_of_executed_units|ERROR"
