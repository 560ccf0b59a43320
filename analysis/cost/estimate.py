"""Before submitting: the planned jobs per rule and their cost in core-hours and memory.

    python -m analysis.cost.estimate --config config/paper.yaml      # or: make estimate CONFIG=config/paper.yaml
    python -m analysis.cost.estimate --config config/paper.yaml --per-job
    python -m analysis.cost.estimate --measure                       # re-measure analysis/cost/throughput.csv (YADE)
    python -m analysis.cost.estimate --calibrate-stop 'results/runs/uniaxial_compression/*.h5'

The planned jobs come from Snakemake's own dry run (`snakemake --dry-run --printshellcmds`) of the
config, so every rule, wildcard, resource request and YADE command line is the workflow's own.

Cost model of a compression run (one YADE thread: core-seconds = CPU seconds):
    cpu = setup(N) + steps * N / throughput(N)
- throughput(N): particle-steps per CPU second at the run's size N, interpolated (log-log) in
  analysis/cost/throughput.csv, which `--measure` fills by running the real compression script for two
  step counts on each benchmark packing (the difference removes the set-up); setup(N) is fitted
  (linear in N) from the same runs. CPU time, not wall time, so that other jobs on the machine do not
  inflate the figures.
- steps = strain_stop * H / (2 v dt): v = (v/c) sqrt(E/rho) with v/c as the scene computes it,
  dt = dt_fraction * min(Eq. 21, P-wave, network bound); the network bound / P-wave ratio is
  interpolated in the radius ratio rmax/rmin from the grown packings of throughput.csv.
- strain_stop: the failure strain a (C/E)^b fitted to finished records (analysis/cost/stop_strain.csv,
  `--calibrate-stop`), at most strain_cap; the upper bound takes every run to strain_cap (or max_steps).
- N: the packing file if it exists, else an estimate: a grown packing's own target count (uniform radii by
  number filling a solid fraction of 0.6: packing/make_packing.py, target_count); a GenGeo packing's count
  from the GenGeo packings measured so far (`GenGeoModel`: N rmin^3 / V, or N rmin^2 / A for slabs, fitted
  as a power of rmax/rmin: GenGeo fills the voids with small spheres, so the count grows steeply with the
  ratio), and its packing time as a power of N from the same packings.
- memory: max RSS fitted linear in N over the benchmark runs.
Packing jobs use the same throughput scaled by the measured packing/compression cost ratio (rough).
Rules without a model use a finished run's Snakemake benchmark file of the same job, if there is one.
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from plan import config as plan_config, packings, uniaxial_compression  # noqa: E402
THROUGHPUT = os.path.join(ROOT, "analysis", "cost", "throughput.csv")
STOP_STRAIN = os.path.join(ROOT, "analysis", "cost", "stop_strain.csv")
SNAKEMAKE = os.path.join(os.path.dirname(sys.executable), "snakemake")
MEASURE_COMMAND = "python -m analysis.cost.estimate --measure"
SAFETY = 1.5  # suggested Slurm runtime = SAFETY x expected wall time (one core per job)
SOLID_FRACTION = 0.6  # packing/make_packing.py TARGET_SOLID_FRACTION


# ------------------------------------------------------------------------------------------------
# The plan: Snakemake's dry run


def planned_jobs(config, extra=(), forceall=False):
    """Jobs of a dry run: list of dicts rule, wildcards, resources, shell, benchmark, output."""
    cmd = [SNAKEMAKE, "--dry-run", "--printshellcmds", "--nocolor", "--workflow-profile", "none",
           "--configfile", config, *extra]
    if forceall:
        cmd.append("--forceall")
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"snakemake dry run failed:\n{proc.stdout[-4000:]}")
    jobs, job = [], None
    for line in proc.stdout.splitlines():
        m = re.match(r"^(local)?rule (\w+):$", line)
        if m:
            job = {"rule": m.group(2), "local": bool(m.group(1)), "wildcards": "", "resources": {}, "shell": None,
                   "benchmark": None, "threads": 1, "output": None}
            jobs.append(job)
            continue
        if job is None:
            continue
        field = re.match(r"^\s+(\w+): (.*)$", line)
        if field:
            key, value = field.groups()
            if key in ("wildcards", "output"):
                job[key] = value
            elif key == "benchmark":
                job["benchmark"] = value
            elif key == "threads":
                job["threads"] = int(value)
            elif key == "resources":
                for item in value.split(", "):
                    name, _, v = item.partition("=")
                    try:
                        job["resources"][name] = float(v)
                    except ValueError:
                        job["resources"][name] = v
        elif line.startswith("Shell command: "):
            job["shell"] = line[len("Shell command: "):]
    return [j for j in jobs if j["output"]]  # target rules (all, tables) have inputs only


def shell_options(shell):
    """--option value pairs of a job's command line (up to the first redirection)."""
    words = shlex.split(shell.split(" > ")[0])
    options, key = {}, None
    for w in words:
        if w.startswith("--"):
            key = w[2:]
            options[key] = []
        elif key is not None:
            options[key].append(w)
    return {k: v[0] if len(v) == 1 else v for k, v in options.items()}


