"""Receivers of the calving scene: neighbourhoods of particles whose mean acceleration is sampled at a fixed rate.

Used by `calving.py` and by `calving_free_fall.py` (the check that a receiver on a group in free fall reads -g).
Runs inside YADE (Debian's system Python).

A receiver is a point and the group of particles whose centres lie within a stated radius of it when the record
starts (release). Every `sample_steps` time steps (a fixed sampling interval T = sample_steps x dt, not every step)
it stores the group's mass centre and its mass-weighted mean acceleration over the interval just ended,
a = (P(t) - P(t - T)) / (M T), P the group's momentum and M its mass. This is the kinematic acceleration (a group at
rest reads 0, one in free fall -g in y); the mean over the interval is a box filter in time (contact rattling far
above 1/T averages out instead of aliasing into the record) and the mean over the group one in space: a single
particle's reading is one collision, which does not converge with dt or resolution (docs/calving.md, Receivers).
The group is Lagrangian (the same particles all along): water particles drift little over a record. Beside each
group the particle nearest to the point is sampled the same way (columns `<name>_single_a{x,y,z}`): the former
one-particle receiver, kept for the convergence comparison of the ladder (docs/error_vs_runtime.md).
"""
from yade import *  # noqa: F401,F403


class Receivers:
    """Named receiver groups sampled together."""

    def __init__(self, names, groups, interval, singles=None):
        self.names = list(names)
        self.groups = [list(g) for g in groups]
        self.singles = list(singles) if singles else []
        if self.singles and len(self.singles) != len(self.names):
            raise ValueError("one single particle per receiver, or none")
        if any(not g for g in self.groups):
            raise ValueError("a receiver without particles: " + ", ".join(n for n, g in zip(self.names, self.groups) if not g))
        self.mass = [sum(O.bodies[i].state.mass for i in g) for g in self.groups]
        self.interval = float(interval)
        self.previous = [self._momentum(k) for k in range(len(self.groups))]
        self.previous_single = [tuple(O.bodies[i].state.vel) for i in self.singles]  # copies, not live views

    def _mass_weighted_sum(self, k, quantity):
        """Sum of mass x `quantity` ("vel": the momentum; "pos": the mass moment) over receiver k's particles."""
        total = [0.0, 0.0, 0.0]
        for i in self.groups[k]:
            s = O.bodies[i].state
            m, q = s.mass, getattr(s, quantity)
            total[0] += m * q[0]
            total[1] += m * q[1]
            total[2] += m * q[2]
        return total

    def _momentum(self, k):
        return self._mass_weighted_sum(k, "vel")

    def centre(self, k):
        return [q / self.mass[k] for q in self._mass_weighted_sum(k, "pos")]

    def columns(self):
        """Record columns: for each receiver ax, ay, az (m/s2) and the group's mass centre x, y, z (m)."""
        return ([f"{n}_{q}" for n in self.names for q in ("ax", "ay", "az", "x", "y", "z")]
                + [f"{n}_single_a{q}" for n in self.names[:len(self.singles)] for q in "xyz"])

    def sample(self):
        """Mean acceleration over the interval just ended and the present mass centre of each receiver."""
        row = {}
        for k, name in enumerate(self.names):
            p = self._momentum(k)
            centre = self.centre(k)
            for axis, q in enumerate("xyz"):
                row[f"{name}_a{q}"] = (p[axis] - self.previous[k][axis]) / (self.mass[k] * self.interval)
                row[f"{name}_{q}"] = centre[axis]
            self.previous[k] = p
        for k, body_id in enumerate(self.singles):
            v = tuple(O.bodies[body_id].state.vel)
            for axis, q in enumerate("xyz"):
                row[f"{self.names[k]}_single_a{q}"] = (v[axis] - self.previous_single[k][axis]) / self.interval
            self.previous_single[k] = v
        return row


def within(candidates, target, radius):
    """Ids among `candidates` whose centres lie within `radius` of the point `target` (x, y, z); if none does,
    the nearest one (a radius below the particle spacing degenerates to the one-particle receiver)."""
    def distance2(i):
        p = O.bodies[i].state.pos
        return sum((p[a] - target[a]) ** 2 for a in range(3))
    inside = [i for i in candidates if distance2(i) <= radius * radius]
    return inside or [min(candidates, key=distance2)]


def nearest(candidates, target):
    """Id of the body among `candidates` whose centre is nearest to the point `target` (x, y[, z])."""
    def distance(i):
        p = O.bodies[i].state.pos
        return sum((p[a] - target[a]) ** 2 for a in range(len(target)))
    return min(candidates, key=distance)
