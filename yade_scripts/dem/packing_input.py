"""Packings as written by packing/make_packing.py and packing/gengeo_packing.py (HDF5).
"""
import json

import h5py
import numpy as np


def load_packing(path):
    """Return (centres (N,3), radii (N,), attrs dict) of a packing file."""
    with h5py.File(path, "r") as f:
        centres = f["centres"][()]
        radii = f["radii"][()]
        attrs = {k: _attr(v) for k, v in f.attrs.items()}
    return centres, radii, attrs


def _attr(v):
    if isinstance(v, bytes):
        v = v.decode()
    if isinstance(v, str) and v[:1] in "[{":
        try:
            return json.loads(v)
        except ValueError:
            return v
    if isinstance(v, np.generic):
        return v.item()
    return v
