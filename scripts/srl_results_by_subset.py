#!/usr/bin/python3
"""The SRL authors' per-frame test results, scored per Fig. 4 subset (docs/evaluation.md, Subsets).

usage: scripts/srl_results_by_subset.py [RESULTS.csv]

RESULTS.csv is the CSV that ships as `jacket.yaml` beside the published models
(../shared/realdata/srl/models/jacket-not-a-model.yaml by default): one row per test frame with
the run (`iteration`), the frame's identifier person_<n>_<sequence>_<frame>, whether the
prediction was right (`correct`) and the person's position. For each subset it prints the
accuracy of the frames pooled over the runs and the mean and standard deviation of the runs'
accuracies, beside the figure Fig. 4 of the first paper prints for the jacket (row "Ours").
"""
import csv
import math
import os
import sys
from collections import defaultdict

FIG4_JACKET_OURS = {"(1)": 60.8, "(1)-(3)": 59.3, "(1)-(4)": 59.0, "d>0.8m": 59.1}
FAR_DISTANCE = 0.8  # m


def sequence_of(row):
    return int(row["identifier"].split("_")[2])


def distance_of(row):
    return math.hypot(float(row["position_x"]), float(row["position_y"]))


SUBSETS = {
    "(1)": lambda r: sequence_of(r) == 1,
    "(1)-(3)": lambda r: 1 <= sequence_of(r) <= 3,
    "(1)-(4)": lambda r: 1 <= sequence_of(r) <= 4,
    "d>0.8m": lambda r: distance_of(r) > FAR_DISTANCE,
}


def main():
    default = os.path.join(os.path.dirname(__file__), "..", "..", "shared", "realdata", "srl",
                           "models", "jacket-not-a-model.yaml")
    path = sys.argv[1] if len(sys.argv) > 1 else default
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            raise ValueError("no test frame")
        for r in rows:
            sequence_of(r), distance_of(r), int(r["correct"]), r["iteration"]
    except (OSError, KeyError, ValueError, IndexError) as e:
        sys.exit(f"{path}: not the authors' per-frame results ({e})")
    runs = sorted({r["iteration"] for r in rows}, key=int)
    print(f"{path}: {len(rows)} test frames in {len(runs)} runs")
    print(f"{'subset':8} {'pooled':>7} {'mean':>6} {'std':>5} {'frames/run':>10}  Fig. 4 (jacket, Ours)")
    for name, keep in SUBSETS.items():
        per_run = defaultdict(lambda: [0, 0])
        for r in rows:
            if keep(r):
                counts = per_run[r["iteration"]]
                counts[0] += int(r["correct"])
                counts[1] += 1
        accuracies = [c / n for c, n in per_run.values() if n]
        mean = sum(accuracies) / len(accuracies)
        std = math.sqrt(sum((a - mean) ** 2 for a in accuracies) / max(1, len(accuracies) - 1))
        pooled = sum(c for c, _ in per_run.values()) / sum(n for _, n in per_run.values())
        frames = sum(n for _, n in per_run.values()) / len(per_run)
        print(f"{name:8} {100 * pooled:6.1f}% {100 * mean:5.1f}% {100 * std:5.1f} {frames:10.0f}"
              f"  {FIG4_JACKET_OURS[name]:.1f}%")


if __name__ == "__main__":
    main()