# ------------------------------------------------------------------------------------------------
# Measured tables


def read_csv(path):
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
    with open(path + ".tmp", "w") as f:
        for line in comment:
            f.write(f"# {line}\n")
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(path + ".tmp", path)


class Model:
    """The measured throughput, set-up, memory, network-bound and failure-strain tables, as functions."""

    def __init__(self):
        self.rows = [r for r in read_csv(THROUGHPUT) if r.get("kind") == "compression"]
        if not self.rows:
            raise SystemExit(f"{THROUGHPUT} has no measurements: run `{MEASURE_COMMAND}` first")
        n = np.array([r["particles"] for r in self.rows])
        order = np.argsort(n)
        self.n = n[order]
        self.thr = np.array([r["particle_steps_per_cpu_s"] for r in self.rows])[order]
        self.setup_fit = np.polyfit(self.n, [self.rows[i]["setup_cpu_s"] for i in order], 1)
        self.mem_fit = np.polyfit(self.n, [self.rows[i]["max_rss_mb"] for i in order], 1)
        self.slope = np.polyfit(np.log(self.n), np.log(self.thr), 1)[0]  # for sizes beyond the table
        grown = [r for r in self.rows if r["packing_kind"] == "grown"]
        self.net = sorted((r["radius_ratio"], r["network_over_pwave"]) for r in grown)
        self.gengeo = GenGeoModel()
        packing = [r for r in read_csv(THROUGHPUT) if r.get("kind") == "packing"]
        self.packing_rows = packing
        stops = read_csv(STOP_STRAIN)
        failed = [r for r in stops if str(r["stop_reason"]).startswith("failure")]
        if len(failed) >= 2:
            x = np.log([r["cohesion_over_young"] for r in failed])
            y = np.log([r["strain_stop"] for r in failed])
            self.stop_b, log_a = np.polyfit(x, y, 1)
            self.stop_a = math.exp(log_a)
        else:
            self.stop_a = self.stop_b = None

    def throughput(self, n):
        """Particle-steps per CPU second at size n (log-log interpolation; power law beyond the table)."""
        ln = math.log(n)
        if n < self.n[0]:
            return float(self.thr[0] * (n / self.n[0]) ** self.slope)
        if n > self.n[-1]:
            return float(self.thr[-1] * (n / self.n[-1]) ** self.slope)
        return float(math.exp(np.interp(ln, np.log(self.n), np.log(self.thr))))

    def setup(self, n):
        return max(0.0, float(np.polyval(self.setup_fit, n)))

    def memory_mb(self, n):
        return float(np.polyval(self.mem_fit, n))

    def network_over_pwave(self, radius_ratio):
        xs = [math.log(x) for x, _ in self.net]
        ys = [y for _, y in self.net]
        return float(np.interp(math.log(radius_ratio), xs, ys))

    def strain_stop(self, cohesion_over_young, cap):
        if self.stop_a is None:
            return cap
        return min(cap, self.stop_a * cohesion_over_young ** self.stop_b)

    def packing_cpu(self, n):
        """CPU seconds of growing a packing of n spheres (steps and per-step cost from measured packings)."""
        if not self.packing_rows:
            return float("nan")
        ratio = np.mean([r["particle_steps_per_cpu_s"] / self.throughput(r["particles"]) for r in self.packing_rows])
        sizes = [r["particles"] for r in self.packing_rows]
        steps = [r["steps"] for r in self.packing_rows]
        exponent = np.clip(np.polyfit(np.log(sizes), np.log(steps), 1)[0], 0.0, 1.0) if len(set(sizes)) > 1 else 0.0
        steps_n = steps[int(np.argmax(sizes))] * (n / max(sizes)) ** exponent  # growth steps rise slowly with n
        return steps_n * n / (ratio * self.throughput(n))


