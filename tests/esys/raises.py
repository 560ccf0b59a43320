"""ESyS-Particle scene that raises a Python error after its workers started and stepped (tests: no hang).

    mpirun --allow-run-as-root --oversubscribe -np 2 esysparticle tests/esys/raises.py
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))),
                                "esys_scripts"))
from esys_dem import run_guarded  # noqa: E402


def main(session):
    from esys.lsm import NRotElasticPrms, NRotSphere
    from esys.lsm.util import BoundingBox, Vec3
    sim = session.start(1, [1, 1, 1])
    sim.initNeighbourSearch(particleType="NRotSphere", gridSpacing=2.5, verletDist=0.5)
    sim.setNumTimeSteps(100)
    sim.setTimeStepSize(1e-3)
    sim.setSpatialDomain(BoundingBox(Vec3(-10, -10, -10), Vec3(10, 10, 10)))
    sim.createParticle(NRotSphere(id=0, posn=Vec3(0, 0, 0), radius=1.0, mass=1.0))
    sim.createInteractionGroup(NRotElasticPrms(name="repel", normalK=1.0, scaling=True))
    for _ in range(10):
        sim.runTimeStep()
    raise RuntimeError("deliberate error in the master after 10 steps")


run_guarded(main)
