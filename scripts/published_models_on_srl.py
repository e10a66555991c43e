#!/usr/bin/env python3
"""The SRL authors' published models (trained on real people) on an SRL-layout folder.

Runs `tessera classify --json` with gender.yaml, long-hair.yaml and long-trousers.yaml over every
cloud of the folder, and compares with its groundtruth.txt: accuracy per attribute and sequence,
balanced accuracy (the mean of the two classes' recalls, for the unbalanced long trousers) and the
share of each class caught. A synthetic person that a classifier trained on real people reads
correctly looks real where it matters (docs/accuracy.md, Realism).

With --trees it also compares, tree by tree, where the folder's clouds fall against each
threshold with where the real training samples fell (the model file's sample counts of the two
leaves): the features in which the synthetic people differ from the real ones.

Usage: scripts/published_models_on_srl.py SRL_FOLDER [--tessera BIN] [--models DIR]
                                          [--truth groundtruth_true.txt] [--trees [N]]
Prints Markdown tables; exit 2 with one line on bad input.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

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


def classify(tessera, models, folder, trees=False):
    command = [tessera, "classify", "--json"] + (["--trees"] if trees else [])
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
    parser.add_argument("--trees", type=int, nargs="?", const=8, default=0,
                        help="also compare each tree's split with the real training set's; "
                             "list the N trees that differ most (default 8)")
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
    clouds = classify(a.tessera, a.models, a.folder, a.trees > 0)
    for cloud in clouds:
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
    if a.trees > 0:
        compare_trees(a, clouds)


def read_trees(tessera, models):
    """Each model's trees and volumes, from its Tessera model file (convert-model)."""
    out = {}
    with tempfile.TemporaryDirectory() as folder:
        for attribute, file in MODELS.items():
            target = os.path.join(folder, attribute + ".json")
            run = subprocess.run([tessera, "convert-model", "-q", os.path.join(models, file),
                                  target], capture_output=True, text=True, check=False)
            if run.returncode != 0:
                fail(run.stderr.strip())
            with open(target, encoding="utf-8") as f:
                out[attribute] = json.load(f)
    return out


def compare_trees(a, clouds):
    names = ["points", "sphericity", "flatness", "linearity", "std. dev.", "kurtosis",
             "dev. from median", "residual planarity", "point ratio", "width (y)", "depth (x)",
             "height (z)", "aspect x/y", "Y' sum", "Cb sum", "Cr sum", "Y' dev.", "Cb dev.",
             "Cr dev."]
    models = read_trees(a.tessera, a.models)
    print()
    print("| attribute | trees | mean gap, geometry | mean gap, colour | largest gap |")
    print("|---|---|---|---|---|")
    worst = []
    for attribute, model in models.items():
        values = [[] for _ in model["trees"]]
        for cloud in clouds:
            for result in cloud["results"]:
                if result["attribute"] == attribute:
                    for k, v in enumerate(result["trees"]):
                        values[k].append(v)
        gaps = {"geometry": [], "colour": []}
        for k, tree in enumerate(model["trees"]):
            left, right = tree["samples"]
            real = left / (left + right)
            missing_left = tree["missing"] == "left"
            side = [(v <= tree["threshold"]) if v is not None else missing_left
                    for v in values[k]]
            synthetic = sum(side) / len(side)
            group = "colour" if tree["feature"] >= 13 else "geometry"
            gaps[group].append(abs(synthetic - real))
            finite = [v for v in values[k] if v is not None]
            worst.append((abs(synthetic - real), attribute, k, tree, real, synthetic,
                          statistics.median(finite) if finite else None,
                          model["volumes"][tree["volume"]]["bounds"]))
        mean = {g: (sum(v) / len(v) if v else 0.0) for g, v in gaps.items()}
        largest = max(gaps["geometry"] + gaps["colour"])
        print(f"| {attribute} | {len(model['trees'])} | {100 * mean['geometry']:.1f} points "
              f"({len(gaps['geometry'])}) | {100 * mean['colour']:.1f} points "
              f"({len(gaps['colour'])}) | {100 * largest:.1f} points |")
    print()
    print("| attribute | tree | feature | volume x0 y0 z0 x1 y1 z1 | threshold | real <= | "
          "synthetic <= | synthetic median |")
    print("|---|---|---|---|---|---|---|---|")
    for gap, attribute, k, tree, real, synthetic, median, bounds in sorted(
            worst, key=lambda w: -w[0])[:a.trees]:
        box = " ".join(f"{b:.2f}" for b in bounds)
        med = f"{median:.4g}" if median is not None else "missing"
        print(f"| {attribute} | {k} | {names[tree['feature']]} | {box} | "
              f"{tree['threshold']:.4g} | {100 * real:.0f}% | {100 * synthetic:.0f}% | {med} |")


if __name__ == "__main__":
    main()