def packing_count(shape, dims, rmin, rmax):
    """Sphere count packing/make_packing.py aims at (its target_count)."""
    if shape == "slab":  # one layer of discs filling 0.82 of lx x ly
        mean_square = (rmax ** 3 - rmin ** 3) / (3.0 * (rmax - rmin)) if rmax > rmin else rmin ** 2
        return max(1, int(round(0.82 * dims[0] * dims[1] / (math.pi * mean_square))))
    volume = math.pi * dims[0] ** 2 * dims[1] if shape == "cylinder" else float(np.prod(dims))
    mean_cube = (rmax ** 4 - rmin ** 4) / (4.0 * (rmax - rmin)) if rmax > rmin else rmin ** 3
    return max(1, int(round(SOLID_FRACTION * volume / (4.0 / 3.0 * math.pi * mean_cube))))


PACKINGS_TABLE = os.path.join(ROOT, "results", "tables", "packings.csv")


def container_size(shape, dims):
    """Volume of a cylinder or box, area of a slab (lx x ly): what a GenGeo packing fills."""
    if shape == "cylinder":
        return math.pi * dims[0] ** 2 * dims[1]
    return dims[0] * dims[1] if shape == "slab" else float(np.prod(dims))


class GenGeoModel:
    """Particle count and packing time of GenGeo packings, from the GenGeo packings measured so far.

    Points: every GenGeo packing file under results*/packings (its attributes), else the committed
    results/tables/packings.csv. Count: N rmin^d / size (d = 3, or 2 for the planar slabs) against
    rmax/rmin, a power law fitted per dimension (rough beyond the measured ratios and sizes: the wall
    layer weighs less in a larger container). Time: a power of N over the packings of the same
    insert_fails (all packings if fewer than two share it).
    """

    def __init__(self):
        self.points = []
        for path in glob.glob(os.path.join(ROOT, "results*", "packings", "gengeo_*.h5")):
            try:
                import h5py
                with h5py.File(path, "r") as f:
                    a = dict(f.attrs)
                self.points.append({"shape": str(a["shape"]), "dims": json.loads(a["dims"]),
                                    "rmin": json.loads(a["radius_range_requested"])[0],
                                    "rmax": json.loads(a["radius_range_requested"])[1],
                                    "particles": int(a["particles"]), "seconds": float(a["wall_seconds"]),
                                    "insert_fails": int(a["insert_fails"])})
            except (OSError, KeyError, ValueError):
                continue
        if not self.points and os.path.exists(PACKINGS_TABLE):
            for r in read_csv(PACKINGS_TABLE):
                if r.get("packer") == "gengeo":
                    self.points.append({"shape": r["shape"], "dims": [float(d) for d in str(r["dims_m"]).split(" x ")],
                                        "rmin": r["r_min_m"], "rmax": r["r_max_m"], "particles": int(r["particles"]),
                                        "seconds": r["packing_seconds"], "insert_fails": None})

    @staticmethod
    def _fit(xs, ys):
        if len(set(xs)) < 2:
            return 0.0, float(np.mean(ys))
        slope, intercept = np.polyfit(xs, ys, 1)
        return float(slope), float(intercept)

    def count(self, shape, dims, rmin, rmax):
        d = 2 if shape == "slab" else 3
        pts = [p for p in self.points if (p["shape"] == "slab") == (shape == "slab")]
        if not pts:
            return packing_count(shape, dims, rmin, rmax)  # nothing measured: the grown packer's count
        slope, intercept = self._fit([math.log(p["rmax"] / p["rmin"]) for p in pts],
                                     [math.log(p["particles"] * p["rmin"] ** d / container_size(p["shape"], p["dims"]))
                                      for p in pts])
        density = math.exp(intercept + slope * math.log(rmax / rmin))
        return max(1, int(round(density * container_size(shape, dims) / rmin ** d)))

    def seconds(self, n, insert_fails):
        pts = [p for p in self.points if p["insert_fails"] == insert_fails]
        pts = pts if len(pts) >= 2 else self.points
        if not pts:
            return float("nan")
        slope, intercept = self._fit([math.log(p["particles"]) for p in pts], [math.log(p["seconds"]) for p in pts])
        return math.exp(intercept + slope * math.log(n))


