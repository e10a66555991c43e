#!/usr/bin/python3
"""Reads a Tessera dataset file with h5py alone (schemas/dataset_file.md) and checks it against the
expectations dataset_file_test.cc wrote. Usage: read_dataset.py FILE.h5 EXPECT.json
Exit status 0 when everything matches; the first mismatch is printed otherwise."""

import json
import math
import sys

import h5py
import numpy as np


def check(condition, what):
    if not condition:
        print("read_dataset.py: mismatch: " + what, file=sys.stderr)
        sys.exit(1)


def text(value):
    """A fixed-length string attribute or cell as str (h5py returns bytes for fixed-length)."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8")
    return str(value)


def main():
    path, expect_path = sys.argv[1], sys.argv[2]
    with open(expect_path) as f:
        expect = json.load(f)
    m = expect["samples"]
    n = expect["points"]
    attributes = expect["attributes"]

    with h5py.File(path, "r") as h5:
        root = h5.attrs
        check(int(root["schema_version"]) == 1, "schema_version")
        for name in ("tool_version", "source_project", "export_options"):
            check(name in root, "root attribute " + name)
        json.loads(text(root["export_options"]))
        check([text(a) for a in root["attributes"]] == attributes, "attributes")

        clouds = h5["clouds"]
        xyz, rgb, offsets = clouds["xyz"], clouds["rgb"], clouds["offsets"]
        check(xyz.shape == (n, 3) and xyz.dtype == np.float32, "clouds/xyz %s %s" % (xyz.shape, xyz.dtype))
        check(rgb.shape == (n, 3) and rgb.dtype == np.uint8, "clouds/rgb")
        check(offsets.shape == (m + 1,) and offsets.dtype == np.uint64, "clouds/offsets")
        check(xyz.compression == "gzip" and xyz.shuffle, "clouds/xyz filters")
        check(xyz.maxshape == (None, 3), "clouds/xyz extendible")
        off = offsets[:]
        check(off[0] == 0 and off[-1] == n, "offsets ends")
        for i in range(m):
            cloud = xyz[off[i]:off[i + 1]]  # sample i's points
            check(cloud.shape == (expect["point_counts"][i], 3), "cloud %d size" % i)
            want = np.array(expect["clouds"][i], dtype=np.float32).reshape(-1, 3)
            check(np.array_equal(cloud, want), "cloud %d values" % i)

        samples = h5["samples"]
        dtypes = {
            "recording_id": np.int64, "sequence": np.int32, "frame": np.int64,
            "detection_id": np.int64, "timestamp": np.float64, "distance": np.float64,
            "bearing_deg": np.float64, "orientation_deg": np.float64,
            "visible_fraction": np.float64, "from_mask": np.uint8, "point_count": np.uint32,
            "person_index": np.int32,
        }
        for name, dtype in dtypes.items():
            check(samples[name].shape == (m,) and samples[name].dtype == dtype, "samples/" + name)
        for name in ("person", "recording", "sequence_kind", "source", "subject"):
            d = samples[name]
            check(d.shape == (m,) and d.dtype.kind == "S", "samples/%s is a fixed string" % name)
        check(samples["box"].shape == (m, 4) and samples["box"].dtype == np.int32, "samples/box")
        check(list(samples["frame"][:]) == expect["frames"], "frames")
        check([text(s) for s in samples["source"][:]] == expect["sources"], "sources")
        check(list(samples["point_count"][:]) == expect["point_counts"], "point_count")
        check(np.array_equal(np.diff(off), samples["point_count"][:]), "point_count vs offsets")
        check(math.isnan(samples["distance"][0]), "unknown distance is NaN")
        codes = [text(c) for c in h5["persons"]["code"][:]]
        check(codes == expect["persons"], "persons/code")
        person_index = samples["person_index"][:]
        sample_persons = [text(p) for p in samples["person"][:]]
        check([codes[k] for k in person_index] == sample_persons, "person_index")
        counts = h5["persons"]["sample_count"][:]
        check(int(counts.sum()) == m and counts.dtype == np.int64, "persons/sample_count")

        for a in attributes:
            labels = h5["labels"][a]
            check(labels.dtype == np.int8 and list(labels[:]) == expect["labels"][a], "labels/" + a)
            check(h5["votes"][a].shape == (m, 3) and h5["votes"][a].dtype == np.uint16, "votes/" + a)
            p = len(codes)
            check(h5["persons/labels"][a].shape == (p,), "persons/labels/" + a)
            check(h5["persons/votes"][a].shape == (p, 3), "persons/votes/" + a)
            check(h5["persons/basis"][a].dtype == np.int8, "persons/basis/" + a)
            check(h5["persons/truth"][a].dtype == np.int8, "persons/truth/" + a)
            g = h5["agreement"][a]
            for name in ("fleiss_kappa", "fleiss_persons", "krippendorff_alpha", "alpha_votes"):
                check(name in g.attrs, "agreement/%s@%s" % (a, name))
            k = g["cohen_kappa"].shape[0]
            check(g["cohen_pairs"].shape == (k, 2), "agreement/%s/cohen_pairs" % a)
            check(g["cohen_persons"].shape == (k,), "agreement/%s/cohen_persons" % a)
        g = h5["agreement"][attributes[0]]
        check(float(g.attrs["fleiss_kappa"]) == 0.625, "fleiss_kappa")
        check(math.isnan(g["cohen_kappa"][1]), "undefined kappa is NaN")
        check(math.isnan(float(h5["agreement"][attributes[1]].attrs["fleiss_kappa"])), "NaN kappa")
        check([text(s) for s in g["annotators"][:]] == ["alice", "bob", "carol"], "annotators")

        crops = h5["crops"]
        check(crops["rgb"].shape == (m, 128, 64, 3) and crops["rgb"].dtype == np.uint8, "crops/rgb")
        check(crops["depth"].shape == (m, 128, 64) and crops["depth"].dtype == np.uint16, "crops/depth")
        check(crops["mask"].shape == (m, 128, 64) and crops["mask"].dtype == np.uint8, "crops/mask")
        check(int(crops["depth"][0, 0, 0]) == expect["crop_depth_0_0_0"], "crops/depth[0]")
        check(int(crops["depth"][m - 1, 5, 7]) == expect["crop_depth_26_5_7"], "crops/depth[-1]")
        check(not crops["rgb"][3].any(), "a sample without crops has zeros")
    return 0


if __name__ == "__main__":
    sys.exit(main())
