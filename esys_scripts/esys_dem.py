"""What the ESyS-Particle scenes share: model units, the guarded main, platens, field sums, provenance.

ESyS-Particle 2.3.5 (Debian's esys-particle) runs a script as
    mpirun --allow-run-as-root --oversubscribe -np $((W+1)) esysparticle esys_scripts/<scene>.py ARGS
(one master, W workers; the workflow starts it through esys_scripts/launch.py, which holds the ranks on W cores
of their own) on Debian's system Python, so only the standard library, numpy and h5py are used.
The record is the project's HDF5 record (yade_scripts/dem/records.py, imported, not copied): series in SI,
attributes with params, engine 'esys-particle' and its version, dt and its bounds, status, stop_reason.

Traps met here (docs/DEVELOPING.md; /work/shared/notes/esys_gengeo_examples/README.txt):
- any sim.* call after sim.run() hangs (run() shuts the workers down): scenes step with sim.runTimeStep()
  in a Python loop and end with sim.exit();
- any Python exception in the master after LsmMpi() hangs the job: `run_guarded` catches it, calls
  sim.exit() and exits non-zero;
- a Runnable passed as a temporary is garbage-collected and segfaults: scenes use no Runnables (the loop
  moves the walls itself);
- field savers append to an existing file: `FieldSums` deletes its files first;
- particles read from a .geo have unit density in model units (ESyS's SimpleParticleData gives mass
  4/3 pi r^3, Geometry/SimpleParticleData.hpp:25) until sim.setParticleDensity(tag, mask=0, rho) (mask 0 matches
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
from bounds import eq21_bound, nrot_bond_stiffness as scaled_nrot_bond_stiffness, pwave_bound, tightest_bound  # noqa: E402,F401
from dem.records import Record  # noqa: E402,F401
from dem.stops import PeakDrop, SplitStop, clamps_connected  # noqa: E402,F401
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
    """Walls moving along one axis at constant speed, ramped linearly over `ramp_time` (the YADE scenes'
    VelocityRamp). `moving` maps a wall's name to its direction (+1 or -1 along `axis`); the compression
    scene closes both ("bottom": +1, "top": -1), the Brazilian disc moves the upper plate only."""

    def __init__(self, sim, bottom, top, speed, ramp_time, dt, axis=2, moving=None):
        from esys.lsm.util import Vec3
        self.Vec3 = Vec3
        self.sim, self.bottom, self.top = sim, bottom, top
        self.speed, self.ramp_time, self.dt, self.axis = speed, ramp_time, dt, axis
        self.moving = dict(moving) if moving is not None else {bottom: 1.0, top: -1.0}
        self.time = 0.0

    def advance(self):
        """Move the walls by this step's displacement (call before sim.runTimeStep())."""
        factor = min(1.0, self.time / self.ramp_time) if self.ramp_time > 0 else 1.0
        d = factor * self.speed * self.dt
        for wall, sign in self.moving.items():
            step = [0.0, 0.0, 0.0]
            step[self.axis] = sign * d
            self.sim.moveWallBy(wall, self.Vec3(*step))
        self.time += self.dt

    def z(self):
        """Positions of the bottom and top walls along the axis."""
        return self.sim.getWallPosition(self.bottom)[self.axis], self.sim.getWallPosition(self.top)[self.axis]

    def forces_z(self):
        """Forces of the bottom and top walls on the particles along the axis (getWallForce; bottom > 0,
        top < 0 in compression, measured in the compression scene)."""
        return self.sim.getWallForce(self.bottom)[self.axis], self.sim.getWallForce(self.top)[self.axis]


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