def packing_of(path, gengeo, specs):
    """(particles, rmin, rmax, height, exists) of a packing file, or, if not made yet, from its spec in the plan
    (`specs`: plan.packings.specs of the config, by packing id)."""
    if os.path.exists(path):
        import h5py
        with h5py.File(path, "r") as f:
            radii = f["radii"][()]
            z = f["centres"][:, 2]
            return len(radii), float(radii.min()), float(radii.max()), float((z + radii).max() - (z - radii).min()), True
    spec = specs.get(os.path.basename(path)[:-len(".h5")])
    if spec is None:
        raise SystemExit(f"{path} is no packing of the config")
    shape, dims, (rmin, rmax) = spec["shape"], spec["dims"], spec["radius_range"]
    count = gengeo.count if spec["packer"] == "gengeo" else packing_count
    return count(shape, dims, rmin, rmax), rmin, rmax, dims[-1], False


# ------------------------------------------------------------------------------------------------
# Per-job estimates


def compression_estimate(job, model):
    o = shell_options(job["shell"])
    p = json.loads(o["params"])
    n, rmin, rmax, height, exists = packing_of(o["packing"], model.gengeo, model.specs)
    E, rho = p["young_Pa"], p["density"]
    c = math.sqrt(E / rho)
    pwave = rmin * math.sqrt(rho / E)
    eq21 = math.sqrt((4.0 / 3.0 * math.pi * rho * rmin ** 3) / (E * rmax))
    network = model.network_over_pwave(rmax / rmin) * pwave
    dt = p["dt_fraction"] * min(pwave, eq21, network)
    v_over_c = p["velocity_over_c"]
    if "velocity_per_strength" in p:  # as yade_scripts/uniaxial_compression.py computes it
        v_over_c = min(v_over_c, p["velocity_per_strength"] * p["cohesion_Pa"] / E)
    strain_per_step = 2.0 * v_over_c * c * dt / height
    ramp_strain = p.get("ramp_transits", 0) * (height / c) / dt * strain_per_step / 2.0  # ramp at half speed

    def steps(strain):
        return min(p["max_steps"], (strain + ramp_strain) / strain_per_step)

    expected = steps(model.strain_stop(p["cohesion_Pa"] / E, p["strain_cap"]))
    upper = steps(p["strain_cap"])
    per_step = n / model.throughput(n)
    return {"particles": n, "packing_exists": exists, "dt": dt, "steps": expected, "steps_upper": upper,
            "cpu_s": model.setup(n) + expected * per_step, "cpu_s_upper": model.setup(n) + upper * per_step,
            "mem_mb": model.memory_mb(n), "capped": expected >= p["max_steps"]}


