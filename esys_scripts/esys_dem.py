"""What the ESyS-Particle scenes share: model units, the guarded main, platens, field sums, provenance.

ESyS-Particle 2.3.5 (Debian's esys-particle) runs a script as
    mpirun --allow-run-as-root --oversubscribe -np $((W+1)) esysparticle esys_scripts/<scene>.py ARGS
(one master, W workers) on Debian's system Python, so only the standard library, numpy and h5py are used.
The record is the project's HDF5 record (yade_scripts/dem/records.py, imported, not copied): series in SI,
attributes with params, engine 'esys-particle' and its version, dt and its bounds, status, stop_reason.

Traps met here (docs of issue 12; /work/shared/notes/esys_gengeo_examples/README.txt):
- any sim.* call after sim.run() hangs (run() shuts the workers down): scenes step with sim.runTimeStep()
  in a Python loop and end with sim.exit();
- any Python exception in the master after LsmMpi() hangs the job: `run_guarded` catches it, calls
  sim.exit() and exits non-zero;
- a Runnable passed as a temporary is garbage-collected and segfaults: scenes use no Runnables (the loop
  moves the walls itself);
- field savers append to an existing file: `FieldSums` deletes its files first;
- particles read from a .geo keep mass 1 until sim.setParticleDensity(tag, mask=0, rho) (mask 0 matches
  every tag; `mask=-1` matches tag 0 only and the probe's particles had tag -1).

Units. ESyS has none; a scene runs in the GenGeo .geo's own model units: length L = `length_unit_m` of the
packing (1e-3 m, the study's mm), force N, time s. Hence mass unit N s^2/L = (1/L) kg (1 t for mm), stress
N/L^2 = 1/L^2 Pa (MPa), energy N L = L J (mJ), density (1/L kg)/L^3 = rho_SI L^4, velocity v_SI/L.
`ModelUnits` holds these factors; parameters go in scaled, series come out in SI.
"""
import math
import os
import subprocess
import sys
import time
import traceback

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))  # bounds.py and dem/records.py, dem/stops.py (no YADE)
sys.path.insert(0, os.path.join(ROOT, "packing"))       # gengeo_packing.read_geo
from bounds import eq21_bound, pwave_bound  # noqa: E402,F401
from dem.records import Record  # noqa: E402,F401
from dem.stops import PeakDrop  # noqa: E402,F401
from dem.provenance import run_provenance  # noqa: E402  (plain Python: YADE is imported only by dem.provenance.provenance)
from gengeo_packing import read_geo  # noqa: E402,F401


class ModelUnits:
    """SI <-> model units for length unit L (m), force N, time s."""

    def __init__(self, length_m):
        self.length_m = float(length_m)
        L = self.length_m
        self.stress_Pa = 1.0 / L ** 2          # one model stress unit in Pa
        self.energy_J = L                      # one model energy unit in J
        self.density_kg_m3 = 1.0 / L ** 4      # one model density unit in kg/m^3
        self.velocity_m_s = L                  # one model velocity unit in m/s

    def describe(self):
        L = self.length_m
        return (f"model units: length {L:g} m, force 1 N, time 1 s; mass {1 / L:g} kg, stress {1 / L ** 2:g} Pa, "
                f"energy {L:g} J, density {1 / L ** 4:g} kg/m^3. youngsModulus, cohesion and NRotElasticWall "
                f"normalK = SI value x L^2, density x L^4, velocity / L; series converted back to SI")


