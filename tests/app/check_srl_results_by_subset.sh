#!/usr/bin/env bash
# docs/evaluation.md, Subsets: the SRL authors' per-frame jacket results, pooled per subset, are
# Fig. 4's jacket row for "Ours" (60.8, 59.3, 59.0, 59.1), the evidence that Fig. 4 scores one
# model trained on sequences 1-4; and a file that is not such a table is refused with one line.
# Exit 77 (skipped) without ../shared/realdata.
# usage: check_srl_results_by_subset.sh SOURCE_DIR
set -euo pipefail
source "$(dirname "$(readlink -f "$0")")/srl_results_checks.sh"
source=$1
results=$source/../shared/realdata/srl/models/jacket-not-a-model.yaml
if [[ ! -f $results ]]; then
  echo "../shared/realdata/srl/models/jacket-not-a-model.yaml is absent: skipped"
  exit 77
fi
out=$(/usr/bin/python3 "$source/scripts/srl_results_by_subset.py" "$results")
echo "$out"
for expected in "(1) 60.8%" "(1)-(3) 59.3%" "(1)-(4) 59.0%" "d>0.8m 59.1%"; do
  subset=${expected% *} pooled=${expected#* }
  line=$(grep -F -- "$subset " <<<"$out" | head -1)
  read -r name value _ <<<"$line"
  if [[ $name != "$subset" || $value != "$pooled" ]]; then
    echo "subset $subset: pooled '$value', Fig. 4 prints $pooled"
    exit 1
  fi
done
refuses_a_file_that_is_not_the_results "$source/scripts/srl_results_by_subset.py"
