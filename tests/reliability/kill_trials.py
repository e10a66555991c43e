#!/usr/bin/python3
"""Kills Tessera's writing jobs with SIGKILL at seeded random moments and checks what is left.

For every job (docs/RELIABILITY.md, "Killed jobs"): a reference run, uninterrupted, then TRIALS
trials. Each trial starts from the job's input state, kills the job after a random fraction of
the reference's duration and checks that
  - the project passes PRAGMA integrity_check and still holds every row it held before;
  - no output exists under its final name unless it is complete (equal to the reference's);
  - the next run succeeds, or refuses with one line naming an option, and then succeeds with it;
  - the result equals the reference's: the same files byte for byte (project databases row for
    row, times left out), and no temporary file left behind.
Every run happens in the same folder, because datasets and projects record the paths they came from.

usage: kill_trials.py --tessera BIN --source SRC --work DIR [--trials N] [--seed S] [--jobs A,B]
Prints one line per trial and a table per job; exits 1 if any trial failed.
"""
import argparse
import json
import os
import random
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

JOBS = ["synth", "import", "votes-import", "export", "train", "evaluate", "report", "detect"]
# A rerun of `detect` after a kill detects the recordings done before the kill again (detect
# replaces a recording's detections), so its rows get new ids and the run history one more entry
# per such recording. What it must give is the uninterrupted run's detections, tracks, hands and
# latest run per recording, compared here without the surrogate ids.
DETECT_VIEW = [
    """SELECT f.recording_id, f.frame_index, t.name, d.box_x0, d.box_y0, d.box_x1, d.box_y1,
              d.head_x, d.head_y, d.head_z, d.score, d.silhouette
       FROM detections d JOIN frames f ON f.id = d.frame_id LEFT JOIN tracks t ON t.id = d.track_id
       WHERE d.source = 'detector'""",
    "SELECT recording_id, name, person_id, source FROM tracks",
    """SELECT d.frame_id, d.box_x0, d.box_y0, h.side, h.x, h.y, h.z, h.confidence
       FROM hands h JOIN detections d ON d.id = h.detection_id""",
    """SELECT r.recording_id, r.detector, r.model_file, r.detections, r.tracks FROM detector_runs r
       WHERE r.id = (SELECT max(id) FROM detector_runs s WHERE s.recording_id = r.recording_id)""",
]
IGNORED_SUFFIXES = ("-wal", "-shm")  # present or not depending on when SQLite checkpointed
TIME_COLUMN = re.compile(r"(_at|timestamp_utc)$")


