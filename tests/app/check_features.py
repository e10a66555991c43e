#!/usr/bin/python3
"""Independent check of `tessera features --json` with numpy and colorsys (Debian's python3).

usage: check_features.py POINTS.txt FEATURES.json
POINTS.txt holds one point a line, "x y z r g b" (x, y, z float32 values printed exactly);
FEATURES.json is the output of `tessera features --json` on the same points. Exits 1 on the first
feature that differs by more than its tolerance: 1e-9 relative to max(1, |value|) where Tessera's
sums are exact, and what the 2^-20 m grid of the coordinates and the 1/4096 degree and 2^-20 steps
of H and S allow elsewhere (docs/features.md, Exact sums).
"""
import colorsys
import json
import math
import sys

import numpy as np


def features(xyz, rgb, voxel):
    x0, y0, z0, x1, y1, z1 = voxel
    inside = ((xyz[:, 0] >= x0) & (xyz[:, 0] < x1) & (xyz[:, 1] >= y0) & (xyz[:, 1] < y1)
              & (xyz[:, 2] >= z0) & (xyz[:, 2] < z1))
    p, c = xyz[inside], rgb[inside].astype(np.float64)
    n = len(p)
    if n < 4:
        return [None] * 30
    d = p - p.mean(axis=0)
    l3, l2, l1 = np.linalg.eigvalsh(d.T @ d)
    s = l1 + l2 + l3
    sq = (d * d).sum(axis=1)
    f6 = math.sqrt(sq.sum() / (n - 1))
    # Plane by SVD: the normal is the last right singular vector of the centred points.
    normal = np.linalg.svd(d)[2][-1]
    f = [n, n / len(xyz), 3 * l3 / s, 2 * (l2 - l3) / s, (l1 - l2) / s, f6,
         (sq * sq).sum() / f6,
         np.linalg.norm(p - np.median(p, axis=0), axis=1).mean(),
         ((d @ normal) ** 2).mean()]
    f += list(p.max(axis=0) - p.min(axis=0))
    hsv = np.array([colorsys.rgb_to_hsv(*(v / 255.0)) for v in c]) * [360.0, 1.0, 1.0]
    y = 0.299 * c[:, 0] + 0.587 * c[:, 1] + 0.114 * c[:, 2]
    ycc = np.stack([y, 128 + (c[:, 2] - y) / 1.772, 128 + (c[:, 0] - y) / 1.402], axis=1)
    for values in (c, hsv, ycc):
        f += list(values.mean(axis=0)) + list(values.std(axis=0, ddof=1))
    return [float(v) for v in f]


GRID = 2.0 ** -20


def tolerance(i, want):
    """Of feature i (0-based) whose numpy value is `want`."""
    if 2 <= i <= 4:
        return 2e-5  # shape ratios
    if i in (5, 7, 9, 10, 11):
        return 2 * GRID  # lengths in metres
    if i == 6:
        return 1e-4 * abs(want)
    if i == 8:
        return 1e-7 + 1e-4 * abs(want)
    if i in (18, 21):
        return 0.5 / 4096  # degrees
    if i in (19, 22):
        return GRID / 2
    return 1e-9 * max(1, abs(want))


def main():
    data = np.loadtxt(sys.argv[1], ndmin=2)
    xyz = data[:, :3].astype(np.float32).astype(np.float64)
    with open(sys.argv[2]) as f:
        result = json.load(f)
    want = features(xyz, data[:, 3:6], result["voxel"])
    got = result["features"]
    if len(got) != 30 or result["points"] != len(xyz):
        print("wrong shape or point count", file=sys.stderr)
        return 1
    for i, (g, w) in enumerate(zip(got, want)):
        if (g is None) != (w is None) or (w is not None and abs(g - w) > tolerance(i, w)):
            print(f"f{i + 1}: tessera {g}, numpy {w}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
