"""ESyS-Particle: one BrittleBeamPrms bond between two touching spheres, pulled apart along its axis.

    mpirun --allow-run-as-root --oversubscribe -np 2 esysparticle tests/esys/bond_pull.py OUT_DIR E C TAN R1 R2 DX STEPS

Both spheres are non-dynamic (tags 1 and 2); sphere 2 is moved by DX along x every step, so the bond is in
pure tension (no shear, no moments). The bond's normal force vector and the bond count are saved every step
by ESyS's own field savers (SUM over the one bond) into OUT_DIR/force.dat and OUT_DIR/count.dat.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))),
                                "esys_scripts"))
from esys_dem import run_guarded  # noqa: E402


def main(session):
    from esys.lsm import BrittleBeamPrms, InteractionScalarFieldSaverPrms, InteractionVectorFieldSaverPrms
    from esys.lsm.util import BoundingBox, Vec3
    out, E, C, tan, r1, r2, dx, steps = sys.argv[1], *map(float, sys.argv[2:8]), int(sys.argv[8])
    geo = os.path.join(out, "pair.geo")
    with open(geo, "w") as f:  # GenGeo's .geo format (LSMGeometry 1.2): x y z r id tag, then the bond list
        f.write("LSMGeometry 1.2\nBoundingBox -5 -5 -5 10 5 5\nPeriodicBoundaries 0 0 0\nDimension 3D\n"
                f"BeginParticles\nSimple\n2\n0 0 0 {r1} 0 1\n{r1 + r2} 0 0 {r2} 1 2\nEndParticles\n"
                "BeginConnect\n1\n0 1 0\nEndConnect\n")
    sim = session.start(1, [1, 1, 1])
    sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5 * max(r1, r2), verletDist=0.1 * min(r1, r2))
    sim.setNumTimeSteps(steps)
    sim.setTimeStepSize(1e-4)
    sim.setSpatialDomain(BoundingBox(Vec3(-5, -5, -5), Vec3(10, 5, 5)))
    sim.readGeometry(geo)
    sim.setParticleNonDynamic(1)
    sim.setParticleNonDynamic(2)
    sim.createInteractionGroup(BrittleBeamPrms(name="bond", youngsModulus=E, poissonsRatio=0.25, cohesion=C,
                                               tanAngle=tan, tag=0))
    for name in ("force.dat", "count.dat"):
        if os.path.exists(os.path.join(out, name)):
            os.remove(os.path.join(out, name))  # ESyS appends
    sim.createFieldSaver(InteractionVectorFieldSaverPrms(
        interactionName="bond", fieldName="normal_force", fileName=os.path.join(out, "force.dat"), fileFormat="SUM",
        beginTimeStep=0, endTimeStep=steps, timeStepIncr=1))
    sim.createFieldSaver(InteractionScalarFieldSaverPrms(
        interactionName="bond", fieldName="count", fileName=os.path.join(out, "count.dat"), fileFormat="SUM",
        beginTimeStep=0, endTimeStep=steps, timeStepIncr=1))
    for _ in range(steps):
        sim.moveTaggedParticlesBy(2, Vec3(dx, 0, 0))
        sim.runTimeStep()
    session.exit()


run_guarded(main)
