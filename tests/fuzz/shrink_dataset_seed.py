"""Makes a fuzz seed for the dataset target (tests/fuzz/dataset_fuzz.cc) from an exported dataset:
each cloud cut to its first N points and the crops zeroed, everything else copied object by object
(h5py's copy keeps attributes, types, chunks and filters), so that the seed stays near the HDF5
metadata's own size (~90 kB) and libFuzzer's mutations land mostly where the reader parses.

The seeds in tests/fuzz/corpus/dataset/ came from the tiny project (sample_data/tiny.json, as the
CTest fixture tiny_project_fixture builds it):
    tessera export --project P --recording 5 --frame-step 6 --attribute gender one.h5
    tessera export --project P --recording 1 --frame-step 5 --attribute jacket,long_hair home.h5
    /usr/bin/python3 tests/fuzz/shrink_dataset_seed.py one.h5 one_sample.h5 24
Usage: shrink_dataset_seed.py IN.h5 OUT.h5 POINTS
"""
import os
import sys

import h5py
import numpy as np


def copy_attributes(src, dst):
    for key in src.attrs:
        dst.attrs.create(key, src.attrs[key], dtype=src.attrs.get_id(key).dtype)


def copy_all(src, dst):
    copy_attributes(src, dst)
    for name in src:
        src.copy(src[name], dst, name=name)


def shrink(src_path, dst_path, points):
    with h5py.File(src_path, "r") as f, h5py.File(dst_path, "w", libver="earliest") as g:
        copy_attributes(f, g)
        for name in f:
            if name != "clouds":
                f.copy(f[name], g, name=name)
        offsets = f["clouds/offsets"][...]
        counts = np.minimum(np.diff(offsets), points)
        clouds = g.create_group("clouds")
        copy_attributes(f["clouds"], clouds)
        for column in ("xyz", "rgb"):
            s = f["clouds/" + column]
            data = np.concatenate([s[offsets[i]:offsets[i] + counts[i]] for i in range(len(counts))])
            d = clouds.create_dataset(column, data=data, chunks=(1024, 3), maxshape=(None, 3),
                                      compression="gzip", shuffle=s.shuffle)
            copy_attributes(s, d)
        new_offsets = np.concatenate([[0], np.cumsum(counts)]).astype(offsets.dtype)
        clouds.create_dataset("offsets", data=new_offsets, chunks=f["clouds/offsets"].chunks,
                              maxshape=(None,), compression="gzip")
        for column in ("rgb", "depth", "mask"):
            g["crops/" + column][...] = 0  # what a crop shows does not matter to the reader
        old = f["samples/point_count"]
        del g["samples/point_count"]
        g["samples"].create_dataset("point_count", data=counts.astype(old.dtype), chunks=old.chunks,
                                    maxshape=(None,), compression="gzip")
    # A second copy writes the zeroed crops afresh, so the file holds only what is in it.
    tmp = dst_path + ".tmp"
    os.replace(dst_path, tmp)
    with h5py.File(tmp, "r") as f, h5py.File(dst_path, "w", libver="earliest") as g:
        copy_all(f, g)
    os.remove(tmp)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__.strip().splitlines()[-1])
    shrink(sys.argv[1], sys.argv[2], int(sys.argv[3]))
