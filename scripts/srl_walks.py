#!/usr/bin/python3
"""How the SRL subjects walked in sequences 2 and 3, from the authors' per-frame test results
(docs/accuracy.md, The walking pattern of sequence 2).

usage: scripts/srl_walks.py [RESULTS.csv]

RESULTS.csv is the CSV that ships as `jacket.yaml` beside the published models
(../shared/realdata/srl/models/jacket-not-a-model.yaml by default): one row per test frame and
run, with the frame's identifier person_<n>_<sequence>_<frame> (frames at 15 Hz), the tracker's
position (x along the sensor's axis, y to its left) and velocity. Each distinct frame counts once.
Prints the recordings' lengths and distances of sequences 1 and 4; for sequences 2 and 3 their
lengths and, per distance band, the share of frames, their median speed and the share slower
than 0.3 m/s, and the median speed by 0.25 m beyond 3 m; then sequence 2's path: at each turn,
over the persons, the median position and its interquartile range (the turn's frame per person:
the extreme named, within the stretch of the recording given as shares of its length); how the
tracker's orientations of sequences 2-4 are spread; for sensors placed behind the positions'
origin along x, the share of the frames of sequences 2-4 outside a Kinect v2's view or nearer than
it measures, and the nearest placement where both are below 1% (docs/accuracy.md, The origin of
the authors' positions); last, from that sensor, how sequence 4's close-ups go (their legs).
"""
import csv
import math
import os
import statistics
import sys
from collections import defaultdict

KINECT2_HALF_FOV = 35.3  # degrees: 70.6 horizontally
KINECT2_NEAREST = 0.5  # m
BANDS = [(0.0, 0.8), (0.8, 1.2), (1.2, 1.6), (1.6, 3.5), (3.5, math.inf)]
# name, stretch of the recording, what is extreme at the turn (smallest key wins)
TURNS = [
    ("start", (0.0, 0.0), None),
    ("straight away", (0.08, 0.25), lambda x, y: -x),
    ("back, on the left", (0.25, 0.36), lambda x, y: -y),
    ("nearest", (0.28, 0.45), lambda x, y: math.hypot(x, y)),
    ("near right", (0.33, 0.47), lambda x, y: y),
    ("far left", (0.40, 0.62), lambda x, y: -y),
    ("along the back", (0.55, 0.72), lambda x, y: abs(y)),
    ("far right", (0.60, 0.80), lambda x, y: y),
    ("middle left", (0.78, 0.93), lambda x, y: -y),
    ("across the middle", (0.88, 0.99), lambda x, y: abs(y)),
    ("middle right, the end", (0.90, 1.0), lambda x, y: y),
]


def read_frames(path):
    """{(person, sequence): {frame: (x, y, speed)}}, and the tracker's orientation in degrees
    (0 facing the sensor) per (person, sequence) and frame."""
    frames, orientations = defaultdict(dict), defaultdict(dict)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            _, person, sequence, frame = row["identifier"].split("_")
            key = (person, int(sequence))
            frames[key][int(frame)] = (
                float(row["position_x"]), float(row["position_y"]),
                math.hypot(float(row["velocity_x"]), float(row["velocity_y"])))
            orientations[key][int(frame)] = float(row["orientation"])
    if not frames:
        raise ValueError("no test frame")
    return frames, orientations


def print_orientations(frames, orientations, sequence):
    """The tracker's orientation follows the motion and is 0 where the person is nearly still."""
    pairs = [(orientations[key][f], speed) for key, walk in frames.items() if key[1] == sequence
             for f, (_, _, speed) in walk.items()]
    still = [v for o, v in pairs if o == 0.0]
    turned = [abs((o + 180.0) % 360.0 - 180.0) for o, _ in pairs if o != 0.0]
    print(f"sequence {sequence} orientations: {100 * len(still) / len(pairs):.0f}% 0 (median"
          f" {statistics.median(still):.2f} m/s); of the others"
          f" {100 * sum(a <= 45 for a in turned) / len(turned):.0f}% within 45 degrees of facing"
          f" the sensor, {100 * sum(a >= 135 for a in turned) / len(turned):.0f}% facing away")


def quartiles(values):
    q = statistics.quantiles(values, n=4)
    return q[1], q[0], q[2]


def print_lengths(walks, sequence, unit=""):
    m, lo, hi = quartiles([max(w) for w in walks])
    print(f"sequence {sequence}: {len(walks)} recordings, last frame median {m:.0f}"
          f" (quartiles {lo:.0f}-{hi:.0f}){unit}")


def print_distances(walks, sequence):
    distances = sorted(math.hypot(x, y) for w in walks for x, y, _ in w.values())
    cuts = [distances[int(q * (len(distances) - 1))] for q in (0.1, 0.25, 0.5, 0.75, 0.9)]
    print(f"sequence {sequence} distances (m), 10th/25th/50th/75th/90th percentile: "
          + " / ".join(f"{d:.2f}" for d in cuts))


def print_bands(walks, sequence):
    print_lengths(walks, sequence, " at 15 Hz")
    frames = [f for w in walks for f in w.values()]
    for lo, hi in BANDS:
        speeds = [v for x, y, v in frames if lo <= math.hypot(x, y) < hi]
        slow = sum(v < 0.3 for v in speeds)
        print(f"  {lo:.1f}-{hi:.1f} m: {100 * len(speeds) / len(frames):4.1f}% of frames, median"
              f" {statistics.median(speeds):.2f} m/s, {100 * slow / len(speeds):.0f}% slower than 0.3")
    first = [v for w in walks for f, (_, _, v) in w.items() if f <= 9]
    near_start = sum(math.hypot(x, y) < 0.8 for w in walks for f, (x, y, _) in w.items()
                     if f < 0.15 * max(w))
    print(f"  first 9 frames: {100 * sum(v < 0.3 for v in first) / len(first):.0f}% slower than"
          f" 0.3 m/s; nearer than 0.8 m in the first 15% of the recording:"
          f" {100 * near_start / len(frames):.1f}% of all frames")
    far = []
    for lo in (3.0, 3.25, 3.5, 3.75):
        speeds = [v for x, y, v in frames if lo <= math.hypot(x, y) < lo + 0.25]
        far.append(f"{lo:.2f}-{lo + 0.25:.2f} m {statistics.median(speeds):.2f}")
    print("  median speed (m/s) beyond 3 m: " + ", ".join(far))


