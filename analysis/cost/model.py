"""What the cost model is made of: measured throughput, time-step bounds, packing counts, finished runs.

Each piece is a function of the few numbers a planned job gives (particles N, radii, material, loading):
- `Throughput`: CPU seconds per particle-step. Compression: measured at several sizes (analysis/cost/
  throughput.csv, kind=compression), interpolated log-log in N. Each other scene: measured on its own
  default packing (kind=<scene>) as a bare per-step cost plus a cost per record and particle, and carried to
  another N with the compression curve's shape (same engines, same collider; the Python records scale with N).
- `network_over_pwave`: the bonded network's time-step bound over the P-wave bound against rmax/rmin, read
  from finished runs (GenGeo packings: the committed uniaxial and Brazilian tables; beyond them the grown
  packings of throughput.csv).
- `GenGeoModel`: the particle count and packing time of a GenGeo packing not made yet.
- `ThreadSpeedup`: YADE's OpenMP speed-up at t threads per scene and size (analysis/cost/thread_speedup.csv).
- `FinishedRuns`: what the committed result tables of the default study say about where each scene stops
  (Brazilian plate travel at the stop, stretching strain at the stop, calving impact delay and preload time).
"""
import csv
import json
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "yade_scripts"))
from bounds import eq21_bound, pwave_bound  # noqa: E402

THROUGHPUT = os.path.join(ROOT, "analysis", "cost", "throughput.csv")
THREAD_SPEEDUP = os.path.join(ROOT, "analysis", "cost", "thread_speedup.csv")
STOP_STRAIN = os.path.join(ROOT, "analysis", "cost", "stop_strain.csv")
LIGHT_RULES = os.path.join(ROOT, "analysis", "cost", "light_rules.csv")
TABLES = os.path.join(ROOT, "results", "tables")
PACKINGS_TABLE = os.path.join(TABLES, "packings.csv")
MEASURE_COMMAND = "python -m analysis.cost.estimate --measure"
SNAKEMAKE = os.path.join(os.path.dirname(sys.executable), "snakemake")
SOLID_FRACTION = 0.6  # packing/make_packing.py TARGET_SOLID_FRACTION


def read_csv(path):
    """Rows of a CSV (lines starting with # skipped), numbers as floats."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except (TypeError, ValueError):
                pass
    return rows


def write_csv(path, rows, comment):
    fields = []
    for r in rows:
        fields += [k for k in r if k not in fields]
    with open(path + ".tmp", "w") as f:
        for line in comment:
            f.write(f"# {line}\n")
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(path + ".tmp", path)


def benchmark_tsv(path):
    """Wall seconds and max RSS (MB) of a Snakemake benchmark file's last row. The wall time is the CPU time of a
    one-thread job alone on its core; the file's cpu_time is not used: Snakemake samples it every second for 30 s,
    then every 30 s (snakemake/benchmark.py, BENCHMARK_INTERVAL), and keeps the last sample, so a 20-s job reads
    15 s (a stretching run of the default case: 18.4 s of CPU in its loop, 19.1 s wall)."""
    with open(path) as f:
        row = list(csv.DictReader(f, delimiter="\t"))[-1]
    return float(row["s"]), float(row["max_rss"])


def time_step(density, young, rmin, rmax, fraction, network_ratio=float("inf")):
    """dt = fraction x min(Eq. 21, P-wave, network bound = network_ratio x P-wave): dem.time_step's rule."""
    pwave = pwave_bound(density, young, rmin)
    return fraction * min(pwave, eq21_bound(density, young, rmin, rmax), network_ratio * pwave)


def _loglog_interp(x, xs, ys):
    """Interpolation in log x (ys linear), held constant beyond the points."""
    order = np.argsort(xs)
    return float(np.interp(math.log(x), np.log(np.asarray(xs)[order]), np.asarray(ys)[order]))


