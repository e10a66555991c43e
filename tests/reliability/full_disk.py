#!/usr/bin/python3
"""Writes projects, datasets, feature caches, models, reports and synth folders onto a small tmpfs
that fills up, and into a read-only project, and checks what is left (docs/RELIABILITY.md).

For every job and every amount of free space (fractions of what the job writes): the job either
succeeds with its output complete, or fails with exit 2 and one line naming a file on the full
filesystem, leaving nothing half-written there and the project as it was.
Needs root (it mounts a tmpfs); exits 77, skipped, without it.

usage: full_disk.py --tessera BIN --source SRC --work DIR
"""
import argparse
import os
import shutil
import sqlite3
import subprocess
import sys

SQLITE_OWN = ("-wal", "-shm", "-journal")
FRACTIONS = [0.0, 0.02, 0.3, 0.7, 0.98, 3.0]


def run(tessera, argv, cwd):
    return subprocess.run([tessera] + argv, cwd=cwd, capture_output=True, text=True)


def must(done, what):
    if done.returncode != 0:
        raise SystemExit("setup failed (%s): %s" % (what, done.stderr))


def mount(point, size_mb, read_only=False):
    os.makedirs(point, exist_ok=True)
    options = "size=%dm" % size_mb + (",ro" if read_only else "")
    subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", point], check=True)


def remount_read_only(point):
    subprocess.run(["mount", "-o", "remount,ro", point], check=True)


def umount(point):
    subprocess.run(["umount", point], check=False)


def fill(point, leave_bytes):
    """Leaves about `leave_bytes` free on the filesystem at `point`."""
    stat = os.statvfs(point)
    free = stat.f_bavail * stat.f_frsize
    size = free - leave_bytes
    if size > 0:
        fd = os.open(os.path.join(point, "filler"), os.O_CREAT | os.O_WRONLY)
        try:
            os.posix_fallocate(fd, 0, size)
        finally:
            os.close(fd)


def tree(folder):
    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            path = os.path.join(root, name)
            out[os.path.relpath(path, folder)] = path
    return out


def copy_db(src, dst):
    """The project and its write-ahead log, which may hold committed pages not yet in the file."""
    shutil.copy(src, dst)
    if os.path.exists(src + "-wal"):
        shutil.copy(src + "-wal", dst + "-wal")


