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


def packer_bond_pairs(path, body_ids):
    """Body-id pairs of the packer's own bond list (GenGeo's generateBonds), or None where the packing
    has none (the grown packer's: bonds then come from the detection range).

    The file's `bonds` dataset holds (M, 2) row indices into its centres and radii; `body_ids[k]` is
    the body the scene made of row k, or None where it left that particle out (a cut overhang): pairs
    with such a member are dropped.
    """
    with h5py.File(path, "r") as f:
        if "bonds" not in f:
            return None
        rows = f["bonds"][()].astype(int)
    return [(body_ids[a], body_ids[b]) for a, b in rows if body_ids[a] is not None and body_ids[b] is not None]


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
