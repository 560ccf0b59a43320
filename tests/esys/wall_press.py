"""ESyS-Particle: one sphere pressed into a plate (NRotElasticWallPrms), the plate's force against the overlap.

    mpirun --allow-run-as-root --oversubscribe -np 2 esysparticle tests/esys/wall_press.py OUT_DIR R NORMALK DX STEPS

The sphere (radius R, centre at y = R: touching the wall at y = 0, normal +y) is non-dynamic and moved by -DX along y
every step; after each step the wall's force (getWallForce, y) goes to OUT_DIR/force.dat, one line per step.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))),
                                "esys_scripts"))
from esys_dem import run_guarded  # noqa: E402


def main(session):
    from esys.lsm import NRotElasticWallPrms
    from esys.lsm.util import BoundingBox, Vec3
    out, r, normal_k, dx, steps = sys.argv[1], *map(float, sys.argv[2:5]), int(sys.argv[5])
    geo = os.path.join(out, "one.geo")
    with open(geo, "w") as f:  # GenGeo's .geo format (LSMGeometry 1.2): x y z r id tag
        f.write("LSMGeometry 1.2\nBoundingBox -5 -5 -5 5 5 5\nPeriodicBoundaries 0 0 0\nDimension 3D\n"
                f"BeginParticles\nSimple\n1\n0 {r} 0 {r} 0 1\nEndParticles\nBeginConnect\n0\nEndConnect\n")
    sim = session.start(1, [1, 1, 1])
    sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * r, verletDist=0.1 * r)
    sim.setNumTimeSteps(int(steps))
    sim.setTimeStepSize(1e-4)
    sim.setSpatialDomain(BoundingBox(Vec3(-5, -5, -5), Vec3(5, 5, 5)))
    sim.readGeometry(geo)
    sim.createWall(name="plate", posn=Vec3(0, 0, 0), normal=Vec3(0, 1, 0))
    sim.createInteractionGroup(NRotElasticWallPrms(name="plate_repel", wallName="plate", normalK=normal_k))
    sim.setParticleNonDynamic(1)
    forces = []
    for _ in range(int(steps)):
        sim.moveTaggedParticlesBy(1, Vec3(0, -dx, 0))
        sim.runTimeStep()
        forces.append(sim.getWallForce("plate")[1])
    with open(os.path.join(out, "force.dat"), "w") as f:
        f.write("\n".join(f"{v:.17g}" for v in forces) + "\n")
    session.exit()


run_guarded(main)