class Throughput:
    """CPU seconds per particle-step of each scene at N particles (one YADE thread)."""

    def __init__(self, path=THROUGHPUT):
        rows = read_csv(path)
        self.compression = sorted((r for r in rows if r.get("kind") == "compression"), key=lambda r: r["particles"])
        if not self.compression:
            raise SystemExit(f"{path} has no measurements: run `{MEASURE_COMMAND}` first")
        self.n = np.array([r["particles"] for r in self.compression])
        self.thr = np.array([r["particle_steps_per_cpu_s"] for r in self.compression])
        self.setup_fit = np.polyfit(self.n, [r["setup_cpu_s"] for r in self.compression], 1)
        self.mem_fit = np.polyfit(self.n, [r["max_rss_mb"] for r in self.compression], 1)
        self.slope = np.polyfit(np.log(self.n), np.log(self.thr), 1)[0]  # for sizes beyond the table
        self.grown_network = sorted((r["radius_ratio"], r["network_over_pwave"]) for r in self.compression
                                    if r["packing_kind"] == "grown")
        self.packing_rows = [r for r in rows if r.get("kind") == "packing"]
        self.scenes = {r["kind"]: r for r in rows if r.get("kind") not in ("compression", "packing")}

    def compression_rate(self, n):
        """Particle-steps per CPU second of the compression scene at size n (power law beyond the table)."""
        if n < self.n[0]:
            return float(self.thr[0] * (n / self.n[0]) ** self.slope)
        if n > self.n[-1]:
            return float(self.thr[-1] * (n / self.n[-1]) ** self.slope)
        return float(math.exp(np.interp(math.log(n), np.log(self.n), np.log(self.thr))))

    def scene_row(self, scene):
        row = self.scenes.get(scene)
        if row is None:
            raise SystemExit(f"{THROUGHPUT} has no {scene} measurement: run `{MEASURE_COMMAND}`")
        return row

    def step_cpu(self, scene, n, records_per_step):
        """CPU seconds of one step of `scene` at n particles with `records_per_step` records per step."""
        row = self.scene_row(scene)
        size_factor = self.compression_rate(row["particles"]) / self.compression_rate(n)
        bare = n / row["bare_particle_steps_per_cpu_s"] * size_factor
        return bare + records_per_step * n * row["record_cpu_s_per_particle"]

    def setup(self, n, scene="uniaxial_compression"):
        """CPU seconds besides the steps (YADE start, scene, bonds, record writing), linear in n."""
        if scene == "uniaxial_compression":
            return max(0.0, float(np.polyval(self.setup_fit, n)))
        row = self.scene_row(scene)  # the scene's measured set-up, with the compression fit's cost per particle
        return max(0.0, float(row["setup_cpu_s"] + self.setup_fit[0] * (n - row["particles"])))

    def memory_mb(self, n, scene="uniaxial_compression"):
        """Max RSS: the compression fit, or the scene's measured RSS with the compression fit's slope."""
        if scene == "uniaxial_compression":
            return float(np.polyval(self.mem_fit, n))
        row = self.scene_row(scene)
        return float(row["max_rss_mb"] + self.mem_fit[0] * (n - row["particles"]))


class ThreadSpeedup:
    """YADE's OpenMP speed-up (analysis/cost/thread_speedup.csv, `python analysis/cost/bench_threads.py`): wall seconds
    per step at one thread over those at t threads, per scene, interpolated in log N between the scene's measured
    packings and held constant beyond them. 1 at one thread, and for a scene or thread count not measured: a job that
    asks for more threads then costs t x its one-thread CPU time in core-seconds with no gain in wall time (the safe
    side for its runtime)."""

    def __init__(self, path=THREAD_SPEEDUP):
        self.rows = [r for r in read_csv(path) if r.get("speedup") == r.get("speedup")]

    def threads(self, scene):
        """The thread counts above one measured for a scene."""
        return sorted({int(r["threads"]) for r in self.rows if r["scene"] == scene and int(r["threads"]) > 1})

    def __call__(self, scene, n, threads):
        if threads <= 1:
            return 1.0
        points = sorted((r["particles"], r["speedup"]) for r in self.rows
                        if r["scene"] == scene and int(r["threads"]) == int(threads))
        if not points:
            return 1.0
        xs, ys = zip(*points)
        return _loglog_interp(n, xs, ys)


