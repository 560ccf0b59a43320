"""Uniaxial stretching (study Section 4.4): what is read from one record, the crack-type classifier
and the crack clusters. The tables and figures are in `analysis/stretching_tables.py`.

A stretching record (yade_scripts/stretching.py) has the series step, time, strain, stress,
Ek_linear, E_bonds, bonds_intact, bonds_broken (since the previous record), connected,
W_external, E_drag, and the datasets radii, positions_initial, positions_final, clamp (-1 bottom,
1 top, 0 free), bonds (pairs of particle ids), bond_break_time and bond_break_strain (-1 / NaN while
intact).

Crack types (the study's three, Section 4.4.3, read from the stress-strain curve and from when bonds
break; `classify`):
  I   multicracking dispersed in time, no single main breaking event;
  II  one dominating macro-crack with micro-cracks that make the elastic (rising) part noisy;
  III a single crack.
"""
import math

import numpy as np

from analysis.records import engine_model

# Thresholds of the classifier (also in config/config.yaml, stretching.classifier, which overrides them).
CLASSIFIER_DEFAULTS = {
    # Strain window that counts as "one event", as a fraction of the strain at which the plate split.
    "window": 0.05,
    # A main breaking event: within one window the stress falls by at least this fraction of its peak ...
    "main_drop": 0.5,
    # ... and at least this fraction of all broken bonds break. Type I when there is no main event.
    "burst": 0.3,
    # Type II (not III) when more than this fraction of all breaks happened before the peak stress ...
    "pre_peak": 0.2,
    # ... or when the rise to the peak is noisy: its summed stress decreases exceed this fraction of the peak.
    "noise": 0.15,
}


def classify(strain, stress, broken, split_strain=None, thresholds=None):
    """Crack type 'I', 'II' or 'III' (or 'none' without any broken bond) and the metrics behind it.

    strain, stress: the recorded curve; broken: bonds broken in each record interval;
    split_strain: strain at which no bond path linked the clamps any more (default: last strain).
    Metrics, each in [0, 1]:
      main_drop  largest fall of the stress within one window (window x split strain), over the peak;
      burst      largest share of all breaks that happened within one window;
      spread     strain between the 10 % and 90 % quantiles of the breaks, over the split strain;
      pre_peak   share of the breaks that happened before the peak stress;
      noise      sum of the stress decreases on the way up to the peak, over the peak.
    Rule: a main breaking event is a window with main_drop >= t.main_drop and burst >= t.burst;
    I without one (multicracking dispersed in time); else II if pre_peak > t.pre_peak or noise > t.noise
    (micro-cracks while loading: the elastic part is noisy); else III (a single crack).
    `spread` is reported, not used: micro-cracks before the main event widen it in type II as well.
    """
    t = dict(CLASSIFIER_DEFAULTS, **(thresholds or {}))
    strain = np.asarray(strain, dtype=float)
    stress = np.asarray(stress, dtype=float)
    broken = np.asarray(broken, dtype=float)
    total = broken.sum()
    metrics = {"main_drop": float("nan"), "burst": float("nan"), "spread": float("nan"),
               "pre_peak": float("nan"), "noise": float("nan"), "bonds_broken": float(total)}
    if total <= 0 or len(strain) < 3:
        return "none", metrics
    end = split_strain if split_strain is not None and np.isfinite(split_strain) and split_strain > 0 else strain[-1]
    width = t["window"] * end
    k_peak = int(np.argmax(stress))
    peak = stress[k_peak]
    cumulative = np.cumsum(broken)
    drops, bursts = [], []
    for k in range(len(strain)):
        inside = (strain >= strain[k]) & (strain <= strain[k] + width)
        drops.append(stress[k] - stress[inside].min())
        last = np.nonzero(inside)[0][-1]
        bursts.append(cumulative[last] - (cumulative[k - 1] if k > 0 else 0.0))
    q10 = strain[np.searchsorted(cumulative, 0.1 * total)]
    q90 = strain[min(len(strain) - 1, np.searchsorted(cumulative, 0.9 * total))]
    rise = stress[: k_peak + 1]
    metrics.update({
        "main_drop": float(max(drops) / peak) if peak > 0 else 0.0,
        "burst": float(max(bursts) / total),
        "spread": float((q90 - q10) / end),
        "pre_peak": float((cumulative[k_peak - 1] if k_peak > 0 else 0.0) / total),
        "noise": float(np.clip(-np.diff(rise), 0, None).sum() / peak) if peak > 0 else 0.0,
    })
    if metrics["main_drop"] < t["main_drop"] or metrics["burst"] < t["burst"]:
        return "I", metrics
    if metrics["pre_peak"] > t["pre_peak"] or metrics["noise"] > t["noise"]:
        return "II", metrics
    return "III", metrics


def _components(n, pairs):
    """Connected components (union-find) of n nodes joined by `pairs`; returns a label per node."""
    parent = np.arange(n)

    def find(i):
        root = i
        while parent[root] != root:
            root = parent[root]
        while parent[i] != root:
            parent[i], i = root, parent[i]
        return root

    for a, b in pairs:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    return np.array([find(i) for i in range(n)])