class Harness:
    def __init__(self, args):
        self.tessera = os.path.abspath(args.tessera)
        self.source = os.path.abspath(args.source)
        self.work = os.path.abspath(args.work)
        self.trial = os.path.join(self.work, "trial")  # every run happens here
        self.ref = os.path.join(self.work, "ref")
        self.rng = random.Random(args.seed)
        self.durations = {}

    # ---- running -------------------------------------------------------------------------
    def run(self, argv, check=True):
        done = subprocess.run([self.tessera] + argv, cwd=self.trial, capture_output=True,
                              text=True)
        if check and done.returncode != 0:
            raise SystemExit("setup failed: tessera %s: %s" % (" ".join(argv), done.stderr))
        return done

    def fresh_trial(self):
        shutil.rmtree(self.trial, ignore_errors=True)
        os.makedirs(self.trial)

    def copy_in(self, *names):
        for name in names:
            src = os.path.join(self.ref, name)
            dst = os.path.join(self.trial, os.path.basename(name))
            if os.path.isdir(src):
                shutil.copytree(src, dst, symlinks=True)
            else:
                for suffix in ("",) + IGNORED_SUFFIXES:
                    if os.path.exists(src + suffix):
                        shutil.copy2(src + suffix, dst + suffix)

    def save_state(self, name):
        """The trial folder as the reference state `name`."""
        dst = os.path.join(self.ref, name)
        shutil.rmtree(dst, ignore_errors=True)
        shutil.copytree(self.trial, dst, symlinks=True)

    # ---- the jobs ----------------------------------------------------------------------------
    def setup(self):
        """Reference states: each job's input state and, by one uninterrupted run, its result."""
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(self.ref)
        tiny = os.path.join(self.source, "sample_data", "tiny.json")
        self.inputs = {}
        self.commands = {
            "synth": ["synth", "--config", tiny, "--out", "synth", "--threads", "2", "-q"],
            "import": ["import", "--project", "p.db", "-q", os.path.join(self.ref, "synth")],
            "votes-import": ["votes", "import", "--project", "p.db", "-q",
                             os.path.join(self.ref, "synth", "votes.csv")],
            "export": ["export", "--project", "p.db", "-q", "d.h5"],
            "train": ["train", "--dataset", "d.h5", "--attribute", "long_sleeves", "--cache",
                      "cache", "--out", "m.json", "-q", "--threads", "2"],
            "evaluate": ["evaluate", "--project", "p.db", "--dataset", "d.h5", "--cache", "cache",
                         "--rounds", "1", "--attributes", "long_sleeves,jacket", "--name", "e",
                         "-q", "--threads", "2"],
            "report": ["report", "--project", "p.db", "e", "--out", "report", "-q"],
            "detect": ["detect", "--project", "p.db", "--model", "detector.json", "-q",
                       "--threads", "2"],
        }
        # Each job's input state is the result of the jobs before it.
        self.fresh_trial()
        self.reference("synth", [])
        shutil.copytree(os.path.join(self.trial, "synth"), os.path.join(self.ref, "synth"))
        self.fresh_trial()
        self.run(["init", "p.db", "-q"])
        self.save_state("empty")
        self.reference("import", ["empty/p.db"])
        self.save_state("imported")
        self.reference("votes-import", ["imported/p.db"])
        self.save_state("voted")
        self.reference("export", ["voted/p.db"])
        self.save_state("exported")
        self.reference("train", ["exported/p.db", "exported/d.h5"])
        self.reference("evaluate", ["exported/p.db", "exported/d.h5"])
        self.save_state("evaluated")
        self.reference("report", ["evaluated/p.db", "evaluated/d.h5"])
        self.setup_detect()

    def setup_detect(self):
        config = os.path.join(self.ref, "detect_small.json")
        with open(os.path.join(self.source, "sample_data", "detect.json")) as f:
            text = f.read()
        detect = json.loads(text)
        detect["home"].update({"recordings": 4, "frames": 9, "step": 3})
        with open(config, "w") as f:
            json.dump(detect, f)
        self.fresh_trial()
        self.run(["synth", "--config", config, "--out", os.path.join(self.ref, "detect_synth"),
                  "-q"])
        self.run(["init", "p.db", "-q"])
        self.run(["import", "--project", "p.db", "-q", os.path.join(self.ref, "detect_synth")])
        self.run(["train-detector", "--project", "p.db", "--out", "detector.json", "-q"])
        self.save_state("detect_input")
        self.reference("detect", ["detect_input/p.db", "detect_input/detector.json"])

    def reference(self, job, inputs):
        self.inputs[job] = inputs
        self.fresh_trial()
        self.copy_in(*inputs)
        start = time.monotonic()
        self.run(self.commands[job])
        self.durations[job] = time.monotonic() - start
        self.save_state("result_" + job)

    # ---- checks --------------------------------------------------------------------------
    def trial_once(self, job):
        """One killed run and its recovery; returns (outcome, problems)."""
        self.fresh_trial()
        self.copy_in(*self.inputs[job])
        before = {p: db_rows(os.path.join(self.trial, p), with_times=True)
                  for p in databases(self.trial)}
        delay = self.rng.uniform(0.02, 1.0) * self.durations[job]
        process = subprocess.Popen([self.tessera] + self.commands[job], cwd=self.trial,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        killed = process.poll() is None
        if killed:
            process.send_signal(signal.SIGKILL)
        process.communicate()
        problems = []
        for path, rows in before.items():
            problems += check_database(os.path.join(self.trial, path), rows)
        reference = os.path.join(self.ref, "result_" + job)
        problems += check_outputs_complete(self.trial, reference)
        if problems:
            return "killed" if killed else "finished", problems
        complete = not tree_differences(self.trial, reference)
        outcome = ("killed after completing" if complete else "killed") if killed else "finished"
        rerun = self.run(self.commands[job], check=False)
        lines = rerun.stderr.strip().splitlines()
        if rerun.returncode != 0 and len(lines) != 1:
            return outcome, ["the rerun's refusal is not one line: %r" % rerun.stderr]
        if complete:  # a second run of a finished job: it may refuse, or do its work again
            return outcome + (", rerun refused: " + lines[0] if rerun.returncode else ""), []
        if rerun.returncode != 0:
            options = re.findall(r"--[a-z][a-z-]+", rerun.stderr)
            if not options:
                return outcome, ["the rerun refused without naming an option: " + lines[0]]
            rerun = self.run(self.commands[job] + [options[-1]], check=False)
            if rerun.returncode != 0:
                return outcome, ["the rerun with %s failed: %s" % (options[-1], rerun.stderr)]
            outcome += ", rerun needed " + options[-1]
        differences = tree_differences(self.trial, reference,
                                       DETECT_VIEW if job == "detect" else None)
        return outcome, ["after the rerun: " + d for d in differences]


def databases(folder):
    return [name for name in os.listdir(folder) if name.endswith(".db")]


def db_rows(path, with_times, view=None):
    """Every table's rows, as sets of tuples (time columns left out unless asked), or the rows of
    the queries of `view`."""
    con = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
    try:
        if view:
            return [sorted(con.execute(query), key=repr) for query in view]
        tables = [r[0] for r in con.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")]
        rows = {}
        for table in tables:
            columns = [r[1] for r in con.execute("PRAGMA table_info(%s)" % table)
                       if with_times or not TIME_COLUMN.search(r[1])]
            rows[table] = set(con.execute("SELECT %s FROM %s" % (", ".join(columns), table)))
        return rows
    finally:
        con.close()


def check_database(path, rows_before):
    if not os.path.exists(path):
        return ["%s is gone" % path]
    con = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
    try:
        integrity = con.execute("PRAGMA integrity_check").fetchone()[0]
    finally:
        con.close()
    if integrity != "ok":
        return ["%s: integrity_check says %s" % (path, integrity)]
    after = db_rows(path, with_times=True)
    lost = ["%s: %d rows of %s lost" % (path, len(rows - after.get(table, set())), table)
            for table, rows in rows_before.items() if rows - after.get(table, set())]
    return lost


def files_in(folder):
    found = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            path = os.path.join(root, name)
            relative = os.path.relpath(path, folder)
            if not relative.endswith(IGNORED_SUFFIXES):
                found[relative] = path
    return found


def same_file(a, b, view=None):
    if os.path.isdir(a) or os.path.isdir(b):
        return os.path.isdir(a) and os.path.isdir(b)
    if a.endswith(".db"):
        return db_rows(a, False, view) == db_rows(b, False, view)
    if a.endswith(".json"):  # model files say when they were made
        return without_times(a) == without_times(b)
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def without_times(path):
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if not TIME_COLUMN.search(k)}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value
    try:
        with open(path) as f:
            return strip(json.load(f))
    except ValueError:
        with open(path, "rb") as f:
            return f.read()


def check_outputs_complete(trial, reference):
    """Every file the reference has, if present under its final name, is complete."""
    mine, theirs = files_in(trial), files_in(reference)
    return ["%s exists but differs from the uninterrupted run's" % name
            for name, path in sorted(mine.items())
            if name in theirs and not name.endswith(".db") and not os.path.isdir(path)
            and not is_inside_partial(name) and not same_file(path, theirs[name])]


def is_inside_partial(relative):
    return any(part.endswith(".partial") or ".partial-" in part
               for part in relative.split(os.sep)[:-1])


def tree_differences(trial, reference, view=None):
    mine, theirs = files_in(trial), files_in(reference)
    out = ["%s is left behind" % n for n in sorted(set(mine) - set(theirs))]
    out += ["%s is missing" % n for n in sorted(set(theirs) - set(mine))]
    out += ["%s differs" % n for n in sorted(set(mine) & set(theirs))
            if not same_file(mine[n], theirs[n], view)]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tessera", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", default=",".join(JOBS))
    args = parser.parse_args()
    jobs = args.jobs.split(",")
    unknown = [j for j in jobs if j not in JOBS]
    if unknown:
        parser.error("unknown job %s (jobs: %s)" % (", ".join(unknown), ", ".join(JOBS)))
    harness = Harness(args)
    harness.setup()
    failed = 0
    summary = {}
    for job in jobs:
        for trial in range(args.trials):
            outcome, problems = harness.trial_once(job)
            kind = outcome.split(": ")[0]  # without the refusal's text
            summary.setdefault(job, {}).setdefault(kind, 0)
            summary[job][kind] += 1
            status = "FAIL" if problems else "ok"
            print("%-12s trial %2d: %s: %s" % (job, trial + 1, status, outcome), flush=True)
            for problem in problems:
                print("    " + problem, flush=True)
            failed += bool(problems)
    print("\n| job | reference run (s) | trials | outcomes |\n|---|---|---|---|")
    for job in jobs:
        outcomes = ", ".join("%s %d" % item for item in sorted(summary[job].items()))
        print("| %s | %.2f | %d | %s |" % (job, harness.durations[job], args.trials, outcomes))
    print("\n%d of %d trials failed" % (failed, args.trials * len(jobs)))
    shutil.rmtree(harness.trial, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