class FinishedRuns:
    """Where the default study's runs stopped, from its committed result tables (results/tables/)."""

    def __init__(self, tables=TABLES):
        self.brazilian = read_csv(os.path.join(tables, "brazilian_scaling.csv"))
        self.uniaxial = read_csv(os.path.join(tables, "uniaxial_micro_macro.csv"))
        self.stretching = read_csv(os.path.join(tables, "stretching_strength.csv"))
        self.calving = read_csv(os.path.join(tables, "calving_impact.csv"))
        # the leave-out measurement (only the calving runs' preload share is read from it): `snakemake
        # leave_out_savings`'s, else the last one kept, made with engine_model yade (results/tables/yade_model/README.md)
        steps = next(f for f in ("leave_out_steps.csv", "yade_model/leave_out_steps.csv")
                     if os.path.exists(os.path.join(tables, f)) or f.startswith("yade_model"))
        self.steps = read_csv(os.path.join(tables, steps))
        self.engines = read_csv(os.path.join(tables, "engine_comparison.csv"))
        self.sources = [os.path.relpath(os.path.join(tables, f), ROOT) for f in (
            "brazilian_scaling.csv", "uniaxial_micro_macro.csv", "stretching_strength.csv", "calving_impact.csv",
            steps, "engine_comparison.csv")]

    def esys_step_ratio(self, scene):
        """ESyS steps / YADE steps of the engine comparison's cases of a scene (engine_comparison.csv): the median
        over the cases that broke (ESyS's bonds fail sooner: compression 0.41-1.32, Brazilian 0.39-0.61), or over
        all of them when none broke (stretching: 0.88-1.04)."""
        prefix = {"uniaxial_compression": "uniaxial_", "brazilian": "brazilian_", "stretching": "stretching_"}[scene]
        cases = {}
        for r in self.engines:
            if str(r["packing"]).startswith(prefix):
                case = cases.setdefault((r["packing"], r["set_id"]), {"ratio": r["esys_steps"] / r["yade_steps"]})
                if r["quantity"] == "broke":
                    case["broke"] = str(r["esys"]) == "True"
        broke = [c["ratio"] for c in cases.values() if c.get("broke")]
        return float(np.median(broke or [c["ratio"] for c in cases.values()]))

    def network_points(self, default, grown_points=()):
        """(rmax/rmin, network bound / P-wave bound) of finished GenGeo runs, and grown points beyond them
        (`default`: config.yaml as loaded, the settings those runs had)."""
        b, u = default["brazilian"], default["uniaxial_compression"]
        young_b, points = b["young"] * b["units"]["young_to_Pa"], []
        for r in self.brazilian:
            if str(r.get("dt_limited_by", "network")) == "network":
                points.append((r["rmax_over_rmin"], r["dt_s"] / b["dt_fraction"] / pwave_bound(b["density"], young_b,
                                                                                             r["rmin_m"])))
        cylinder = default["packings"][u["packing"]]["radius_range"]
        for r in self.uniaxial:
            if r.get("dt_limited_by") == "network":
                pwave = pwave_bound(r["density_kg_m3"], r["micro_young_GPa"] * 1e9, cylinder[0])
                points.append((cylinder[1] / cylinder[0], r["dt_s"] / u["dt_fraction"] / pwave))
        top = max((x for x, _ in points), default=0.0)
        return points + [(x, y) for x, y in grown_points if x > top]


def network_over_pwave(points, radius_ratio):
    """The network bound / P-wave bound at rmax/rmin (median at each measured ratio, interpolated in log)."""
    by_ratio = {}
    for x, y in points:
        by_ratio.setdefault(round(x, 2), []).append(y)
    xs = sorted(by_ratio)
    return _loglog_interp(radius_ratio, xs, [float(np.median(by_ratio[x])) for x in xs])