def beam_network_time_step(positions, radii, masses, bonds, E, nu, wall_k=None):
    """Gershgorin bound 2/omega_max of the bonded network with ESyS's BrittleBeam stiffnesses (model units).

    The bound YADE's dem.time_step.network_time_step computes for its beams, here for ESyS's own per-bond
    constants (Model/RotBondedInteraction.cpp, meanR_scaling): Rb = d0/2, kr = pi E Rb^2/d0,
    ks = pi G Rb^2/d0, kb = pi E (Rb^4/4)/d0, kt = pi G (Rb^4/2)/d0, with d0 the centre distance at bonding;
    rows: translations sum kr (1/m_i + 1/sqrt(m_i m_j)); rotations (max(kb, kt) + ks r_i^2) with inertia
    0.4 m r^2 (ESyS's sphere); `wall_k` (per particle, or None) adds a wall contact's k/m_i to every
    translation row (the YADE esys model's apply_network_bound does the same)."""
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
    if wall_k is not None:
        rows += wall_k / masses
    lam = max(rows.max(), rows_rot.max())
    return 2.0 / math.sqrt(lam)


def geo_packing(geo_path):
    """(positions, radii, ids, bond rows) of a GenGeo .geo in its model units; bonds as 0-based rows."""
    particles, id_bonds = read_geo(geo_path)
    ids = particles[:, 4].astype(int)
    row_of = {int(pid): row for row, pid in enumerate(ids)}
    bonds = np.array([[row_of[int(a)], row_of[int(b)]] for a, b in id_bonds], dtype=np.int64).reshape(-1, 2)
    return particles[:, :3], particles[:, 3], ids, bonds


