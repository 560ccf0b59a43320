"""Reading the HDF5 records the YADE scenes write (one file per run).

A record has a group `series` (one 1-D dataset per recorded quantity, same length) and attributes:
`params` (JSON of every run parameter), `status` ('ok' or 'unstable'), `stop_reason`, `dt`,
`dt_bound_eq21`, `dt_bound_pwave`, `dt_fraction`, `yade_version`, `threads`, `wall_seconds`, ...
"""
import json
from dataclasses import dataclass, field

import h5py
import numpy as np
import pandas as pd


@dataclass
class Record:
    path: str
    series: pd.DataFrame
    attrs: dict = field(default_factory=dict)
    datasets: dict = field(default_factory=dict)

    @property
    def params(self):
        return self.attrs.get("params", {})

    @property
    def stable(self):
        return self.attrs.get("status") == "ok"


def _decode(value):
    if isinstance(value, bytes):
        value = value.decode()
    if isinstance(value, str) and value[:1] in "[{":
        try:
            return json.loads(value)
        except ValueError:
            return value
    if isinstance(value, np.generic):
        return value.item()
    return value


def read_record(path):
    """Load one record: series as a DataFrame, attributes decoded, other datasets as arrays."""
    with h5py.File(path, "r") as f:
        series = pd.DataFrame({k: f["series"][k][()] for k in f["series"]})
        attrs = {k: _decode(v) for k, v in f.attrs.items()}
        datasets = {k: f[k][()] for k in f if k != "series" and isinstance(f[k], h5py.Dataset)}
    return Record(path=path, series=series, attrs=attrs, datasets=datasets)


def read_attrs(path):
    """A record's attributes alone, decoded (no series: what the provenance check of a table script reads)."""
    with h5py.File(path, "r") as f:
        return {k: _decode(v) for k, v in f.attrs.items()}


ESYS_PARTICLE = "esys-particle"  # engine_model of a record ESyS-Particle itself made (esys_scripts/)


def engine_model(record_or_attrs, params=None):
    """Which model made a record: 'esys-particle' (ESyS-Particle itself), or the YADE run's `engine_model`
    ('esys': ESyS's model in YADE; 'yade': YADE's own conventions, also every record made before the key existed)."""
    if isinstance(record_or_attrs, dict):  # attributes alone (read_attrs)
        attrs, params = record_or_attrs, record_or_attrs.get("params", {}) if params is None else params
    else:
        attrs = record_or_attrs.attrs if params is None else record_or_attrs
        params = record_or_attrs.params if params is None else params
    if attrs.get("engine") == ESYS_PARTICLE:
        return ESYS_PARTICLE
    return params.get("engine_model", "yade")


def breaking_rule(params):
    """The rule that broke a YADE run's bonds: ESyS's with engine_model esys, else the run's `criterion`."""
    return "esys" if params.get("engine_model") == "esys" else params.get("criterion", "yade")
