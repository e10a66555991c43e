#!/usr/bin/python3
"""How a garment pattern's contrast in the cloud changes with distance (docs/accuracy.md,
Pattern contrast and distance).

Reads a `tessera export` dataset of a synthetic set and the set's persons.json, and prints, per
distance band, the median spread of luma (Y', as the Y'CbCr features compute it) over the points
in the middle of the torso and of the thighs, per pattern of the garment seen there. A model that learns this spread learns the pattern at the distances it was
trained on; if the spread falls with distance, the feature means something else at every distance.

Usage: pattern_contrast.py DATASET.h5 PERSONS.json
"""

import argparse
import json

import numpy as np

from dataset_file import fail, luma, open_dataset

# Heights as shares of the crop's highest point: chest to waist, and mid-thigh to knee; only
# points within HALF_WIDTH of the cloud's median y, so that arms and skin stay out.
BANDS = {"torso": (0.55, 0.72), "thighs": (0.30, 0.42)}
HALF_WIDTH = 0.08
DISTANCES = [(0.0, 1.2), (1.2, 2.0), (2.0, 3.0), (3.0, 9.0)]
MIN_POINTS = 30


def visible_patterns(persons_file):
    """Per person code: the pattern of the torso's outermost garment, and the thighs'."""
    try:
        with open(persons_file, encoding="utf-8") as f:
            persons = json.load(f)["persons"]
    except (OSError, ValueError, KeyError) as e:
        fail(f"{persons_file}: not a synth persons.json ({e})")
    patterns = {}
    for p in persons:
        look = p["appearance"]
        kinds = look["patterns"]
        upper = kinds["outer"] if look["outer"] != "none" else kinds["top"]
        patterns[p["code"]] = {"torso": upper, "thighs": kinds["bottom"]}
    return patterns


def luma_spreads(dataset_file):
    """Per sample: person code, distance, and the luma spread in each band (NaN if few points)."""
    with open_dataset(dataset_file, ("clouds", "samples")) as f:
        offsets = f["clouds/offsets"][:]
        xyz = f["clouds/xyz"]
        rgb = f["clouds/rgb"]
        codes = [c.decode("utf-8") for c in f["samples/person"][:]]
        distance = f["samples/distance"][:]
        spreads = {band: np.full(len(codes), np.nan) for band in BANDS}
        for i in range(len(codes)):
            points = xyz[offsets[i]:offsets[i + 1]]
            if len(points) == 0:
                continue
            z = points[:, 2]
            middle = np.abs(points[:, 1] - np.median(points[:, 1])) < HALF_WIDTH
            c = rgb[offsets[i]:offsets[i + 1]].astype(np.float64)
            y = luma(c)
            top = z.max()
            for band, (lo, hi) in BANDS.items():
                inside = middle & (z >= lo * top) & (z < hi * top)
                if inside.sum() >= MIN_POINTS:
                    spreads[band][i] = y[inside].std()
    return codes, distance, spreads


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset")
    parser.add_argument("persons")
    args = parser.parse_args()
    patterns = visible_patterns(args.persons)
    codes, distance, spreads = luma_spreads(args.dataset)
    unknown = sorted({c for c in codes if c not in patterns})
    if unknown:
        fail(f"{args.persons}: has no person {unknown[0]} of {args.dataset}")
    print("median luma spread (0-255) in the middle of the body, by pattern and distance "
          "(samples)")
    for band in BANDS:
        kinds = np.array([patterns[c][band] for c in codes])
        print(f"{band}:")
        for kind in sorted(set(kinds), key=lambda k: (k != "plain", k)):
            cells = []
            for lo, hi in DISTANCES:
                chosen = spreads[band][(kinds == kind) & (distance >= lo) & (distance < hi)]
                chosen = chosen[~np.isnan(chosen)]
                cells.append(f"{lo:.1f}-{hi:.1f} m {np.median(chosen):5.1f} ({len(chosen):4d})"
                             if len(chosen) else f"{lo:.1f}-{hi:.1f} m     -")
            print(f"  {kind:18s} " + ", ".join(cells))


if __name__ == "__main__":
    main()
