"""Receiver metrics of the calving records (one HDF5 file per scenario, written by yade_scripts/calving.py).

A record's `series` holds, at the fixed sampling interval, `time` (s after release; each acceleration
sample is the mean over the interval ending at that time) and per receiver `<medium>_<name>_a{x,y,z}`
(m/s2) and `<medium>_<name>_{x,y,z}` (m); attribute `receivers` lists their definitions.

Units and the study's frame: the study's scripts (Appendix B) work in mm, g and s. Coordinates are in
mm (radius 200-800 = 0.2-0.8 m), density 940e-6 g/mm3 = 940 kg/m3, youngsModulus 1e6 g/(mm s2) =
1e6 Pa, and gravity Vec3(0, -9.81, 0) in mm/s2: g/1000. Its contact times (36, 41, 55 s for 3, 5,
10 m) are free fall under 9.81 mm/s2 (24.7, 31.9, 45.2 s) plus about 10 s; under 9.81 m/s2 the fall
alone would take 0.8-1.4 s. A model under g = 9.81 m/s2 with the same geometry and density is
dynamically similar to the study's when E and the cohesion are 1000 x the study's values (same
E/(rho g L), C/(rho g L)); times then map by sqrt(1000) = 31.6 and accelerations by 1000.
`to_study_time` and `to_study_acceleration` apply that map, so our values can be set beside the
study's in its own units (s and mm/s2 of its g/1000 world).
"""
import math

import numpy as np

from analysis.records import engine_model

STUDY_GRAVITY = 9.81e-3  # m/s2: the study's 9.81 in mm/s2
MM = 1e3                 # m/s2 -> mm/s2


def time_factor(gravity):
    """Study time / our time for the same geometry: sqrt(g / g_study)."""
    return math.sqrt(gravity / STUDY_GRAVITY)


def to_study_time(t, gravity):
    return t * time_factor(gravity)


def to_study_acceleration(a, gravity):
    """Our acceleration (m/s2) mapped to the study's g/1000 world (m/s2)."""
    return a * STUDY_GRAVITY / gravity


def study_free_fall(height):
    """Free-fall time (s) from `height` (m) under the study's gravity."""
    return math.sqrt(2.0 * height / STUDY_GRAVITY)


def receiver_series(record, medium, name):
    s = record.series
    key = f"{medium}_{name}"
    return (s["time"].to_numpy(), s[key + "_ax"].to_numpy(), s[key + "_ay"].to_numpy(), s[key + "_az"].to_numpy())


def window(time, magnitude, fraction, start=-np.inf):
    """First and last time at or after `start` at which |a| >= fraction x its peak there (NaN if no signal)."""
    mask = time >= start
    if not mask.any():
        return float("nan"), float("nan"), float("nan")
    peak = float(np.max(magnitude[mask]))
    if not peak > 0:
        return float("nan"), float("nan"), peak
    above = np.nonzero(mask & (magnitude >= fraction * peak))[0]
    return float(time[above[0]]), float(time[above[-1]]), peak


