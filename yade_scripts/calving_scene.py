"""The calving scene's rules that do not depend on the engine: where its receivers stand, which ice is bonded together
and when a run stops (plain Python, imported by the YADE scene yade_scripts/calving.py and ESyS-Particle's
esys_scripts/calving.py).

A water receiver is placed either `depth` below the settled surface (the surface receivers) or `above_bottom` above
the tank bottom (the deep ones): the settled surface depends on the water packing (the 3-D tank of 0.4-0.8 m spheres
settles to y = -3.4 m, the planar layer near y = 0), so a deep receiver given by its depth below the surface can end
up under the bottom, where its neighbourhood is empty. An ice receiver stands `height` above the ledge.
"""
import math


def receiver_target(rec, medium, surface_y, bottom_y, ledge_y, z):
    """The point (x, y, z) of receiver `rec` (a config entry of calving.receivers.<medium>); refuses a water point
    outside the water column, naming the entry."""
    if medium == "ice":
        return (rec["x"], ledge_y + rec["height"], z)
    y = surface_y - rec["depth"] if "depth" in rec else bottom_y + rec["above_bottom"]
    if not bottom_y < y <= surface_y:
        level = f"depth {rec['depth']} m" if "depth" in rec else f"above_bottom {rec['above_bottom']} m"
        raise ValueError(f"calving.receivers.water {rec['name']}: {level} puts its point at y = {y:.2f} m, outside the "
                         f"settled water (tank bottom y = {bottom_y:g} m, surface y = {surface_y:.2f} m); allowed: "
                         f"depth in [0, {surface_y - bottom_y:.2f}) m or above_bottom in (0, {surface_y - bottom_y:.2f}] m")
    return (rec["x"], y, z)


def speed_cap(p, gravity, ice_height):
    """The particle speed above which a run counts as unstable: `speed_cap_factor` x the free-fall speed from the top
    of the ice, the fastest any particle can move under gravity alone."""
    return p["speed_cap_factor"] * math.sqrt(2 * gravity * (p["height_m"] + ice_height))


def stop_reason(sample, finite_keys, events, p, v_cap):
    """Why the run stops after this sample (None: go on). `sample` has the sample's time and vmax; `finite_keys` are
    its values that must be finite; `events` the scene's t_detach and t_impact (nan until they happen)."""
    if not all(math.isfinite(sample[k]) for k in finite_keys):
        return "unstable: NaN in the record"
    if sample["vmax"] > v_cap:
        return (f"unstable: particle speed {sample['vmax']:.3e} m/s above {p['speed_cap_factor']} x the free-fall "
                f"speed from the top of the ice ({v_cap / p['speed_cap_factor']:.3e} m/s)")
    if not math.isnan(events["t_impact"]) and sample["time"] >= events["t_impact"] + p["after_impact_s"]:
        return f"end: {p['after_impact_s']} s after impact"
    if math.isnan(events["t_detach"]) and math.isnan(events["t_impact"]) and sample["time"] >= p["detach_timeout_s"]:
        return f"no break-off: overhang still attached and above the water after {p['detach_timeout_s']} s"
    if sample["time"] >= p["max_time_s"]:
        return f"time cap {p['max_time_s']} s"
    return None


def cluster_roots(nodes, pairs):
    """Union-find over the intact bonds `pairs` (node pairs): the root of each of `nodes`, in their order; two nodes
    share a root when a path of bonds links them (the main body, the falling fragments)."""
    parent = {n: n for n in nodes}

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    for a, b in pairs:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    return [find(n) for n in nodes]
