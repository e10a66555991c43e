"""What the scripts reading a `tessera export` dataset share: a refusal of one line, the file
opened with its required datasets checked, and luma as the Y'CbCr features compute it."""

import os
import sys

import h5py


def fail(message):
    """One line naming the script, exit 1."""
    print(f"{os.path.basename(sys.argv[0])}: {message}", file=sys.stderr)
    sys.exit(1)


def open_dataset(path, required, what="a Tessera dataset"):
    """The file, opened for reading; or a refusal when it is absent, not HDF5, or lacks one of
    the `required` datasets."""
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"{path}: not an HDF5 file ({e})")
    for name in required:
        if name not in f:
            f.close()
            fail(f"{path}: not {what} (no /{name})")
    return f


def luma(rgb):
    """Y' (0-255) of an N x 3 array of R, G, B."""
    return 0.299 * rgb[:, 0] + 0.587 * rgb[:, 1] + 0.114 * rgb[:, 2]