def step_until(sim, walls, max_steps, record_every, sample, finite, unstable_what, stop, progress_every=10):
    """Step ESyS (the walls moved before each step) until `stop(row)` names a reason, a record is not finite, or
    `max_steps`: the loop every scene shares. `sample(step)` records and returns a row (also at step 0, every
    `record_every` steps after it); `finite`: the row's keys that must stay finite (None: all); every
    `progress_every` records the row goes to the log, as the YADE scenes' progress lines. Returns the stop
    reason, the status ('ok' or 'unstable'), the steps run and the loop's wall seconds."""
    sample(0)
    reason, status, step = f"max_steps {max_steps}", "ok", 0
    start = time.time()
    while step < max_steps:
        walls.advance()
        sim.runTimeStep()
        step += 1
        if step % record_every:
            continue
        row = sample(step)
        if (step // record_every) % progress_every == 0:
            log(f"step {step} " + " ".join(f"{k}={v:.4g}" for k, v in row.items() if isinstance(v, float)))
        if not all(math.isfinite(row[k]) for k in (row if finite is None else finite)):
            reason, status = f"unstable: non-finite {unstable_what}", "unstable"
            break
        why = stop(row)
        if why:
            reason = why
            break
    return reason, status, step, time.time() - start


def run_attributes(scene, status, reason, steps, wall_start, loop_seconds, particles, bonds_initial, packing_path,
                   geo, packing):
    """The record attributes every ESyS scene writes: how the run ended, its cost and what it ran on."""
    return {
        "scene": scene,
        "status": status,
        "stop_reason": reason,
        "steps": steps,
        "wall_seconds": time.time() - wall_start,
        "loop_seconds": loop_seconds,
        "loop_steps": steps,
        "particle_steps_per_second": particles * steps / loop_seconds if loop_seconds > 0 else float("nan"),
        "particles": particles,
        "bonds_initial": bonds_initial,
        "packing_file": os.path.abspath(packing_path),
        "geo_file": geo,
        "packing": packing,
        "cores": os.environ.get("ESYS_LAUNCH_CORES", ""),  # set by esys_scripts/launch.py; empty: plain mpirun
    }


def scene_arguments(description, extra=()):
    """--packing, --params (a JSON file or string, the YADE rule's SI params) and --out of every ESyS scene, and
    the scene's own input files `extra` (e.g. the calving scene's --water)."""
    import argparse
    import json
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--packing", required=True, help="GenGeo packing .h5 (its .geo beside it)")
    for name in extra:
        parser.add_argument(f"--{name}", required=True)
    parser.add_argument("--params", required=True, help="JSON file or string (the YADE rule's, SI)")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    text = args.params
    return args, json.loads(open(text).read() if os.path.exists(text) else text)


def gengeo_scene(packing_path, shape=None):
    """The packing's attributes, its ModelUnits, the path of its GenGeo .geo and that file's (positions, radii, ids,
    bond rows) in model units.

    ESyS reads the very .geo GenGeo wrote beside the project's .h5, so only GenGeo packings qualify."""
    from dem.packing_input import load_packing
    _, _, packing = load_packing(packing_path)
    if packing.get("packer") != "gengeo":
        raise SystemExit(f"{packing_path}: ESyS reads GenGeo's .geo; packer {packing.get('packer')!r} has none")
    if shape is not None and packing["shape"] != shape:
        raise SystemExit(f"{packing_path}: this scene needs a {shape} packing, got {packing['shape']}")
    geo = os.path.join(os.path.dirname(os.path.abspath(packing_path)), packing["geo_file"])
    return packing, ModelUnits(packing["length_unit_m"]), geo, geo_packing(geo)


# --- what the BrittleBeam scenes (compression, Brazilian disc) share -----------------------------------------

# record column: (interaction group or None for particles, ESyS field name); SUM every record
BEAM_FIELDS = {
    "bonds_intact": ("pp_bonds", "count"), "E_normal": ("pp_bonds", "e_pot_normal"),
    "E_shear": ("pp_bonds", "e_pot_shear"), "E_bending": ("pp_bonds", "e_pot_bend"),
    "E_twisting": ("pp_bonds", "e_pot_twist"), "E_contacts": ("friction", "potential_energy"),
    "Ek_linear": (None, "e_kin_linear"), "Ek_rotational": (None, "e_kin_rot"),
}


def beam_material(p, length_m):
    """The run's SI parameters in model units: (E, C, rho) for BrittleBeamPrms / FrictionPrms / density."""
    L = length_m
    return p["young_Pa"] * L ** 2, p["cohesion_Pa"] * L ** 2, p["density"] * L ** 4


def beam_time_step(p, pos, radii, bonds, length_m):
    """dt = dt_fraction x min(Eq. 21, P-wave, the bonded network's Gershgorin bound with ESyS's BrittleBeam
    constants) and its record attributes; refuses dt_fraction > 1 without allow_dt_above_bound."""
    L = length_m
    E, _, rho = beam_material(p, L)
    masses = 4.0 / 3.0 * math.pi * rho * radii ** 3
    rmin, rmax = float(radii.min()), float(radii.max())
    bound_eq21 = eq21_bound(p["density"], p["young_Pa"], rmin * L, rmax * L)  # s: the same in both unit systems
    bound_pwave = pwave_bound(p["density"], p["young_Pa"], rmin * L)
    bound_network = beam_network_time_step(pos, radii, masses, bonds, E, p["poisson"])
    if p["dt_fraction"] > 1.0 and not p.get("allow_dt_above_bound", False):
        raise SystemExit(f"dt_fraction {p['dt_fraction']} > 1 without allow_dt_above_bound")
    timestep = {"dt_fraction": p["dt_fraction"], "dt_bound_eq21": bound_eq21, "dt_bound_pwave": bound_pwave,
                "dt_bound_network": bound_network}
    tightest, timestep["dt_limited_by"] = tightest_bound(timestep)
    dt = p["dt_fraction"] * tightest
    return dt, {"dt": dt, **timestep,
                "dt_rule": "dt = dt_fraction * min(Eq. 21, P-wave, Gershgorin bound of the bonded network with "
                           "ESyS's BrittleBeam constants)"}


def brittle_beam_groups(sim, E, nu, C, tan_angle, friction, static_mu, viscosity):
    """The study's interaction groups of a BrittleBeam scene (Sections 4.2, 4.3): BrittleBeamPrms on the .geo's
    bonds (tag 0; ESyS's defaults meanR_scaling, beta1 = beta2 = truncated = 1), FrictionPrms between unbonded
    particles (excluded between bonded pairs), Lin/RotDampingPrms (viscosity 1/s, maxIterations 50) if > 0."""
    from esys.lsm import BrittleBeamPrms, FrictionPrms, LinDampingPrms, RotDampingPrms
    sim.createInteractionGroup(BrittleBeamPrms(name="pp_bonds", youngsModulus=E, poissonsRatio=nu,
                                               cohesion=C, tanAngle=tan_angle, tag=0))
    sim.createInteractionGroup(FrictionPrms(name="friction", youngsModulus=E, poissonsRatio=nu,
                                            dynamicMu=friction, staticMu=static_mu))
    sim.createExclusion(interactionName1="pp_bonds", interactionName2="friction")
    if viscosity > 0:
        sim.createInteractionGroup(LinDampingPrms(name="lin_damping", viscosity=viscosity, maxIterations=50))
        sim.createInteractionGroup(RotDampingPrms(name="rot_damping", viscosity=viscosity, maxIterations=50))


def field_sums(sim, folder, every, end, fields):
    """A FieldSums saving each of `fields` ({column: (group or None, field)}) every `every` steps."""
    sums = FieldSums(sim, folder, every, end)
    for column, (group, field) in fields.items():
        if group is None:
            sums.particle(column, field)
        else:
            sums.interaction(column, group, field)
    return sums


def fill_fields(rows, sums, fields, energy_J, not_given=(), counts=("bonds_intact",)):
    """Add the field savers' columns to the master's rows (energies to SI; `counts` unscaled, `not_given`
    NaN); returns the saver row counts."""
    saved, lengths = sums.columns(len(rows))
    for k, row in enumerate(rows):
        for column in fields:
            row[column] = saved[column][k] * (1.0 if column in counts else energy_J)
        row.update({c: float("nan") for c in not_given})
    return lengths


class BondList:
    """The intact bonds of group `group` at every record: ESyS's InteractionScalarFieldSaver of `count` in
    RAW_WITH_ID format (one file a save, "id1 id2 x y z 1" per intact bond; written by the master within
    runTimeStep, so it can be read between steps). `take()` reads and deletes the files saved since the last
    call and returns {(id1, id2): (x, y, z)} of the newest (ids ordered)."""

    def __init__(self, sim, folder, group, every, end, name="bonds"):
        from esys.lsm import InteractionScalarFieldSaverPrms
        import glob
        self.glob = glob
        os.makedirs(folder, exist_ok=True)
        self.prefix = os.path.join(folder, name)
        for old in glob.glob(self.prefix + ".*.dat"):
            os.remove(old)
        sim.createFieldSaver(InteractionScalarFieldSaverPrms(
            interactionName=group, fieldName="count", fileName=self.prefix, fileFormat="RAW_WITH_ID",
            beginTimeStep=0, endTimeStep=end, timeStepIncr=every))

    def take(self):
        files = self.glob.glob(self.prefix + ".*.dat")
        if not files:
            return None
        files.sort(key=lambda f: float(f[len(self.prefix) + 1:-4]))
        bonds = {}
        with open(files[-1]) as f:
            for line in f:
                v = line.split()
                if len(v) >= 6 and float(v[5]) > 0.5:
                    a, b = int(v[0]), int(v[1])
                    bonds[(min(a, b), max(a, b))] = (float(v[2]), float(v[3]), float(v[4]))
        for path in files:
            os.remove(path)
        return bonds


def wall_contact_energy(sim, ids, radii_of, axis, wall_position, sign, normal_k):
    """Elastic energy 0.5 k pen^2 and force sum k pen of NRotElasticWallPrms contacts (model units) of the
    particles `ids` with a wall at `wall_position` along `axis` whose normal points `sign` (+1/-1) along it:
    ESyS's law (Model/EWallInteraction.hpp): k = pi R normalK, pen = R - distance from the wall."""
    energy, force = 0.0, 0.0
    for q in sim.getParticleList(idList=list(ids)):
        r = radii_of[q.getId()]
        pen = r - sign * (q.getPosn()[axis] - wall_position)
        if pen > 0:
            k = math.pi * r * normal_k
            energy += 0.5 * k * pen * pen
            force += k * pen
    return energy, force


# --- what the NRotBond stretching scene needs ------------------------------------------------------------------

def nrot_bond_stiffness(normal_k, r1, r2, scaling=True):
    """ESyS's NRotBondPrms spring (Model/BondedInteraction.cpp): k = normalK effA/effL with effR = (R1+R2)/2,
    effA = effR^2 (no pi), effL = R1+R2 when scaling, else normalK: k = normalK (R1+R2)/4 or normalK."""
    return scaled_nrot_bond_stiffness(normal_k, r1, r2) if scaling else np.full(np.shape(r1), float(normal_k))


def nrot_network_time_step(radii, masses, bonds, normal_k, scaling, glue_k=None, contact_k=None):
    """Gershgorin bound 2/omega_max of a central-spring network (model units): rows sum k (1/m_i +
    1/sqrt(m_i m_j)) over bonds, per bond k the larger of the bond spring and `contact_k` (the NRotFriction
    contact kn = normalK (R1+R2)/2 that may replace it); `glue_k` (array, 0 for free particles) adds k/m_i
    (a particle glued to a wall)."""
    i, j = bonds[:, 0], bonds[:, 1]
    k = nrot_bond_stiffness(normal_k, radii[i], radii[j], scaling) * np.ones(len(i))
    if contact_k is not None:
        k = np.maximum(k, contact_k * 0.5 * (radii[i] + radii[j]))
    rows = np.zeros(len(radii))
    for me, other in ((i, j), (j, i)):
        np.add.at(rows, me, k * (1.0 / masses[me] + 1.0 / np.sqrt(masses[me] * masses[other])))
    if glue_k is not None:
        rows += glue_k / masses
    return 2.0 / math.sqrt(rows.max())


def bonds_within(positions, radii, tolerance):
    """Pairs (rows, i < j) whose gap d - (R1+R2) is below `tolerance` (GenGeo's generateBonds rule, the same
    length unit): a bond list with a larger tolerance than the packing's own."""
    n = len(radii)
    reach = 2.0 * radii.max() + tolerance
    pairs = []
    order = np.argsort(positions[:, 1])
    y = positions[order, 1]
    for a in range(n):
        i = order[a]
        b = np.searchsorted(y, y[a] + reach, side="right")
        js = order[a + 1:b]
        if len(js) == 0:
            continue
        gap = np.linalg.norm(positions[js] - positions[i], axis=1) - radii[js] - radii[i]
        for j in js[gap < tolerance]:
            pairs.append((min(i, j), max(i, j)))
    return np.array(sorted(pairs), dtype=np.int64).reshape(-1, 2)


def write_geo(path, positions, radii, ids, tags, bonds, bbox_min, bbox_max):
    """A GenGeo .geo (LSMGeometry 1.2, 'Simple' particles: x y z r id tag; bonds id1 id2 tag 0), for a scene
    that retags particles (clamps) or rebonds them (another bond tolerance)."""
    with open(path, "w") as f:
        f.write("LSMGeometry 1.2\nBoundingBox " + " ".join(f"{v:.10g}" for v in (*bbox_min, *bbox_max))
                + "\nPeriodicBoundaries 0 0 0\nDimension 3D\nBeginParticles\nSimple\n" + f"{len(radii)}\n")
        for (x, y, z), r, i, t in zip(positions, radii, ids, tags):
            f.write(f"{x:.17g} {y:.17g} {z:.17g} {r:.17g} {int(i)} {int(t)}\n")
        f.write(f"EndParticles\nBeginConnect\n{len(bonds)}\n")
        for a, b in bonds:
            f.write(f"{int(ids[a])} {int(ids[b])} 0\n")
        f.write("EndConnect\n")