def crack_clusters(bonds, broken_mask):
    """Sizes (in broken bonds) of the crack clusters, largest first.

    A crack cluster is a connected set of broken bonds. The particles that lost a bond are the crack
    faces; two of them belong to the same cluster when a broken bond joined them or when an initial
    bond joined them (they were neighbours in the plate). So the broken bonds along one crack surface
    form one cluster even where neighbouring broken bonds share no particle, and an isolated
    micro-crack is a cluster of its own.
    """
    bonds = np.asarray(bonds, dtype=int).reshape(-1, 2)
    broken_mask = np.asarray(broken_mask, dtype=bool)
    broken = bonds[broken_mask]
    if len(broken) == 0:
        return []
    faces, index = np.unique(broken, return_inverse=True)
    local = {int(pid): k for k, pid in enumerate(faces)}
    links = [tuple(pair) for pair in index.reshape(-1, 2)]
    links += [(local[a], local[b]) for a, b in bonds.tolist() if a in local and b in local]
    labels = _components(len(faces), links)
    per_bond = labels[index.reshape(-1, 2)[:, 0]]
    _, counts = np.unique(per_bond, return_counts=True)
    return sorted(counts.tolist(), reverse=True)


def fragments(n, bonds, intact_mask):
    """Label of each particle's fragment: connected components of the intact-bond graph."""
    bonds = np.asarray(bonds, dtype=int).reshape(-1, 2)
    return _components(n, bonds[np.asarray(intact_mask, dtype=bool)])


def macro_young(strain, stress, fit=(0.3, 0.8)):
    """Macroscopic Young's modulus: least-squares slope of the rising curve between fit[0] and fit[1]
    of the peak stress (points before the peak only). Returns (E, r^2, strain range used)."""
    strain = np.asarray(strain, dtype=float)
    stress = np.asarray(stress, dtype=float)
    k_peak = int(np.argmax(stress))
    peak = stress[k_peak]
    rise_e, rise_s = strain[: k_peak + 1], stress[: k_peak + 1]
    # first crossing of fit[0] x peak, so that the ramp's early transient is not part of the fit
    start = int(np.argmax(rise_s >= fit[0] * peak))
    stop = int(np.argmax(rise_s >= fit[1] * peak))
    e, s = rise_e[start: stop + 1], rise_s[start: stop + 1]
    if len(e) < 3 or np.ptp(e) <= 0:
        return float("nan"), float("nan"), (float("nan"), float("nan"))
    slope, intercept = np.polyfit(e, s, 1)
    residual = s - (slope * e + intercept)
    r2 = 1.0 - residual.var() / s.var() if s.var() > 0 else float("nan")
    return float(slope), float(r2), (float(e[0]), float(e[-1]))


def summary(record, thresholds=None):
    """One row of the stretching tables from one record (analysis.records.Record)."""
    s = record.series
    a = record.attrs
    p = record.params
    split_strain = a.get("split_strain", float("nan"))
    k_peak = int(np.argmax(s.stress.values))
    k_ek = int(np.argmax(s.Ek_linear.values))
    k_ep = int(np.argmax(s.E_bonds.values))
    crack_type, metrics = classify(s.strain.values, s.stress.values, s.bonds_broken.values, split_strain, thresholds)
    broken_mask = np.asarray(record.datasets["bond_break_time"]) >= 0
    clusters = crack_clusters(record.datasets["bonds"], broken_mask)
    n = len(record.datasets["radii"])
    labels = fragments(n, record.datasets["bonds"], ~broken_mask)
    _, sizes = np.unique(labels, return_counts=True)
    row = {
        "engine_model": engine_model(a, p),
        "model": p["model"],
        "normalK": p["normalK"],
        "velocity_mm_s": 1e3 * p["velocity"],
        "status": a.get("status"),
        "stop_reason": a.get("stop_reason"),
        "strength_Pa": float(s.stress.values[k_peak]),
        "strain_at_peak": float(s.strain.values[k_peak]),
        "strain_at_ek_peak": float(s.strain.values[k_ek]),
        "strain_at_ep_peak": float(s.strain.values[k_ep]),
        "max_ek_J": float(s.Ek_linear.values[k_ek]),
        "max_ep_J": float(s.E_bonds.values[k_ep]),
        "split_strain": float(split_strain),
        "bonds_initial": int(a.get("bonds_initial", len(record.datasets["bonds"]))),
        "bonds_broken": int(broken_mask.sum()),
        "crack_type": crack_type,
        "crack_clusters": len(clusters),
        "crack_clusters_ge3": sum(1 for c in clusters if c >= 3),
        "largest_cluster_share": (clusters[0] / broken_mask.sum()) if clusters else float("nan"),
        "fragments_ge10": int((sizes >= 10).sum()),
        "particles": n,
        "dt": a.get("dt"),
        "steps": a.get("steps"),
        "cpu_seconds": a.get("cpu_seconds"),
        "wall_seconds": a.get("wall_seconds"),
        "wave_speed_bond": a.get("wave_speed_bond"),
    }
    row.update({f"m_{k}": v for k, v in metrics.items() if k != "bonds_broken"})
    return row


def power_law_slope(x, y):
    """Slope of log y against log x (least squares); NaN with fewer than two positive points."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = (x > 0) & (y > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def coefficient_of_variation(values):
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if len(values) < 2 or values.mean() == 0:
        return float("nan")
    return float(values.std(ddof=1) / abs(values.mean()))


def wave_speed(young, density, solid_fraction):
    """Bar-wave speed of the plate sqrt(E / (solid fraction x particle density))."""
    if not (young > 0):
        return float("nan")
    return math.sqrt(young / (solid_fraction * density))
