"""Numerical blow-up detection.
"""
import math

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)

from dem.energies import gravity_energy


class Watchdog:
    """Stops a run that has gone numerically unstable.

    Above the stability bound YADE does not produce NaN with breakable bonds: bonds act as fuses and
    fail before any load reaches them while particles fly off. Checked at every record (`check`):
    NaN in the record; kinetic energy above `energy_factor` x the external work done so far (plus a
    floor so the first records do not trip it); particle speed above `speed_factor` x loading speed.

    Records can be too sparse to stop a blow-up within 1 % of the planned steps (a compression record
    comes every ~140 steps; a blow-up above the bound breaks bonds within tens of steps). With `every`
    > 0 and `work` (a callable returning the external work so far, e.g. WallWork.update), `run_until`
    also calls `quick()` every `every` steps: NaN or kinetic energy above the same limit, from YADE's
    energy tracker (microseconds per call). A stable run can never trip it: its kinetic energy is at
    most the work done on it. `detected_step` is the step at which a check tripped (None: never).

    With breakable bonds of low cohesion a blow-up may stay small in kinetic energy: the bonds break
    as fuses and the energy goes into broken bonds and contacts. With `terms` (record columns, e.g.
    ENERGY_TERMS) the record check also compares everything stored, dissipated and released with the
    work: more than `energy_factor` x |W| + floor is energy from nothing.
    """

    def __init__(self, loading_speed, energy_factor=10.0, speed_factor=1000.0, energy_floor=0.0, work=None,
                 every=0, terms=None):
        self.loading_speed = loading_speed
        self.energy_factor = energy_factor
        self.speed_factor = speed_factor
        self.energy_floor = energy_floor
        self.work = work
        self.every = int(every) if work is not None else 0
        self.terms = tuple(terms or ())
        self.detected_step = None

    def _energy(self, kinetic, work):
        if not (math.isfinite(kinetic) and math.isfinite(work)):
            return "unstable: NaN in the kinetic energy or the external work"
        if kinetic > self.energy_factor * abs(work) + self.energy_floor:
            return (f"unstable: kinetic energy {kinetic:.3e} J above {self.energy_factor} x "
                    f"the external work {work:.3e} J")  # work: all energy supplied (walls, gravity)
        return None

    def _tripped(self, reason):
        if reason and self.detected_step is None:
            self.detected_step = O.iter
        return reason

    def quick(self):
        """Cheap check between records; returns a reason or None."""
        try:
            kinetic = O.energy["kinTrans"] + O.energy["kinRot"]
        except Exception:  # the tracker has no kinetic entry before the first step
            return None
        # energy supplied: the walls' work and, where gravity acts, its work (-gravWork)
        return self._tripped(self._energy(kinetic, abs(self.work()) + max(0.0, -gravity_energy())))

    def check(self, state):
        """`state` is a record row with Ek_linear, Ek_rotational and W_external; returns a reason or None."""
        if any(isinstance(v, float) and not math.isfinite(v) for v in state.values()):
            return self._tripped("unstable: NaN in the record")
        supplied = abs(state["W_external"]) + max(0.0, -state.get("E_gravity", 0.0))
        reason = self._energy(state["Ek_linear"] + state["Ek_rotational"], supplied)
        if reason:
            return self._tripped(reason)
        if self.terms:
            total = sum(max(0.0, state[t]) for t in self.terms if t in state and t != "E_gravity")
            if total > self.energy_factor * supplied + self.energy_floor:
                return self._tripped(f"unstable: energy from nothing: kinetic + elastic + dissipated + released "
                                     f"{total:.3e} J above {self.energy_factor} x the external work "
                                     f"{state['W_external']:.3e} J")
        vmax = max((b.state.vel.norm() for b in O.bodies if b.dynamic), default=0.0)
        if vmax > self.speed_factor * self.loading_speed:
            return self._tripped(f"unstable: particle speed {vmax:.3e} m/s above {self.speed_factor} x "
                                 f"the loading speed {self.loading_speed:.3e} m/s")
        return None

    def provenance(self, planned_steps, start_step=0):
        """Record attributes: planned steps, check interval, steps to detection (-1: not unstable)."""
        return {"steps_planned": int(planned_steps), "watchdog_every": self.every, "start_step": int(start_step),
                "steps_to_detection": -1 if self.detected_step is None else int(self.detected_step - start_step)}
