#!/usr/bin/env bash
# CTest (issue 17): the evaluation pipeline through a one-node Slurm started here
# (scripts/slurm/local_cluster.sh): both feature matrices as array jobs of 3 shards with their
# merges, then the evaluation's 3 shards and their merge, each step waiting for the one before
# (scripts/slurm/plan.sh evaluate). The cache files and the experiment equal those of the
# unsharded run. Then synth as an array job of 3 shards and its merge (shard.sbatch, merge.sbatch),
# which gives the unsharded folder. Skipped (exit 77) where Slurm cannot start: not root, or no slurm-wlm and munge.
# usage: check_slurm_evaluate.sh TESSERA TINY_PROJECT_DIR SOURCE_DIR OUT_DIR
set -euo pipefail
tessera=$1 tiny=$2 source=$3 out=$4
source "$(dirname "$(readlink -f "$0")")/shard_checks.sh"
skip() { echo "skipped: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "starting Slurm needs root"
for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" >/dev/null || skip "$tool is missing (scripts/install-deps.sh installs it)"
done
rm -rf "$out"
mkdir -p "$out"
cd "$out"
cp "$tiny/project.db" p.db
cluster=$source/scripts/slurm/local_cluster.sh
"$cluster" start "$out/slurm" || skip "Slurm did not start here (see $out/slurm/*.log)"
trap '"$cluster" stop "$out/slurm"' EXIT
export SLURM_CONF=$out/slurm/slurm.conf TESSERA=$tessera
options=(--grid demo --rounds 2)

"$tessera" evaluate --project p.db --dataset "$tiny/tiny.h5" --cache whole_cache "${options[@]}" \
  --name whole -q >/dev/null
"$source/scripts/slurm/plan.sh" evaluate 3 "$tiny/tiny.h5" "$out/cache" "$out/shards" "$out/p.db" \
  through_slurm "${options[@]}" >plan.sh
# wait_for_the_queue: until every job has run; a failed one fails the test.
wait_for_the_queue() {
  for ((i = 0; i < 600; ++i)); do
    queue=$(squeue -h -o '%i %T %r')
    [ -z "$queue" ] && break
    if grep -q DependencyNeverSatisfied <<<"$queue"; then
      cat ./*.out >&2 || true
      fail "a job failed, so the ones after it cannot run"
    fi
    sleep 0.5
  done
  [ -z "$(squeue -h)" ] || fail "the jobs did not finish in 300 s"
}
sh plan.sh >/dev/null
wait_for_the_queue
for file in whole_cache/*.f32cache; do
  cmp "$file" "cache/$(basename "$file")" || fail "the merged $(basename "$file") differs"
done
same_experiment p.db whole through_slurm

"$tessera" synth --config "$source/sample_data/tiny.json" --out whole_synth -q
"$source/scripts/slurm/plan.sh" synth 3 "$out/synth_shards" "$out/synth" \
  --config "$source/sample_data/tiny.json" >plan_synth.sh
sh plan_synth.sh >/dev/null
wait_for_the_queue
diff -r whole_synth synth >/dev/null || fail "synth through Slurm differs from the unsharded folder"
echo "synth through Slurm: the unsharded folder"
cd / && rm -rf "$out/cache" "$out/whole_cache" "$out/shards" "$out/synth_shards"
