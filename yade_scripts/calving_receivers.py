"""Receivers of the calving scene: particles whose acceleration is sampled at a fixed rate.

Used by `calving.py` and by `calving_free_fall.py` (the check that a receiver on a particle in free
fall reads g). Runs inside YADE (Debian's system Python).

A receiver is one particle. Every `sample_steps` time steps (a fixed sampling interval
T = sample_steps x dt, not every step) it stores its position and its mean acceleration over the
interval just ended, a = (v(t) - v(t - T)) / T. This is the kinematic acceleration (a particle at rest
reads 0, one in free fall reads -g in y) and the mean over the interval is a box filter: contact
rattling far above the sampling rate 1/T averages out instead of aliasing into the record, which a
single-step force/mass reading would not do.
"""
from yade import *  # noqa: F401,F403


class Receivers:
    """A set of named receiver particles sampled together."""

    def __init__(self, names, ids, interval):
        self.names = list(names)
        self.ids = list(ids)
        self.interval = float(interval)
        # copies: `state.vel` is a live view of the body's velocity, not a snapshot
        self.previous = [tuple(O.bodies[i].state.vel) for i in self.ids]

    def columns(self):
        """Record columns: for each receiver ax, ay, az (m/s2) and x, y, z (m)."""
        return [f"{n}_{q}" for n in self.names for q in ("ax", "ay", "az", "x", "y", "z")]

    def sample(self):
        """Mean acceleration over the interval just ended and the present position of each receiver."""
        row = {}
        for k, (name, body_id) in enumerate(zip(self.names, self.ids)):
            state = O.bodies[body_id].state
            v = tuple(state.vel)
            pos = tuple(state.pos)
            for axis, q in enumerate("xyz"):
                row[f"{name}_a{q}"] = (v[axis] - self.previous[k][axis]) / self.interval
                row[f"{name}_{q}"] = pos[axis]
            self.previous[k] = v
        return row


def nearest(candidates, target):
    """Id of the body among `candidates` whose centre is nearest to the point `target` (x, y)."""
    def distance(i):
        p = O.bodies[i].state.pos
        return (p[0] - target[0]) ** 2 + (p[1] - target[1]) ** 2
    return min(candidates, key=distance)
