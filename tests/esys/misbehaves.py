"""ESyS-Particle scene whose master misbehaves after its workers started and stepped (tests: no hang).

    python3 esys_scripts/launch.py --workers 1 tests/esys/misbehaves.py raise
    python3 esys_scripts/launch.py --workers 1 --timeout-minutes 0.1 tests/esys/misbehaves.py hang

`raise`: a Python error in the master, which `run_guarded` must turn into a non-zero exit;
`hang`: a master that never ends, standing for the silent hangs (a query after sim.run(), an MPI deadlock) that
the launcher's time-out must end, ranks included.
"""
import os
import sys
import time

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
    if sys.argv[1:] == ["hang"]:
        print("stepped; now hanging", flush=True)
        time.sleep(3600)
    raise RuntimeError("deliberate error in the master after 10 steps")


run_guarded(main)