def esys_version():
    """The installed esys-particle package's version (ESyS has no version call that survives run())."""
    try:
        return subprocess.run(["dpkg-query", "-W", "-f=${Version}", "esys-particle"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def provenance(params, timestep, workers, extra=None):
    """Attributes stored with every ESyS record (the YADE records' keys where they mean the same)."""
    return run_provenance(params, timestep, dict({"engine": "esys-particle", "engine_version": esys_version(),
                                                  "esys_workers": workers, "threads": workers}, **(extra or {})))


class Session:
    """Holds the LsmMpi object so that `run_guarded` can shut its workers down on any error."""

    def __init__(self):
        self.sim = None

    def start(self, workers, mpi_dims=None):
        from esys.lsm import LsmMpi
        self.sim = LsmMpi(numWorkerProcesses=workers, mpiDimList=list(mpi_dims or [1, 1, workers]))
        return self.sim

    def exit(self):
        """Shut the workers down (once: a second sim.exit() would hang)."""
        sim, self.sim = self.sim, None
        if sim is not None:
            sim.exit()


def run_guarded(body):
    """Run `body(session)`; on any exception print it, sim.exit() (else the job hangs) and exit 1."""
    session = Session()
    try:
        body(session)
    except BaseException as error:  # SystemExit too: a refused parameter must not hang the job either
        code = error.code if isinstance(error, SystemExit) else 1
        if not isinstance(error, SystemExit):
            traceback.print_exc()
        else:
            print(f"exit: {error}", flush=True)
        session.exit()
        sys.stdout.flush()
        sys.exit(code if isinstance(code, int) and code != 0 else 1)


def log(message):
    print(time.strftime("[%H:%M:%S] ") + message, flush=True)


class Platens:
    """Two walls closing at +-speed along z, ramped linearly over `ramp_time` (the YADE scene's VelocityRamp)."""

    def __init__(self, sim, bottom, top, speed, ramp_time, dt):
        from esys.lsm.util import Vec3
        self.Vec3 = Vec3
        self.sim, self.bottom, self.top = sim, bottom, top
        self.speed, self.ramp_time, self.dt = speed, ramp_time, dt
        self.time = 0.0

    def advance(self):
        """Move both walls by this step's displacement (call before sim.runTimeStep())."""
        factor = min(1.0, self.time / self.ramp_time) if self.ramp_time > 0 else 1.0
        dz = factor * self.speed * self.dt
        self.sim.moveWallBy(self.bottom, self.Vec3(0, 0, dz))
        self.sim.moveWallBy(self.top, self.Vec3(0, 0, -dz))
        self.time += self.dt

    def z(self):
        return self.sim.getWallPosition(self.bottom)[2], self.sim.getWallPosition(self.top)[2]

    def forces_z(self):
        """z forces of the bottom and top walls on the particles (getWallForce; bottom > 0, top < 0 in
        compression, measured in this scene)."""
        return self.sim.getWallForce(self.bottom)[2], self.sim.getWallForce(self.top)[2]


class FieldSums:
    """ESyS field savers in SUM format every `every` steps into `folder`; `column(name)` reads one back.

    A SUM file has one line per save; ESyS saves at step 0 and every `every` steps after, the same steps at
    which the scenes record (checked against the row count in `columns`)."""

    def __init__(self, sim, folder, every, end):
        self.sim, self.folder, self.every, self.end = sim, folder, every, end
        self.files = {}
        os.makedirs(folder, exist_ok=True)

    def _file(self, name):
        path = os.path.join(self.folder, name + ".dat")
        if os.path.exists(path):
            os.remove(path)  # ESyS appends
        self.files[name] = path
        return path

    def particle(self, name, field):
        from esys.lsm import ParticleScalarFieldSaverPrms
        self.sim.createFieldSaver(ParticleScalarFieldSaverPrms(
            fieldName=field, fileName=self._file(name), fileFormat="SUM",
            beginTimeStep=0, endTimeStep=self.end, timeStepIncr=self.every))

    def interaction(self, name, group, field):
        from esys.lsm import InteractionScalarFieldSaverPrms
        self.sim.createFieldSaver(InteractionScalarFieldSaverPrms(
            interactionName=group, fieldName=field, fileName=self._file(name), fileFormat="SUM",
            beginTimeStep=0, endTimeStep=self.end, timeStepIncr=self.every))

    def columns(self, rows):
        """{name: array of length rows}; missing saves (a run stopped between saves) are NaN."""
        out, lengths = {}, {}
        for name, path in self.files.items():
            values = np.loadtxt(path, ndmin=1) if os.path.exists(path) and os.path.getsize(path) else np.array([])
            lengths[name] = len(values)
            column = np.full(rows, np.nan)
            column[:min(rows, len(values))] = values[:rows]
            out[name] = column
        return out, lengths


def beam_network_time_step(positions, radii, masses, bonds, E, nu):
    """Gershgorin bound 2/omega_max of the bonded network with ESyS's BrittleBeam stiffnesses (model units).

    The bound YADE's dem.time_step.network_time_step computes for its beams, here for ESyS's own per-bond
    constants (Model/RotBondedInteraction.cpp, meanR_scaling): Rb = d0/2, kr = pi E Rb^2/d0,
    ks = pi G Rb^2/d0, kb = pi E (Rb^4/4)/d0, kt = pi G (Rb^4/2)/d0, with d0 the centre distance at bonding;
    rows: translations sum kr (1/m_i + 1/sqrt(m_i m_j)); rotations (max(kb, kt) + ks r_i^2) with inertia
    0.4 m r^2 (ESyS's sphere)."""
    if len(bonds) == 0:
        return float("inf")
    i, j = bonds[:, 0], bonds[:, 1]
    d0 = np.linalg.norm(positions[j] - positions[i], axis=1)
    rb = 0.5 * d0
    G = E / (2.0 * (1.0 + nu))
    kr = math.pi * E * rb ** 2 / d0
    ks = math.pi * G * rb ** 2 / d0
    k_moment = np.maximum(math.pi * E * rb ** 4 / 4.0 / d0, math.pi * G * rb ** 4 / 2.0 / d0)
    inertia = 0.4 * masses * radii ** 2
    rows = np.zeros(len(radii))
    rows_rot = np.zeros(len(radii))
    for me, other in ((i, j), (j, i)):
        np.add.at(rows, me, kr * (1.0 / masses[me] + 1.0 / np.sqrt(masses[me] * masses[other])))
        np.add.at(rows_rot, me, (k_moment + ks * radii[me] ** 2)
                  * (1.0 / inertia[me] + 1.0 / np.sqrt(inertia[me] * inertia[other])))
    lam = max(rows.max(), rows_rot.max())
    return 2.0 / math.sqrt(lam)


def geo_packing(geo_path):
    """(positions, radii, ids, bond rows) of a GenGeo .geo in its model units; bonds as 0-based rows."""
    particles, id_bonds = read_geo(geo_path)
    ids = particles[:, 4].astype(int)
    row_of = {int(pid): row for row, pid in enumerate(ids)}
    bonds = np.array([[row_of[int(a)], row_of[int(b)]] for a, b in id_bonds], dtype=np.int64).reshape(-1, 2)
    return particles[:, :3], particles[:, 3], ids, bonds
