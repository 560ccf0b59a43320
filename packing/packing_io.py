"""What both packers share: the container's volume, the geometry attributes and the HDF5 writer.

The project's packing file (read by yade_scripts/dem.load_packing and analysis/packings_table.py):
datasets `centres` (N, 3) float64 m, `radii` (N,) float64 m and, for GenGeo packings, `bonds` (M, 2)
int32 (0-based row indices into centres/radii); attributes as written by the packer. Runs on Debian's
system Python (YADE's and GenGeo's): numpy and h5py only.
"""
import json
import math
import os

import h5py
import numpy as np

RADIUS_QUANTILES = (0.1, 0.5, 0.9)


def container_volume(shape, dims):
    """Volume of the container (m^3); for a slab the area lx * ly (one layer of spheres)."""
    if shape == "cylinder":
        radius, height = dims
        return math.pi * radius ** 2 * height
    lx, ly, lz = dims
    return lx * ly if shape == "slab" else lx * ly * lz


def geometry_attrs(shape, dims, radii):
    """Count, radius statistics and solid fraction (area fraction for a slab) of a packing."""
    volume = container_volume(shape, dims)
    filled = np.sum(math.pi * radii ** 2) if shape == "slab" else np.sum(4.0 / 3.0 * math.pi * radii ** 3)
    attrs = {"particles": len(radii), "rmin": float(radii.min()), "rmax": float(radii.max()),
             "rmean": float(radii.mean()), "solid_fraction": float(filled / volume)}
    for q in RADIUS_QUANTILES:
        attrs[f"radius_q{round(100 * q):02d}"] = float(np.quantile(radii, q))
    return attrs


def write_packing(path, centres, radii, attrs, bonds=None):
    """Write the packing atomically (temporary file, then rename); lists and dicts go in as JSON."""
    tmp = path + ".tmp"
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with h5py.File(tmp, "w") as f:
        f.create_dataset("centres", data=np.asarray(centres, dtype=float))
        f.create_dataset("radii", data=np.asarray(radii, dtype=float))
        if bonds is not None:
            f.create_dataset("bonds", data=np.asarray(bonds, dtype=np.int32).reshape(-1, 2))
        for k, v in attrs.items():
            f.attrs[k] = json.dumps(v) if isinstance(v, (list, tuple, dict)) else v
    os.replace(tmp, path)
