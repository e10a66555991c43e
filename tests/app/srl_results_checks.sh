# Sourced by the checks of the scripts that read the SRL authors' per-frame results
# (check_srl_results_by_subset.sh, check_srl_walks.sh): what they check alike.

# refuses_a_file_that_is_not_the_results SCRIPT: SCRIPT given a CSV without the results' columns
# fails with one line naming the file.
refuses_a_file_that_is_not_the_results() {
  local script=$1 bad err
  bad=$(mktemp)
  trap "rm -f '$bad'" EXIT
  echo "not,a,table" >"$bad"
  if err=$(/usr/bin/python3 "$script" "$bad" 2>&1); then
    echo "a file without the results' columns was accepted"
    exit 1
  fi
  [[ $(wc -l <<<"$err") -eq 1 && $err == "$bad: not the authors' per-frame results"* ]] || {
    echo "refusal was not one line naming the file: $err"
    exit 1
  }
}