def packing_estimate(job, model):
    o = shell_options(job["shell"])
    dims = [float(d) for d in (o["dims"] if isinstance(o["dims"], list) else [o["dims"]])]
    rmin, rmax = (float(r) for r in o["radius-range"])
    if job["rule"] == "packing_gengeo":
        n = model.gengeo.count(o["shape"], dims, rmin, rmax)
        cpu = model.gengeo.seconds(n, int(o["insert-fails"]))  # GenGeo runs one thread: wall = CPU
    else:
        n = packing_count(o["shape"], dims, rmin, rmax)
        cpu = model.packing_cpu(n)
    return {"particles": n, "cpu_s": cpu, "cpu_s_upper": cpu, "mem_mb": model.memory_mb(n), "steps": float("nan")}


def benchmark_estimate(job):
    """A finished run's Snakemake benchmark of the same job name, under any results directory."""
    if not job["benchmark"]:
        return None
    tail = job["benchmark"].split("/benchmarks/", 1)[-1]
    for path in sorted(glob.glob(os.path.join(ROOT, "results*", "benchmarks", tail))):
        rows = read_csv_tsv(path)
        if rows:
            return {"cpu_s": rows[-1]["cpu_time"], "cpu_s_upper": rows[-1]["cpu_time"],
                    "mem_mb": rows[-1]["max_rss"], "particles": float("nan"), "steps": float("nan"),
                    "source": os.path.relpath(path, ROOT),
                    "same_config": os.path.abspath(path) == os.path.abspath(job["benchmark"])}
    return None


def _median(values):
    values = [v for v in values if v == v]
    return float(np.median(values)) if values else float("nan")


def read_csv_tsv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    out = []
    for r in rows:
        try:
            out.append({"cpu_time": float(r["cpu_time"]), "max_rss": float(r["max_rss"])})
        except (KeyError, ValueError):
            pass
    return out


MODELS = {"uniaxial_compression_run": compression_estimate, "packing": packing_estimate,
          "packing_gengeo": packing_estimate}


def estimate(config, per_job=False, forceall=False, extra=()):
    model = Model()
    model.specs = packings.specs(plan_config.load(config))
    jobs = planned_jobs(config, extra=extra, forceall=forceall)
    by_rule = {}
    for job in jobs:
        fn = MODELS.get(job["rule"])
        est = fn(job, model) if fn and job["shell"] else benchmark_estimate(job)
        by_rule.setdefault(job["rule"], []).append((job, est))
    print(f"Planned jobs ({'all, --forceall' if forceall else 'what a run would do now'}) for {config}; "
          f"throughput from {os.path.relpath(THROUGHPUT, ROOT)}:")
    header = (f"{'rule':30} {'jobs':>5} {'particles':>10} {'steps/job':>10} {'core-h':>10} {'core-h max':>11} "
              f"{'mem MB/job':>11} {'runtime asked':>14} {'suggested':>10}")
    print(header)
    print("-" * len(header))
    total = total_upper = 0.0
    warnings = []
    any_borrowed = False
    for rule, items in by_rule.items():
        ests = [e for _, e in items if e]
        asked = max((j["resources"].get("runtime", float("nan")) for j, _ in items), default=float("nan"))
        if not ests:
            print(f"{rule:30} {len(items):5d} {'(no cost model and no finished benchmark)':>60}")
            continue
        core_h = sum(e["cpu_s"] for e in ests) / 3600.0
        core_h_upper = sum(e["cpu_s_upper"] for e in ests) / 3600.0
        longest = max(e["cpu_s"] for e in ests)
        suggested = math.ceil(SAFETY * longest / 60.0)
        mem = max(e["mem_mb"] for e in ests)
        particles = _median([e["particles"] for e in ests])
        steps = _median([e.get("steps", float("nan")) for e in ests])
        borrowed = any("source" in e and not e["same_config"] for e in ests)
        total += core_h
        total_upper += core_h_upper
        print(f"{rule:30} {len(items):5d} {particles:10.0f} {steps:10.3g} {core_h:10.3g} {core_h_upper:11.3g} "
              f"{mem:11.0f} {asked:11.0f} min {suggested:6d} min" + (" (b)" if borrowed else ""))
        any_borrowed = any_borrowed or borrowed
        if asked == asked and asked < suggested:
            warnings.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about "
                            f"{longest / 60:.0f} min: raise resources.{rule}.runtime or set yade.checkpoint_minutes "
                            "(with retries, a timed-out run resumes)")
        mem_asked = max((j["resources"].get("mem_mb", float("nan")) for j, _ in items), default=float("nan"))
        if mem_asked == mem_asked and mem_asked < mem:
            warnings.append(f"{rule}: mem_mb {mem_asked:.0f} asked, about {mem:.0f} MB needed")
        if any(e.get("capped") for e in ests):
            warnings.append(f"{rule}: some runs would stop at max_steps before failure")
        if per_job:
            for job, e in items:
                if e:
                    print(f"    {job['wildcards'] or job['rule']:40} steps {e.get('steps', float('nan')):10.3g}  "
                          f"core-h {e['cpu_s'] / 3600:8.3g} (max {e['cpu_s_upper'] / 3600:.3g})"
                          + (f"  [{e['source']}]" if "source" in e else ""))
    print("-" * len(header))
    print(f"{'total':30} {len(jobs):5d} {'':10} {'':10} {total:10.3g} {total_upper:11.3g}")
    if any_borrowed:
        print("(b): no cost model; from a finished run's Snakemake benchmark of the same job under another results "
              "directory (right only if that run had this config's sizes)")
    if model.stop_a is not None:
        print(f"failure strain model: {model.stop_a:.3g} (C/E)^{model.stop_b:.3g} "
              f"from {os.path.relpath(STOP_STRAIN, ROOT)}; 'core-h max' runs every set to its strain cap")
    print(f"throughput measured at {int(model.n[0])}-{int(model.n[-1])} particles "
          f"({model.thr[-1] / 1e6:.2f}-{model.thr[0] / 1e6:.2f} M particle-steps per CPU s)")
    for w in warnings:
        print("WARNING:", w)
    return total, total_upper