def db_rows(path):
    """Every row of every table, read from a copy (reading in place needs space for -shm)."""
    scratch = os.path.join(os.path.dirname(os.path.dirname(path)), "scratch")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    copy = os.path.join(scratch, "copy.db")
    copy_db(path, copy)
    con = sqlite3.connect(copy)
    try:
        if con.execute("PRAGMA integrity_check").fetchone()[0] != "ok":
            return "integrity_check fails"
        tables = [r[0] for r in con.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")]
        return {t: sorted(con.execute("SELECT * FROM %s" % t), key=repr) for t in tables}
    finally:
        con.close()


def size_of(path):
    if os.path.isdir(path):
        return sum(os.path.getsize(p) for p in tree(path).values() if os.path.isfile(p))
    return os.path.getsize(path)


class Cases:
    def __init__(self, args):
        self.tessera = os.path.abspath(args.tessera)
        self.work = os.path.abspath(args.work)
        self.small = os.path.join(self.work, "small")
        tiny = os.path.join(os.path.abspath(args.source), "sample_data", "tiny.json")
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(self.work)
        w = self.work
        must(run(self.tessera, ["synth", "--config", tiny, "--out", "synth", "-q"], w), "synth")
        must(run(self.tessera, ["init", "empty.db", "-q"], w), "init")
        shutil.copy(os.path.join(w, "empty.db"), os.path.join(w, "p.db"))
        must(run(self.tessera, ["import", "--project", "p.db", "-q", "synth"], w), "import")
        shutil.copy(os.path.join(w, "p.db"), os.path.join(w, "imported.db"))
        must(run(self.tessera, ["votes", "import", "--project", "p.db", "-q",
                                "synth/votes.csv"], w), "votes")
        must(run(self.tessera, ["export", "--project", "p.db", "-q", "d.h5"], w), "export")
        must(run(self.tessera, ["evaluate", "--project", "p.db", "--dataset", "d.h5", "--cache",
                                "cache", "--rounds", "1", "--attributes", "long_sleeves",
                                "--name", "e", "-q"], w), "evaluate")
        s = self.small
        # name: (files copied onto the small filesystem first, command, output on it)
        self.cases = {
            "import into a project": (
                {"empty.db": "p.db"},
                ["import", "--project", s + "/p.db", "-q", "synth"], None),
            "votes import into a project": (
                {"imported.db": "p.db"},
                ["votes", "import", "--project", s + "/p.db", "-q", "synth/votes.csv"], None),
            "evaluate into a project": (
                {"p.db": "p.db"},
                ["evaluate", "--project", s + "/p.db", "--dataset", "d.h5", "--cache", "cache",
                 "--rounds", "1", "--attributes", "long_sleeves", "--name", "f", "-q"], None),
            "export a dataset": (
                {}, ["export", "--project", "p.db", "-q", s + "/d.h5"], "d.h5"),
            "build a feature cache": (
                {}, ["train", "--dataset", "d.h5", "--attribute", "long_sleeves", "--cache",
                     s + "/cache", "--out", "m.json", "--force", "-q"], "cache"),
            "write a model": (
                {}, ["train", "--dataset", "d.h5", "--attribute", "long_sleeves", "--cache",
                     "cache", "--out", s + "/m.json", "-q"], "m.json"),
            "write a report": (
                {}, ["report", "--project", "p.db", "e", "--out", s + "/report", "-q"], "report"),
            "generate a synth folder": (
                {}, ["synth", "--config", tiny, "--out", s + "/synth", "-q"], "synth"),
        }

    def needed(self, name):
        """What the job writes onto the small filesystem, measured on a roomy one."""
        files, argv, output = self.cases[name]
        mount(self.small, 1024)
        try:
            self.place(files)
            before = size_of(self.small)
            must(run(self.tessera, argv, self.work), name)
            # A project also needs room for its write-ahead log and its index (-shm).
            return max(size_of(self.small) - before, 256 * 1024)
        finally:
            umount(self.small)

    def place(self, files):
        for src, dst in files.items():
            copy_db(os.path.join(self.work, src), os.path.join(self.small, dst))

    def check(self, name, fraction, need):
        files, argv, output = self.cases[name]
        mount(self.small, 1024)
        try:
            self.place(files)
            before_rows = {dst: db_rows(os.path.join(self.small, dst)) for dst in files.values()}
            fill(self.small, int(need * fraction))
            before = set(tree(self.small))
            done = run(self.tessera, argv, self.work)
            lines = done.stderr.strip().splitlines()
            if done.returncode == 0:
                if output and not os.path.exists(os.path.join(self.small, output)):
                    return "succeeded", ["exit 0 but %s is missing" % output]
                return "succeeded", []
            problems = []
            if done.returncode != 2:
                problems.append("exit %d, not 2" % done.returncode)
            if len(lines) != 1 or self.small not in lines[0]:
                problems.append("not one line naming a file on the full disk: %r" % done.stderr)
            left = [n for n in set(tree(self.small)) - before if not n.endswith(SQLITE_OWN)]
            problems += ["%s left behind" % n for n in sorted(left)]
            for dst, rows in before_rows.items():
                if db_rows(os.path.join(self.small, dst)) != rows:
                    problems.append("%s changed" % dst)
            return "refused: " + (lines[0] if lines else ""), problems
        finally:
            umount(self.small)

    def read_only(self):
        """Writing jobs on a project on a read-only filesystem."""
        results = []
        for name, argv in [
                ("import", ["import", "--project", self.small + "/p.db", "-q", "synth"]),
                ("votes import", ["votes", "import", "--project", self.small + "/p.db", "-q",
                                  "synth/votes.csv"]),
                ("evaluate", ["evaluate", "--project", self.small + "/p.db", "--dataset",
                              "d.h5", "--cache", "cache", "--rounds", "1", "--attributes",
                              "long_sleeves", "--name", "g", "-q"])]:
            mount(self.small, 64)
            try:
                self.place({"imported.db" if name == "import" else "p.db": "p.db"})
                rows = db_rows(os.path.join(self.small, "p.db"))
                remount_read_only(self.small)
                done = run(self.tessera, argv, self.work)
                lines = done.stderr.strip().splitlines()
                problems = []
                if done.returncode != 2 or len(lines) != 1 or "p.db" not in lines[0]:
                    problems.append("exit %d: %r" % (done.returncode, done.stderr))
                if db_rows(os.path.join(self.small, "p.db")) != rows:
                    problems.append("the project changed")
                results.append((name, lines[0] if lines else "", problems))
            finally:
                umount(self.small)
        return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tessera", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--skip", action="append", default=[],
                        help="leave out a case by its name (a known, documented failure)")
    args = parser.parse_args()
    if os.geteuid() != 0:
        print("skipped: mounting a tmpfs needs root")
        return 77
    cases = Cases(args)
    failed = 0
    print("| job | writes | free space | outcome |\n|---|---|---|---|")
    for name in cases.cases:
        if name in args.skip:
            print("| %s | | | skipped (--skip) |" % name)
            continue
        need = cases.needed(name)
        for fraction in FRACTIONS:
            outcome, problems = cases.check(name, fraction, need)
            print("| %s | %.0f kB | %.0f%% | %s%s |" % (name, need / 1024, fraction * 100, outcome,
                                                        "" if not problems else " **FAIL**"),
                  flush=True)
            for p in problems:
                print("    " + p, flush=True)
            failed += bool(problems)
    for name, line, problems in cases.read_only():
        print("| %s, read-only project | | | %s%s |" % (name, line, " **FAIL**" if problems else ""))
        for p in problems:
            print("    " + p)
        failed += bool(problems)
    shutil.rmtree(cases.work, ignore_errors=True)
    print("\n%d failed" % failed)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
