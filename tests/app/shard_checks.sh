# Sourced by the shard tests (check_*_shards.sh, check_slurm_evaluate.sh): what they check alike.

fail() {
  echo "FAILED: $*" >&2
  exit 1
}

# refuses TEXT COMMAND...: the command fails with exit status 2 and one line on stderr holding TEXT.
refuses() {
  local expected=$1 status=0
  shift
  "$@" >/dev/null 2>err.txt || status=$?
  [ "$status" -eq 2 ] || fail "$* exited with $status, not 2: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "$* printed more than one line: $(cat err.txt)"
  grep -qF -- "$expected" err.txt || fail "$* said '$(cat err.txt)', not '$expected'"
}

# kill_when GLOB PID: kills PID outright as soon as a file matching GLOB exists (a shard in the
# middle of its work), or after 4 s, and reaps it.
kill_when() {
  local glob=$1 pid=$2
  for ((i = 0; i < 400; ++i)); do
    compgen -G "$glob" >/dev/null && break
    sleep 0.01
  done
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

# same_experiment DB A B: experiment B of the project DB stores what A does: its kind, options
# and results, and every prediction in the same order.
same_experiment() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
def experiment(name):
    row = db.execute("select id, kind, options, dataset_file, results from experiments where name=?",
                     (name,)).fetchone()
    assert row, f"no experiment {name}"
    preds = db.execute("select cell, run, sample, attribute_id, person_id, detection_id, split, "
                       "label, predicted, score from predictions where experiment_id=? order by id",
                       (row[0],)).fetchall()
    return row[1:], preds
a, b = experiment(sys.argv[2]), experiment(sys.argv[3])
assert a[0] == b[0], f"{sys.argv[3]} stores other options or results than {sys.argv[2]}"
assert a[1] == b[1], f"{sys.argv[3]}'s {len(b[1])} predictions differ from {sys.argv[2]}'s {len(a[1])}"
print(f"{sys.argv[3]}: the same results and {len(a[1])} predictions as {sys.argv[2]}")
PY
}
