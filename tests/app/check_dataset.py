#!/usr/bin/python3
"""Checks a Tessera dataset file against its project, as an outside reader would: h5py and
sqlite3 only, no Tessera code. usage: check_dataset.py DATASET.h5 PROJECT.db SKIPPED_EMPTY

Checks the sample count against the project's detections, the offsets against the clouds, every
label against the majority of the project's votes (docs/design.md's rule: at least 2 yes/no votes,
1 yes, 0 no, -1 too few, -2 tie; adjudications and reference labels override; random_label is
the seeded coin), and that the
crops are centred on the person's axis with the feet at z = 0.
"""
import sqlite3
import sys

import h5py
import numpy as np


def fail(message):
    print("check_dataset: " + message, file=sys.stderr)
    sys.exit(1)


def majority(yes, no, min_votes=2):
    if yes + no < min_votes:
        return -1
    if yes == no:
        return -2
    return 1 if yes > no else 0


M64 = (1 << 64) - 1


def control_coin(person, seed=0):
    """random_label, docs/design.md's control: FNV-1a of the code, then SplitMix64's finaliser."""
    h = 0xCBF29CE484222325
    for c in person.encode():
        h = ((h ^ c) * 0x100000001B3) & M64
    z = h ^ ((seed + 0x9E3779B97F4A7C15) & M64)
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return (z ^ (z >> 31)) & 1


def project_labels(db, attribute):
    labels = {}
    for code, yes, no in db.execute(
        """SELECT p.code,
                  SUM(v.value = 'yes'), SUM(v.value = 'no')
           FROM persons p
           LEFT JOIN votes v ON v.person_id = p.id
             AND v.attribute_id = (SELECT id FROM attributes WHERE name = ?)
           GROUP BY p.id""",
        (attribute,),
    ):
        labels[code] = control_coin(code) if attribute == "random_label" else majority(yes or 0, no or 0)
    for table in ("reference_labels", "adjudications"):  # an adjudication wins over a reference
        for code, value in db.execute(
            f"""SELECT p.code, t.value FROM {table} t JOIN persons p ON p.id = t.person_id
                WHERE t.attribute_id = (SELECT id FROM attributes WHERE name = ?)""",
            (attribute,),
        ):
            labels[code] = value
    return labels


def main():
    path, project, skipped_empty = sys.argv[1], sys.argv[2], int(sys.argv[3])
    db = sqlite3.connect(f"file:{project}?mode=ro", uri=True)
    with h5py.File(path, "r") as f:
        m = f["samples/person"].shape[0]
        detections = db.execute(
            "SELECT COUNT(*) FROM detections WHERE person_id IS NOT NULL "
            "AND source = 'ground_truth'"
        ).fetchone()[0]
        if m + skipped_empty != detections:
            fail(f"{m} samples + {skipped_empty} empty != {detections} detections")

        offsets = f["clouds/offsets"][:]
        if offsets.dtype != np.uint64 or offsets.shape != (m + 1,) or offsets[0] != 0:
            fail(f"offsets {offsets.dtype} {offsets.shape}")
        if np.any(np.diff(offsets.astype(np.int64)) < 0):
            fail("offsets decrease")
        if offsets[-1] != f["clouds/xyz"].shape[0] or offsets[-1] != f["clouds/rgb"].shape[0]:
            fail("the last offset is not the number of points")
        if not np.array_equal(np.diff(offsets), f["samples/point_count"][:]):
            fail("point_count differs from the offsets")

        persons = [p.decode() for p in f["samples/person"][:]]
        for attribute in [a.decode() for a in f.attrs["attributes"]]:
            expected = project_labels(db, attribute)
            got = f["labels/" + attribute][:]
            for i, code in enumerate(persons):
                if got[i] != expected[code]:
                    fail(f"{attribute} of sample {i} ({code}) is {got[i]}, votes say {expected[code]}")

        xyz = f["clouds/xyz"]
        visible = f["samples/visible_fraction"][:]
        whole = 0
        for i in range(0, m, 5):
            p = xyz[offsets[i] : offsets[i + 1]]
            if len(p) == 0:
                fail(f"sample {i} has no points")
            mx, my = np.median(p[:, 0]), np.median(p[:, 1])
            # centred before the turn about z, which moves the medians a little
            if abs(mx) > 0.05 or abs(my) > 0.05:
                fail(f"sample {i} is centred at {mx:.3f}, {my:.3f}")
            if p[:, 2].min() < 0:
                fail(f"sample {i} has points below the floor")
            if visible[i] > 0.98:
                whole += 1
                if p[:, 2].min() > 0.08:
                    fail(f"sample {i}: the lowest point is at {p[:, 2].min():.3f} m, not the feet")
        if whole == 0:
            fail("no sample shows a whole body")
        crops = f["crops/rgb"]
        if crops.shape != (m, 128, 64, 3) or crops.dtype != np.uint8:
            fail(f"crops/rgb {crops.shape} {crops.dtype}")
        if f["crops/depth"].dtype != np.uint16 or f["crops/mask"].shape != (m, 128, 64):
            fail("crops/depth or crops/mask")
    print(f"check_dataset: {m} samples, {offsets[-1]} points, labels match the votes")


if __name__ == "__main__":
    main()