def packing_count(shape, dims, rmin, rmax):
    """Sphere count packing/make_packing.py aims at (its target_count)."""
    if shape == "slab":  # one layer of discs filling 0.82 of lx x ly
        mean_square = (rmax ** 3 - rmin ** 3) / (3.0 * (rmax - rmin)) if rmax > rmin else rmin ** 2
        return max(1, int(round(0.82 * dims[0] * dims[1] / (math.pi * mean_square))))
    volume = math.pi * dims[0] ** 2 * dims[1] if shape == "cylinder" else float(np.prod(dims))
    mean_cube = (rmax ** 4 - rmin ** 4) / (4.0 * (rmax - rmin)) if rmax > rmin else rmin ** 3
    return max(1, int(round(SOLID_FRACTION * volume / (4.0 / 3.0 * math.pi * mean_cube))))


def container_size(shape, dims):
    """Volume of a cylinder or box, area of a slab (lx x ly): what a GenGeo packing fills."""
    if shape == "cylinder":
        return math.pi * dims[0] ** 2 * dims[1]
    return dims[0] * dims[1] if shape == "slab" else float(np.prod(dims))


GENGEO_COUNTS = os.path.join(ROOT, "analysis", "cost", "gengeo_counts.csv")
SETTLE_TIMES = os.path.join(ROOT, "analysis", "cost", "settle_times.csv")


def settle_time(exclude=()):
    """Settling time of the calving water: the geometric mean of the settled waters made here (settle_times.csv),
    those of the `exclude`d water packings left out. Not a law: 6.9 s for the default tank (radii 0.2-0.4 m),
    3.5 s for the smoke tank, 0.75 s at the study's radii; its range is the config's [min_time_s, max_time_s]."""
    times = [r["settle_time_s"] for r in read_csv(SETTLE_TIMES) if r["water_packing_id"] not in set(exclude)]
    return float(np.exp(np.mean(np.log(times)))) if times else float("nan")