# ------------------------------------------------------------------------------------------------
# Measuring: the benchmark behind analysis/cost/throughput.csv


def run_yade(args):
    """Run YADE (one thread); return (CPU seconds, max RSS MB, stdout)."""
    proc = subprocess.Popen(["yade", "-n", "-j1", "-x", *map(str, args)], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise SystemExit(f"yade {' '.join(map(str, args))} failed:\n{out[-3000:]}")
    return usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, out


def lattice_packing(path, particles, radius=1.0e-3, gap=0.01):
    """A simple cubic lattice of equal spheres in a cylinder (height = 2 x diameter), 6 bonds per sphere.

    Benchmark only: it has the coordination of the grown packings (about 6 bonds within the 1.05
    detection range) and costs nothing to make, so sizes beyond what packing/make_packing.py grows
    here in minutes can be timed.
    """
    import h5py
    a = 2 * radius * (1 + gap)
    cyl_radius = a * (particles / (4 * math.pi)) ** (1 / 3)
    height = 4 * cyl_radius
    k = np.arange(-int(cyl_radius / a) - 1, int(cyl_radius / a) + 2)
    kz = np.arange(int((height - 2 * radius) / a) + 1)
    x, y, z = np.meshgrid(k * a, k * a, radius + kz * a, indexing="ij")
    centres = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    centres = centres[np.hypot(centres[:, 0], centres[:, 1]) <= cyl_radius - radius]
    with h5py.File(path, "w") as f:
        f["centres"] = centres
        f["radii"] = np.full(len(centres), radius)
        f.attrs["shape"] = "cylinder"
        f.attrs["dims"] = json.dumps([cyl_radius, height])
        f.attrs["particles"] = len(centres)
        f.attrs["method"] = "simple cubic lattice (benchmark only, analysis/cost/estimate.py)"
    return len(centres)


def grown_packing(shape, dims, radius_range, seed):
    """A packing from packing/make_packing.py under results/packings/ (the workflow's cache name)."""
    dims_f, (rmin, rmax) = [float(d) for d in dims], [float(r) for r in radius_range]
    name = f"{shape}_{'x'.join(f'{d:g}' for d in dims_f)}_r{rmin:g}-{rmax:g}_s{seed}.h5"
    path = os.path.join(ROOT, "results", "packings", name)
    cpu = rss = None
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        cpu, rss, _ = run_yade(["packing/make_packing.py", "--shape", shape, "--dims", *dims, "--radius-range",
                                *radius_range, "--seed", seed, "--out", path])
    return path, cpu, rss


def benchmark_params(config):
    """Params of the first compression run of `config` (a config file), as the workflow builds them."""
    merged = plan_config.load(config)
    runs = uniaxial_compression.runs(merged)
    if not runs:
        raise SystemExit(f"{config} plans no uniaxial_compression_run job")
    return uniaxial_compression.run_params(merged, runs[0])


def time_compression(packing, params, steps, workdir):
    """CPU seconds, max RSS and record attributes of a compression run stopped after about `steps` steps."""
    import h5py
    p = dict(params, max_steps=int(steps), strain_cap=0.5)
    out = os.path.join(workdir, "bench.h5")
    cpu, rss, _ = run_yade(["yade_scripts/uniaxial_compression.py", "--packing", packing, "--params", json.dumps(p),
                            "--out", out, "--checkpoint-minutes", "0"])
    with h5py.File(out, "r") as f:
        attrs = dict(f.attrs)
    os.remove(out)
    return cpu, rss, attrs


def record_params(path):
    import h5py
    with h5py.File(path, "r") as f:
        return json.loads(f.attrs["params"])


def measure(config, sizes, grown, steps_for, params_from=None):
    params = record_params(params_from) if params_from else benchmark_params(config)
    rows = []
    with tempfile.TemporaryDirectory() as workdir:
        packings = []
        for spec in grown:
            path, cpu, rss = grown_packing(*spec)
            if cpu is not None:
                import h5py
                with h5py.File(path, "r") as f:
                    n, steps = int(f.attrs["particles"]), int(f.attrs["steps"])
                rows.append({"kind": "packing", "packing_kind": "grown", "packing": os.path.basename(path),
                             "particles": n, "radius_ratio": float(spec[2][1]) / float(spec[2][0]), "steps": steps,
                             "cpu_s": cpu, "setup_cpu_s": 0.0, "particle_steps_per_cpu_s": n * steps / cpu,
                             "max_rss_mb": rss, "network_over_pwave": float("nan")})
            packings.append(("grown", path))
        for n in sizes:
            path = os.path.join(workdir, f"lattice_{n}.h5")
            lattice_packing(path, n)
            packings.append(("lattice", path))
        for kind, path in packings:
            import h5py
            with h5py.File(path, "r") as f:
                n = len(f["radii"])
                ratio = float(f["radii"][()].max() / f["radii"][()].min())
            s1, s2 = steps_for(n)
            cpu1, _, a1 = time_compression(path, params, s1, workdir)
            cpu2, rss, a2 = time_compression(path, params, s2, workdir)
            steps1, steps2 = int(a1["steps"]), int(a2["steps"])
            thr = n * (steps2 - steps1) / (cpu2 - cpu1)
            row = {"kind": "compression", "packing_kind": kind,
                   "packing": os.path.basename(path) if kind == "grown" else f"lattice_{n}",
                   "particles": n, "radius_ratio": ratio, "steps": steps2, "cpu_s": cpu2,
                   "setup_cpu_s": max(0.0, cpu1 - steps1 * n / thr), "particle_steps_per_cpu_s": thr,
                   "max_rss_mb": rss, "network_over_pwave": float(a2["dt_bound_network"] / a2["dt_bound_pwave"])}
            rows.append(row)
            print(f"{row['packing']}: {n} particles, {steps1}/{steps2} steps in {cpu1:.1f}/{cpu2:.1f} CPU s: "
                  f"{thr / 1e6:.3f} M particle-steps/s, set-up {row['setup_cpu_s']:.1f} s, {rss:.0f} MB", flush=True)
    return rows, params


def calibrate_stop(patterns):
    import h5py
    rows = []
    for pattern in patterns:
        for path in sorted(glob.glob(pattern)):
            with h5py.File(path, "r") as f:
                a = dict(f.attrs)
                if a.get("status") != "ok":
                    continue
                p = json.loads(a["params"])
                strain = f["series"]["strain_axial"][()]
            rows.append({"record": os.path.relpath(path, ROOT), "set_id": p.get("set_id", ""),
                         "particles": int(a.get("particles", 0)), "cohesion_over_young": p["cohesion_Pa"] / p["young_Pa"],
                         "strain_stop": float(strain[-1]), "steps": int(a["steps"]),
                         "stop_reason": str(a["stop_reason"])})
    if not rows:
        raise SystemExit(f"no finished records match {patterns}")
    write_csv(STOP_STRAIN, rows, [
        "Axial strain at the end of finished compression runs, for the failure-strain model of estimate_cost.py.",
        f"Made by: python -m analysis.cost.estimate --calibrate-stop {' '.join(shlex.quote(p) for p in patterns)}"])
    print(f"{len(rows)} records -> {os.path.relpath(STOP_STRAIN, ROOT)}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", default="config/paper.yaml", help="config file to plan (merged over config.yaml)")
    ap.add_argument("--per-job", action="store_true", help="one line per job too")
    ap.add_argument("--forceall", action="store_true", help="plan every job, as if nothing existed")
    ap.add_argument("--measure", action="store_true", help="run the benchmark and rewrite analysis/cost/throughput.csv")
    ap.add_argument("--sizes", type=int, nargs="*", default=[1500, 5000, 15000, 40000],
                    help="lattice benchmark sizes (particles) for --measure")
    ap.add_argument("--params-from", metavar="RECORD",
                    help="--measure: take the compression params from this finished record instead of the dry run")
    ap.add_argument("--calibrate-stop", nargs="+", metavar="GLOB", help="finished records -> analysis/cost/stop_strain.csv")
    ap.add_argument("snakemake_args", nargs="*", help="passed to the dry run (after --), e.g. --config results_dir=x")
    a = ap.parse_args(argv)
    if a.calibrate_stop:
        calibrate_stop(a.calibrate_stop)
        return
    if a.measure:
        started = time.time()
        # grown packings: the smoke and laptop cylinders and one with the study's radii 0.3-3 mm (ratio 10)
        grown = [("cylinder", ["0.01", "0.04"], ["0.001", "0.002"], "7"),
                 ("cylinder", ["0.025", "0.1"], ["0.0012", "0.0036"], "1"),
                 ("cylinder", ["0.02", "0.06"], ["0.0003", "0.003"], "1")]
        rows, params = measure("config/config.yaml", a.sizes, grown,
                               steps_for=lambda n: (max(400, int(3e6 / n)), 3 * max(400, int(3e6 / n))),
                               params_from=a.params_from)
        write_csv(THROUGHPUT, rows, [
            "Measured cost of the compression script (yade -j1) and of packing/make_packing.py on this machine.",
            f"Made by: {MEASURE_COMMAND} --sizes {' '.join(map(str, a.sizes))}"
            + (f" --params-from {a.params_from}" if a.params_from else "") + f"  ({time.strftime('%Y-%m-%d')}, "
            f"{os.uname().nodename}, {time.time() - started:.0f} s)",
            f"Compression params: set {params.get('set_id')} ({a.params_from or 'config/config.yaml'}), max_steps as "
            "below, strain_cap 0.5; CPU seconds from wait4 (user+sys).",
            "kind=compression: two runs of steps1 < steps (the row's steps) per packing; throughput = particles x "
            "extra steps / extra CPU s; setup_cpu_s = what the shorter run spent besides its steps.",
            "kind=packing: one make_packing.py run (its steps and CPU seconds).",
            "network_over_pwave: the bonded network's time-step bound over the P-wave bound (record attributes)."])
        print(f"wrote {os.path.relpath(THROUGHPUT, ROOT)}")
        return
    estimate(a.config, per_job=a.per_job, forceall=a.forceall, extra=a.snakemake_args)


if __name__ == "__main__":
    main()