def receiver_metrics(record, main_event_fraction, onset_fraction):
    """One dict per receiver: range, peak, main event window, onset and peak time after its trigger, distance.

    Range (acc_min, acc_max) over all components and the whole record after release, as the study's
    Tables 14-15 ("regardless of direction"). Main event: first to last sample with |a| >= fraction x
    the peak |a|. Trigger: for the water the first contact of the ice with the water, for the ice the first bond
    broken after release (`t_crack`: the fracture, not the release, is the ice's source). Onset: first sample at or
    after the trigger with |a| >= `onset_fraction` x the receiver's own peak after the trigger, the time at which a
    seismogram drawn to its own scale (as the study's Figs. 55-66) visibly starts to shake; each receiver is timed
    against its own amplitude, so a far, weak receiver is not timed late for being weak. Peak time: when |a| is
    largest after the trigger (the arrival of the main shock). Distance: water receivers from the first-contact point (horizontal),
    ice receivers from the cliff edge.
    """
    a = record.attrs
    rows = []
    for rec in a["receivers"]:
        medium, name = rec["medium"], rec["name"]
        t, ax, ay, az = receiver_series(record, medium, name)
        mag = np.sqrt(ax ** 2 + ay ** 2 + az ** 2)
        components = np.concatenate([ax, ay, az])
        start, end, peak = window(t, mag, main_event_fraction)
        trigger = a["t_impact"] if medium == "water" else a["t_crack"]
        onset = peak_time = float("nan")
        later = np.nonzero(t >= trigger)[0] if math.isfinite(trigger) else []
        if len(later):
            peak_after = float(np.max(mag[later]))
            peak_time = float(t[later[np.argmax(mag[later])]])
            above = later[mag[later] >= onset_fraction * peak_after]
            onset = float(t[above[0]]) if len(above) and peak_after > 0 else float("nan")
        if medium == "water":
            distance = abs(rec["x0"] - a["impact_x"]) if math.isfinite(a.get("impact_x", float("nan"))) else float("nan")
        else:
            distance = rec["x0"] - a["params"]["geometry"]["ledge_edge_x"]
        rows.append({
            "medium": medium, "receiver": name, "x0": rec["x0"], "y0": rec["y0"],
            "depth_or_height": (a["surface_y"] - rec["y0"]) if medium == "water" else (rec["y0"] - a["ledge_y"]),
            "distance_m": distance,
            "acc_min": float(components.min()), "acc_max": float(components.max()), "peak_abs": peak,
            "main_event_start": start, "main_event_end": end,
            "trigger": trigger, "onset": onset, "onset_after_trigger": onset - trigger,
            "peak_time": peak_time, "peak_after_trigger": peak_time - trigger,
        })
    return rows


def scenario_summary(record):
    """Scenario-level values: break-off, impact, free fall, design goals."""
    a = record.attrs
    g = a["params"]["gravity"]
    return {
        "scenario": a["params"]["scenario"] if "scenario" in a["params"] else "",
        "engine_model": engine_model(a, a["params"]),
        "height_m": a["height_m"], "overhang_m": a["overhang_m"], "volume_m3": a["volume_m3"],
        "status": a["status"], "stop_reason": a["stop_reason"],
        "t_crack": a["t_crack"], "t_detach": a["t_detach"], "t_impact": a["t_impact"],
        "t_free_fall": a["t_free_fall"], "gravity": g,
        "detached": bool(a["detached"]), "main_body_kept_fraction": a["main_body_kept_fraction"],
        "main_body_max_drop_m": a["main_body_max_drop_m"], "falling_particles": a["falling_particles"],
        "falling_fragments_ge3": a["falling_fragments_ge3"], "largest_fragment_share": a["largest_fragment_share"],
        "falling_bonds": a["falling_bonds"], "falling_bonds_broken": a["falling_bonds_broken"],
        "bonds_initial": a["bonds_initial"], "bonds_broken_final": a["bonds_broken_final"],
        "particles": a["particles"], "steps": a["steps"], "wall_seconds": a["wall_seconds"], "dt": a["dt"],
        "sample_interval_s": a["sample_interval_s"],
        "main_body_margin_m": a["params"]["main_body_margin_m"],
    }


def monotonic(values):
    """'increasing', 'decreasing' or 'neither' for a short series (strict)."""
    d = np.diff(np.asarray(values, dtype=float))
    if len(d) == 0 or not np.all(np.isfinite(d)):
        return "neither"
    if np.all(d > 0):
        return "increasing"
    if np.all(d < 0):
        return "decreasing"
    return "neither"


def parse_window(text):
    """The study's 'Time of main event' cell ('37-50', '60', 'X') as (start, end) in s (NaN for X)."""
    text = str(text).strip()
    if text in ("X", "", "nan"):
        return float("nan"), float("nan")
    if "-" in text:
        lo, hi = text.split("-", 1)
        return float(lo), float(hi)
    return float(text), float(text)
