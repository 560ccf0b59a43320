"""The time series of a run, written once and atomically as HDF5.
"""
import json
import os

import h5py
import numpy as np


class Record:
    """Time series of a run, kept in memory and written once, atomically, as HDF5."""

    def __init__(self, columns):
        self.columns = list(columns)
        self.rows = []

    def add(self, **values):
        self.rows.append([float(values[c]) for c in self.columns])

    def last(self, column):
        return self.rows[-1][self.columns.index(column)] if self.rows else float("nan")

    def column(self, column):
        j = self.columns.index(column)
        return np.array([r[j] for r in self.rows])

    def write(self, path, attrs, extra_datasets=None):
        """Write to `path + '.tmp'` then rename: a killed run never leaves a finished-looking file."""
        tmp = path + ".tmp"
        data = np.array(self.rows, dtype=float).reshape(-1, len(self.columns))
        with h5py.File(tmp, "w") as f:
            series = f.create_group("series")
            for j, c in enumerate(self.columns):
                series.create_dataset(c, data=data[:, j])
            for name, value in (extra_datasets or {}).items():
                f.create_dataset(name, data=np.asarray(value))
            for k, v in attrs.items():
                f.attrs[k] = v if isinstance(v, (int, float, str, np.number)) else json.dumps(v)
        os.replace(tmp, path)