def print_path(walks):
    print("sequence 2's path: turn, median x, y in m (interquartile ranges)")
    for name, (a, b), key in TURNS:
        xs, ys = [], []
        for w in walks:
            last = max(w)
            if key is None:
                first = min(w)
                candidates = [w[first]] if first <= 5 else []
            else:
                candidates = [w[f] for f in w if a <= f / last <= b]
            if candidates:
                x, y, _ = candidates[0] if key is None else min(
                    candidates, key=lambda p: key(p[0], p[1]))
                xs.append(x)
                ys.append(y)
        (mx, x0, x1), (my, y0, y1) = quartiles(xs), quartiles(ys)
        print(f"  {name:22} {mx:.2f} ({x0:.2f}-{x1:.2f}), {my:+.2f} ({y0:+.2f}..{y1:+.2f});"
              f" {len(xs)} persons")


def outside_share(frames, offset):
    """Of the frames of sequences 2-4 with the sensor `offset` metres behind the origin, the
    shares outside the view and nearer than the sensor measures."""
    points = [(x + offset, y) for (_, s), w in frames.items() if s > 1 for x, y, _ in w.values()]
    out = sum(abs(math.degrees(math.atan2(y, x))) > KINECT2_HALF_FOV for x, y in points)
    near = sum(math.hypot(x, y) < KINECT2_NEAREST for x, y in points)
    return out / len(points), near / len(points)


def print_origin(frames):
    for i in range(7):
        out, near = outside_share(frames, 0.1 * i)
        print(f"sensor {0.1 * i:.1f} m behind the origin: {100 * out:4.1f}% of the frames of"
              f" sequences 2-4 outside its view, {100 * near:4.1f}% nearer than"
              f" {KINECT2_NEAREST} m")
    offset = next((0.025 * i for i in range(40) if max(outside_share(frames, 0.025 * i)) < 0.01),
                  None)
    if offset is None:
        print("both below 1% nowhere within 1 m behind the origin")
    else:
        print(f"both below 1% from {offset:.3f} m behind the origin")
    return offset


def print_close_up_legs(frames, offset):
    """Per sequence-4 recording seen from its start, at 15 Hz: the first frame nearer than 1.0 m
    to the sensor, the last such before stepping out beyond 1.3 m, the farthest frame before
    coming back nearer than 1.0 m, and that frame; medians over the recordings."""
    starts, legs = [], []
    for (_, s), w in frames.items():
        if s != 4 or min(w) > 10:
            continue
        d = {f: math.hypot(x + offset, y) for f, (x, y, _) in w.items()}
        order = sorted(d)
        starts.append(d[order[0]])
        arrive = next((f for f in order if d[f] < 1.0), None)
        leave = next((f for f in order if arrive is not None and f > arrive and d[f] > 1.3), None)
        back = next((f for f in order if leave is not None and f > leave and d[f] < 1.0), None)
        if back is None or len(w) < 60:
            continue
        last_near = max(f for f in order if f < leave and d[f] < 1.0)
        farthest = max((f for f in order if leave <= f <= back), key=lambda f: d[f])
        legs.append((arrive, last_near, farthest, back, d[farthest]))
    if len(starts) < 2 or not legs:
        print("sequence 4 from the sensor: too few recordings seen from their start")
        return
    m, lo, hi = quartiles(starts)
    print(f"sequence 4 from the sensor: {len(starts)} recordings seen from their start at"
          f" {m:.2f} m (quartiles {lo:.2f}-{hi:.2f})")
    columns = [statistics.median(leg[i] for leg in legs) for i in range(5)]
    print(f"  {len(legs)} recordings seen stepping out and back: median frame of arriving nearer"
          f" than 1.0 m {columns[0]:.0f}, leaving {columns[1]:.0f}, farthest {columns[2]:.0f} at"
          f" {columns[4]:.2f} m, back {columns[3]:.0f}")


def main():
    default = os.path.join(os.path.dirname(__file__), "..", "..", "shared", "realdata", "srl",
                           "models", "jacket-not-a-model.yaml")
    path = sys.argv[1] if len(sys.argv) > 1 else default
    try:
        frames, orientations = read_frames(path)
    except (OSError, KeyError, ValueError, AttributeError) as e:
        sys.exit(f"{path}: not the authors' per-frame results ({e})")
    def walks_of(sequence):
        return [w for (_, s), w in frames.items() if s == sequence]

    for sequence in (1, 4):
        if len(walks_of(sequence)) >= 2:
            print_lengths(walks_of(sequence), sequence)
            print_distances(walks_of(sequence), sequence)
    for sequence in (2, 3):
        walks = walks_of(sequence)
        if len(walks) < 2:
            sys.exit(f"{path}: fewer than two recordings of sequence {sequence}")
        print_bands(walks, sequence)
        if sequence == 2:
            print_path(walks)
    for sequence in (2, 3, 4):
        if len(walks_of(sequence)) >= 2:
            print_orientations(frames, orientations, sequence)
    offset = print_origin(frames)
    if offset is not None and len(walks_of(4)) >= 2:
        print_close_up_legs(frames, offset)


if __name__ == "__main__":
    main()