class GenGeoModel:
    """Particle count and packing time of GenGeo packings, from GenGeo packings made so far: the default study's
    (the committed results/tables/packings.csv) and every other one measured here (analysis/cost/gengeo_counts.csv,
    written by --measure from the packings under results*/ and results_check/*/). The same files on every machine.

    Count: N rmin^d / size (d = 3, or 2 for the planar slabs) against rmax/rmin, a power law fitted per
    dimension; where one dimension's packings share one ratio (the 2-D slabs: all at 2), the other dimension's
    power through its points (an assumption: left out, the study-radii slabs at ratio 4 came out 10 % and 18 %
    below their real counts). A packing measured already gives its own count.
    Time: a power of N and of insert_fails over the measured packings.
    `exclude`: packing ids left out, so that a check predicts a packing without having seen it.
    """

    def __init__(self, table=PACKINGS_TABLE, counts=GENGEO_COUNTS, exclude=()):
        from plan import config as plan_config, packings  # the table's packings are those of the default config
        default = plan_config.load()
        self.points = []
        for r in read_csv(counts):  # first: measured on this machine, as the check runs
            self.points.append({"id": r["packing_id"], "shape": r["shape"], "dims": json.loads(r["dims"]),
                                "rmin": r["rmin"], "rmax": r["rmax"], "particles": int(r["particles"]),
                                "seconds": r["seconds"], "insert_fails": int(r["insert_fails"])})
        known = {p["id"] for p in self.points}
        for r in read_csv(table):
            if r.get("packer") == "gengeo" and r["name"] in default["packings"]:
                spec = packings.resolved(default, default["packings"][r["name"]])
                if packings.packing_id(default, spec) in known:
                    continue
                self.points.append({"id": packings.packing_id(default, spec), "shape": spec["shape"],
                                    "dims": list(spec["dims"]), "rmin": spec["radius_range"][0],
                                    "rmax": spec["radius_range"][1], "particles": int(r["particles"]),
                                    "seconds": r["packing_seconds"], "insert_fails": spec["gengeo"]["insert_fails"]})
        self.points = [p for p in self.points if p["id"] not in set(exclude)]

    @staticmethod
    def _fit(xs, ys):
        if len(xs) < 2 or np.ptp(xs) < 0.1:
            return 0.0, float(np.mean(ys))
        slope, intercept = np.polyfit(xs, ys, 1)
        return float(slope), float(intercept)

    def count(self, shape, dims, rmin, rmax, insert_fails=None):
        for p in self.points:  # a packing made already: its own count
            if ((p["shape"], p["rmin"], p["rmax"]) == (shape, rmin, rmax) and np.allclose(p["dims"], dims)
                    and insert_fails in (None, p["insert_fails"])):
                return p["particles"]
        pts = [p for p in self.points if (p["shape"] == "slab") == (shape == "slab")]
        if not pts:
            return packing_count(shape, dims, rmin, rmax)  # nothing measured: the grown packer's count
        xs, ys = self._density_points(pts)
        slope, intercept = self._fit(xs, ys)
        if np.ptp(xs) < 0.1:  # one radius ratio measured: the other dimension's slope through this one's points
            others = [p for p in self.points if (p["shape"] == "slab") != (shape == "slab")]
            other_xs, other_ys = self._density_points(others)
            slope = self._fit(other_xs, other_ys)[0] if others else 0.0
            intercept = float(np.mean(ys) - slope * np.mean(xs))
        density = math.exp(intercept + slope * math.log(rmax / rmin))
        return max(1, int(round(density * container_size(shape, dims) / rmin ** (2 if shape == "slab" else 3))))

    @staticmethod
    def _density_points(pts):
        """log(rmax/rmin) and log(N rmin^d / size) of measured packings (d = 2 for slabs, else 3)."""
        return ([math.log(p["rmax"] / p["rmin"]) for p in pts],
                [math.log(p["particles"] * p["rmin"] ** (2 if p["shape"] == "slab" else 3)
                          / container_size(p["shape"], p["dims"])) for p in pts])

    def seconds(self, n, insert_fails, shape="cylinder"):
        """GenGeo's time: log t = a + b log N + c log insert_fails over the measured packings of the same dimension
        (GenGeo's 2-D packer is several times faster per particle); c = 0 while fewer than two insert_fails values
        are measured (a time at another setting is then off by their ratio)."""
        pts = [p for p in self.points if (p["shape"] == "slab") == (shape == "slab")] or self.points
        if not pts:
            return float("nan")
        x_n = np.log([p["particles"] for p in pts])
        x_f = np.log([p["insert_fails"] for p in pts])
        y = np.log([p["seconds"] for p in pts])
        columns = [np.ones_like(y)] + ([x_n] if np.ptp(x_n) > 0.1 else []) + ([x_f] if np.ptp(x_f) > 0.1 else [])
        coef = list(np.linalg.lstsq(np.column_stack(columns), y, rcond=None)[0])
        logt = coef.pop(0)
        if np.ptp(x_n) > 0.1:
            logt += coef.pop(0) * math.log(n)
        if np.ptp(x_f) > 0.1:
            logt += coef.pop(0) * math.log(insert_fails)
        return math.exp(logt)


def packing_of(path, gengeo, specs, use_file=True):
    """(particles, rmin, rmax, dims, exists) of a packing file, or, if not made yet, from its spec in the plan
    (`specs`: plan.packings.specs of the config, by packing id; the count from `gengeo` or the grown packer)."""
    if use_file and os.path.exists(path):
        import h5py
        with h5py.File(path, "r") as f:
            radii = f["radii"][()]
            dims = json.loads(f.attrs["dims"]) if "dims" in f.attrs else None
            return len(radii), float(radii.min()), float(radii.max()), dims, True
    spec = specs.get(os.path.basename(path)[:-len(".h5")])
    if spec is None:
        raise SystemExit(f"{path} is no packing of the config")
    shape, dims, (rmin, rmax) = spec["shape"], spec["dims"], spec["radius_range"]
    if spec["packer"] == "gengeo":
        n = gengeo.count(shape, dims, rmin, rmax, spec["gengeo"]["insert_fails"])
    else:
        n = packing_count(shape, dims, rmin, rmax)
    return n, rmin, rmax, list(dims), False


def settled_water_source(path):
    """The water packing a settled-water file was made from (calving_water_settled_<packing id>.h5)."""
    return os.path.join(os.path.dirname(path), os.path.basename(path).replace("calving_water_settled_", "", 1))
