"""Kinematic loading of walls.
"""
from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade.minieigenHP import Vector3


class VelocityRamp:
    """Wall velocities ramped linearly from 0 to full over `ramp_time`, then held (as the study did)."""

    def __init__(self, walls_and_velocities, ramp_time):
        self.walls = walls_and_velocities
        self.ramp_time = ramp_time

    def apply(self):
        factor = min(1.0, O.time / self.ramp_time) if self.ramp_time > 0 else 1.0
        for wall, velocity in self.walls:
            O.bodies[wall].state.vel = Vector3(*velocity) * factor
        if factor >= 1.0:  # full speed reached: the engine is no longer needed
            for e in O.engines:
                if getattr(e, "label", "") == "ramp_runner":
                    e.dead = True
