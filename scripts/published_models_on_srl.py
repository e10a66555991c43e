#!/usr/bin/env python3
"""The SRL authors' published models (trained on real people) on an SRL-layout folder.

Runs `tessera classify --json` with gender.yaml, long-hair.yaml and long-trousers.yaml over every
cloud of the folder, and compares with its groundtruth.txt: accuracy per attribute and sequence,
balanced accuracy (the mean of the two classes' recalls, for the unbalanced long trousers) and the
share of each class caught. A synthetic person that a classifier trained on real people reads
correctly looks real where it matters (docs/accuracy.md, Realism).

Usage: scripts/published_models_on_srl.py SRL_FOLDER [--tessera BIN] [--models DIR]
                                          [--truth groundtruth_true.txt]
Prints a Markdown table; exit 2 with one line on bad input.
"""
import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = {"gender": "gender.yaml", "long_hair": "long-hair.yaml",
          "long_trousers": "long-trousers.yaml"}
# groundtruth.txt columns (realdata/README.md): id gender age unused has_glasses has_jacket
# has_hat unused unused has_long_sleeves has_long_hair has_long_trousers.
COLUMN = {"gender": 1, "long_hair": 10, "long_trousers": 11}
CLOUD = re.compile(r"person_(\d+)_(\d+)_(\d+)_cloud\.pcd$")


def fail(message):
    print("published_models_on_srl.py: " + message, file=sys.stderr)
    sys.exit(2)


def read_truth(path):
    truth = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            words = line.split()
            if not words or words[0].startswith("#"):
                continue
            if len(words) < 12:
                fail(f"{path}:{number}: expected 12 columns, found {len(words)}")
            labels = {}
            for attribute, column in COLUMN.items():
                value = words[column]
                labels[attribute] = 1 if value in ("male", "1") else 0
            truth[int(words[0])] = labels
    return truth


def classify(tessera, models, folder):
    command = [tessera, "classify", "--json"]
    for file in MODELS.values():
        command += ["--model", os.path.join(models, file)]
    command.append(folder)
    run = subprocess.run(command, capture_output=True, text=True, check=False)
    if run.returncode != 0:
        fail(run.stderr.strip() or f"tessera classify exited with {run.returncode}")
    return json.loads(run.stdout)["clouds"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("folder")
    parser.add_argument("--tessera", default=os.path.join(
        HERE, "..", "build", "release", "app", "cli", "tessera"))
    parser.add_argument("--models", default=os.path.join(
        HERE, "..", "..", "shared", "realdata", "srl", "models"))
    parser.add_argument("--truth", help="labels file (default: the folder's groundtruth.txt)")
    a = parser.parse_args()
    truth_path = a.truth or os.path.join(a.folder, "groundtruth.txt")
    if not os.path.isfile(truth_path):
        fail(f"{truth_path}: no such file")
    for file in MODELS.values():
        if not os.path.isfile(os.path.join(a.models, file)):
            fail(f"{os.path.join(a.models, file)}: no such file")
    truth = read_truth(truth_path)
    # counts[attribute][sequence][true label] = [right, total]
    counts = {m: {} for m in MODELS}
    for cloud in classify(a.tessera, a.models, a.folder):
        match = CLOUD.search(cloud["source"])
        if not match:
            continue
        person, sequence = int(match.group(1)), int(match.group(2))
        if person not in truth:
            fail(f"{cloud['source']}: person {person} is not in {truth_path}")
        for result in cloud["results"]:
            attribute = result["attribute"]
            want = truth[person][attribute]
            cell = counts[attribute].setdefault(sequence, {0: [0, 0], 1: [0, 0]})
            cell[want][1] += 1
            cell[want][0] += int(result["label"] == want)
    print("| attribute | sequence | clouds | accuracy | balanced accuracy | yes caught | no caught |")
    print("|---|---|---|---|---|---|---|")
    for attribute in MODELS:
        for sequence in sorted(counts[attribute]):
            c = counts[attribute][sequence]
            total = c[0][1] + c[1][1]
            right = c[0][0] + c[1][0]
            recalls = [c[k][0] / c[k][1] for k in (1, 0) if c[k][1]]
            balanced = sum(recalls) / len(recalls)
            yes = f"{100 * c[1][0] / c[1][1]:.1f}%" if c[1][1] else "-"
            no = f"{100 * c[0][0] / c[0][1]:.1f}%" if c[0][1] else "-"
            print(f"| {attribute} | {sequence} | {total} | {100 * right / total:.1f}% | "
                  f"{100 * balanced:.1f}% | {yes} | {no} |")


if __name__ == "__main__":
    main()
