#!/usr/bin/python3
"""A person cloud's mean colour per SRL sequence and gender (docs/accuracy.md, Colour across
the sequences).

Reads a `tessera export` dataset and prints, per sequence, the mean Y', Cb and Cr of the clouds
(Rec. 601, as the Y'CbCr features compute them) for men and women, how well a person's mean
in sequence 1 predicts theirs in the other sequences, and men's minus women's mean Y' by height
above the floor (the crop frame's z, in bands of 0.2 m), and in the head band (1.4-1.6 m)
apart for persons facing the sensor and turned away from it. A colour model trained on all four
sequences learns one relation between colour and gender; if that relation changes from one
sequence to the next, what it learns on one misleads it on another.

Usage: colour_by_sequence.py DATASET.h5
"""

import argparse

import numpy as np

from dataset_file import fail, luma, open_dataset

MIN_POINTS = 50
BAND = 0.2  # m of height
BANDS = 10
MIN_BAND_POINTS = 20
HEAD_BAND = 7  # 1.4-1.6 m: a woman's face, a man's chin and neck
CHANNELS = {
    "Y'": (0.299, 0.587, 0.114, 0.0),
    "Cb": (-0.168736, -0.331264, 0.5, 128.0),
    "Cr": (0.5, -0.418688, -0.081312, 128.0),
}


def read_means(dataset_file):
    """Per sample: person code, sequence, orientation, gender label, the cloud's mean of each
    channel, and its mean Y' per height band (NaN where the band has few points)."""
    with open_dataset(dataset_file, ("clouds/offsets", "samples/sequence", "labels/gender"),
                      "a Tessera dataset with a gender label") as f:
        offsets = f["clouds/offsets"][:]
        rgb = f["clouds/rgb"]
        xyz = f["clouds/xyz"]
        codes = np.array([c.decode("utf-8") for c in f["samples/person"][:]])
        sequence = f["samples/sequence"][:]
        orientation = f["samples/orientation_deg"][:]
        gender = f["labels/gender"][:]
        means = {name: np.full(len(codes), np.nan) for name in CHANNELS}
        by_height = np.full((len(codes), BANDS), np.nan)
        for i in range(len(codes)):
            if offsets[i + 1] - offsets[i] < MIN_POINTS:
                continue
            colours = rgb[offsets[i]:offsets[i + 1]].astype(np.float64)
            c = colours.mean(axis=0)
            for name, (r, g, b, offset) in CHANNELS.items():
                means[name][i] = r * c[0] + g * c[1] + b * c[2] + offset
            band = np.floor(xyz[offsets[i]:offsets[i + 1], 2] / BAND).astype(int)
            y = luma(colours)
            for k in range(BANDS):
                inside = band == k
                if inside.sum() >= MIN_BAND_POINTS:
                    by_height[i, k] = y[inside].mean()
    return codes, sequence, orientation, gender, means, by_height


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset")
    args = parser.parse_args()
    codes, sequence, orientation, gender, means, by_height = read_means(args.dataset)
    sequences = [s for s in (1, 2, 3, 4) if (sequence == s).any()]
    if 1 not in sequences:
        fail(f"{args.dataset}: has no sequence-1 samples")
    persons = sorted(set(codes))
    for name, value in means.items():
        print(f"{name}:")
        for s in sequences:
            chosen = (sequence == s) & ~np.isnan(value)
            men, women = value[chosen & (gender == 1)], value[chosen & (gender == 0)]
            if len(men) == 0 or len(women) == 0:
                continue
            print(f"  sequence {s}: men {men.mean():6.1f}, women {women.mean():6.1f}, "
                  f"men - women {men.mean() - women.mean():+5.1f}")
        per_person = {}
        for s in sequences:
            per_person[s] = np.array([
                np.nanmean(value[(codes == p) & (sequence == s)])
                if ((codes == p) & (sequence == s) & ~np.isnan(value)).any() else np.nan
                for p in persons])
        for s in sequences[1:]:
            both = ~np.isnan(per_person[1]) & ~np.isnan(per_person[s])
            if both.sum() < 3:
                continue
            r = np.corrcoef(per_person[1][both], per_person[s][both])[0, 1]
            gap = np.abs(per_person[1][both] - per_person[s][both]).mean()
            print(f"  a person's mean, sequence 1 against {s}: r = {r:.2f}, "
                  f"mean absolute difference {gap:.1f}")
    print("Y', men - women by height (clouds with points there):")
    for k in range(BANDS):
        cells = []
        for s in sequences:
            chosen = (sequence == s) & ~np.isnan(by_height[:, k])
            men, women = by_height[chosen & (gender == 1), k], by_height[chosen & (gender == 0), k]
            cells.append(f"seq {s} {men.mean() - women.mean():+5.1f} ({chosen.sum():4d})"
                         if len(men) and len(women) else f"seq {s}     -")
        print(f"  {k * BAND:.1f}-{(k + 1) * BAND:.1f} m: " + ", ".join(cells))
    turned = np.abs((orientation + 180.0) % 360.0 - 180.0)
    head = by_height[:, HEAD_BAND]
    print(f"Y' at {HEAD_BAND * BAND:.1f}-{(HEAD_BAND + 1) * BAND:.1f} m by orientation"
          " (men, women, men - women, clouds):")
    for s in sequences:
        for name, chosen in (("facing the sensor", turned <= 45), ("turned away", turned >= 135)):
            chosen = chosen & (sequence == s) & ~np.isnan(head)
            men, women = head[chosen & (gender == 1)], head[chosen & (gender == 0)]
            if len(men) and len(women):
                print(f"  sequence {s}, {name}: {men.mean():.1f}, {women.mean():.1f}, "
                      f"{men.mean() - women.mean():+.1f} ({chosen.sum()})")


if __name__ == "__main__":
    main()
