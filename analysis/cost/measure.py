"""`--measure`: the throughput behind the cost model (analysis/cost/throughput.csv, light_rules.csv).

    python -m analysis.cost.estimate --measure [--scenes-only]
    python -m analysis.cost.estimate --measure-light results_check/smoke

Compression (kind=compression): the real compression script, two step counts per packing (the difference
removes the set-up), on grown cylinders and simple cubic lattices up to 37,000 spheres.
Every other scene (kind=<scene>): the scene's script on the default config's own packing, three runs: s1 and
s2 steps at the scene's record interval, s2 steps with records far apart. From them: the bare per-step cost,
the cost of a record per particle, the set-up. The inputs (packings, the settled water) are made by Snakemake
under results_check/measure; the settling and the GenGeo packings are measured from their Snakemake
benchmarks there. CPU seconds from wait4 (user + sys), one YADE thread.
"""
import glob
import json
import math
import os
import subprocess
import tempfile
import time

import numpy as np

from analysis.cost.model import (GENGEO_COUNTS, LIGHT_RULES, MEASURE_COMMAND, ROOT, SETTLE_TIMES, THROUGHPUT,
                                 benchmark_tsv, read_csv, write_csv)
from plan import brazilian, calving, config as plan_config, engine_comparison, packings, stretching, uniaxial_compression

MEASURE_DIR = "results_check/measure"


def run_timed(cmd):
    """Run a command to its end; return (CPU seconds of its process tree, wall seconds, max RSS MB of its largest
    process, output). wait4: user + sys of the process and every descendant it waited for."""
    started = time.time()
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{out[-3000:]}")
    return usage.ru_utime + usage.ru_stime, time.time() - started, usage.ru_maxrss / 1024.0, out


def run_yade(args):
    """Run YADE (one thread); return (CPU seconds, max RSS MB, stdout)."""
    cpu, _, rss, out = run_timed(["yade", "-n", "-j1", "-x", *map(str, args)])
    return cpu, rss, out


def record_attrs(path):
    import h5py
    with h5py.File(path, "r") as f:
        attrs = dict(f.attrs)
        attrs["records"] = len(f["series"][list(f["series"].keys())[0]]) if "series" in f else 0
    return attrs


# ------------------------------------------------------------------------------------------------
# Compression: sizes


def lattice_packing(path, particles, radius=1.0e-3, gap=0.01):
    """A simple cubic lattice of equal spheres in a cylinder (height = 2 x diameter), 6 bonds per sphere.

    Benchmark only: it has the coordination of the grown packings (about 6 bonds within the 1.05
    detection range) and costs nothing to make, so sizes beyond what the packers make here in minutes
    can be timed.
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
        f.attrs["method"] = "simple cubic lattice (benchmark only, analysis/cost/measure.py)"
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


def time_compression(packing, params, steps, workdir):
    p = dict(params, max_steps=int(steps), strain_cap=0.5)
    out = os.path.join(workdir, "bench.h5")
    cpu, rss, _ = run_yade(["yade_scripts/uniaxial_compression.py", "--packing", packing, "--params", json.dumps(p),
                            "--out", out, "--checkpoint-minutes", "0"])
    attrs = record_attrs(out)
    os.remove(out)
    return cpu, rss, attrs


def measure_compression(sizes, params_from=None):
    """Rows kind=compression (and kind=packing for grown packings made on the way)."""
    if params_from:
        import h5py
        with h5py.File(params_from, "r") as f:
            params = json.loads(f.attrs["params"])
    else:
        merged = plan_config.load()
        params = uniaxial_compression.run_params(merged, uniaxial_compression.runs(merged)[0])
    grown = [("cylinder", ["0.01", "0.04"], ["0.001", "0.002"], "7"),       # smoke, laptop, the study's radii
             ("cylinder", ["0.025", "0.1"], ["0.0012", "0.0036"], "1"),
             ("cylinder", ["0.02", "0.06"], ["0.0003", "0.003"], "1")]
    rows, cases = [], []
    with tempfile.TemporaryDirectory() as workdir:
        for spec in grown:
            path, cpu, rss = grown_packing(*spec)
            if cpu is not None:
                a = record_attrs(path)
                n, steps = int(a["particles"]), int(a["steps"])
                rows.append({"kind": "packing", "packing_kind": "grown", "packing": os.path.basename(path),
                             "particles": n, "radius_ratio": float(spec[2][1]) / float(spec[2][0]), "steps": steps,
                             "cpu_s": cpu, "setup_cpu_s": 0.0, "particle_steps_per_cpu_s": n * steps / cpu,
                             "max_rss_mb": rss})
            cases.append(("grown", path))
        for n in sizes:
            path = os.path.join(workdir, f"lattice_{n}.h5")
            lattice_packing(path, n)
            cases.append(("lattice", path))
        import h5py
        for kind, path in cases:
            with h5py.File(path, "r") as f:
                radii = f["radii"][()]
            n, ratio = len(radii), float(radii.max() / radii.min())
            s1 = max(400, int(3e6 / n))
            cpu1, _, a1 = time_compression(path, params, s1, workdir)
            cpu2, rss, a2 = time_compression(path, params, 3 * s1, workdir)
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


# ------------------------------------------------------------------------------------------------
# The other scenes: their own default packing

# scene -> (plan module, run id of config.yaml, steps s1, params that put the records far apart)
SCENE_RUNS = {
    "brazilian": (brazilian, "brazilian_g200", 1500, {"records_per_transit": 1}),
    "stretching": (stretching, "G_v5", 1000, {"record_strain": 1.0}),
    "calving": (calving, "h3_L9", 4000, {"sample_rate_hz": 5.0}),  # steps count the preload (about 500 here)
}


REPEATS = 2


def snakemake_make(config_overrides, targets):
    """Make inputs with the workflow itself (one core) under MEASURE_DIR, config.yaml with `config_overrides`."""
    import yaml
    from analysis.cost.check import run_case
    os.makedirs(os.path.join(ROOT, MEASURE_DIR), exist_ok=True)
    case = os.path.join(ROOT, MEASURE_DIR, "case.yaml")
    with open(case, "w") as f:
        yaml.safe_dump(config_overrides, f)
    run_case(["config/config.yaml", case], targets)


def scene_inputs(scene, config, run_id):
    """Command-line input options of a scene's run, as the rules give them."""
    if scene == "calving":
        return {"ice": packings.packing_file(config, config["calving"]["ice_packing"]),
                "water": calving.water_settled(config)}
    name = run_id if scene == "brazilian" else config["stretching"]["packing"]
    return {"packing": packings.packing_file(config, name)}


def time_scene(scene, inputs, params, workdir):
    out = os.path.join(workdir, f"{scene}.h5")
    args = [f"yade_scripts/{scene}.py"]
    for k, v in inputs.items():
        args += [f"--{k}", v]
    cpu, rss, _ = run_yade(args + ["--params", json.dumps(params), "--out", out])
    attrs = record_attrs(out)
    os.remove(out)
    return cpu, rss, attrs


def measure_scenes(only=None):
    """Rows of every scene but compression; `only`: the scenes (of SCENE_RUNS, each with its own kinds, e.g. calving
    with calving_settle) re-measured alone, e.g. after one scene changed."""
    config = plan_config.load(overrides={"results_dir": MEASURE_DIR})
    scene_runs = {s: v for s, v in SCENE_RUNS.items() if only is None or s in only}
    runs = {scene: plan_module.run_params(config, run_id) for scene, (plan_module, run_id, _, _) in scene_runs.items()}
    inputs = {scene: scene_inputs(scene, config, run_id) for scene, (_, run_id, _, _) in scene_runs.items()}
    esys_packings = ({packings.packing_file(config, name) for _, _, name, _, _ in ESYS_RUNS.values()}
                     if only is None else set())
    snakemake_make({"results_dir": MEASURE_DIR}, sorted({v for i in inputs.values() for v in i.values()} | esys_packings))
    rows = []
    with tempfile.TemporaryDirectory() as workdir:
        for scene, (_, run_id, s1, sparse) in scene_runs.items():
            params = dict(runs[scene])
            if scene == "calving":  # the preload is set-up here: cut to its minimum
                params["preload"] = dict(params["preload"], max_time_s=params["preload"]["min_time_s"])
            n_runs = []
            for steps, extra in ((s1, {}), (3 * s1, {}), (3 * s1, sparse)):
                p = dict(params, max_steps=int(steps), **extra)
                # the least CPU of REPEATS runs: a neighbour on the machine only ever adds to a run's CPU time
                n_runs.append(min((time_scene(scene, inputs[scene], p, workdir) for _ in range(REPEATS)),
                                  key=lambda run: run[0]))
            rows.append(split_costs(scene, n_runs, os.path.basename(next(iter(inputs[scene].values())))))
    if only is not None:
        return rows + ([settle_row(config)] if "calving" in only else [])
    rows.append(settle_row(config))
    rows.append(gengeo_row(config))
    return rows + measure_esys(config)


# ESyS-Particle twin of a scene -> (plan.engine_comparison params function, its arguments, packing, steps s1,
# sparse records)
ESYS_RUNS = {
    "uniaxial_compression": (engine_comparison.compression_params, ("uniaxial_cylinder", "d2260_t07"),
                             "uniaxial_cylinder", 1000, {"records_per_transit": 1}),
    "brazilian": (engine_comparison.brazilian_params, ("brazilian_g200",), "brazilian_g200", 1000,
                  {"records_per_transit": 1}),
    "stretching": (engine_comparison.stretching_params, ("G_v5",), "stretching_plate", 1000, {"record_strain": 1.0}),
}


def time_esys(scene, packing, params, workdir):
    """Wall seconds (one worker, pinned with its master to one core by launch.py: core-seconds), max RSS of a rank
    (MB) and the record's attributes of one ESyS run."""
    out = os.path.join(workdir, f"esys_{scene}.h5")
    _, wall, rss, _ = run_timed([plan_config.load()["gengeo"]["python"], "esys_scripts/launch.py", "--workers", "1",
                                 "--timeout-minutes", "30", f"esys_scripts/{scene}.py", "--packing", packing,
                                 "--params", json.dumps(params), "--out", out])
    attrs = record_attrs(out)
    os.remove(out)
    return wall, rss, attrs


def measure_esys(config):
    """Rows kind=esys_<scene>: ESyS's bare cost per particle-step, per record and particle, set-up."""
    rows = []
    with tempfile.TemporaryDirectory() as workdir:
        for scene, (params_of, args, packing_name, s1, sparse) in ESYS_RUNS.items():
            params = params_of(config, *args)
            if "cohesion_Pa" in params:  # ESyS's discs and cylinders break sooner than s2: bonds that hold
                params["cohesion_Pa"] *= 1e3
            packing = packings.packing_file(config, packing_name)
            runs = []
            for steps, extra in ((s1, {}), (3 * s1, {}), (3 * s1, sparse)):
                p = dict(params, max_steps=int(steps), **extra)
                runs.append(min((time_esys(scene, packing, p, workdir) for _ in range(REPEATS)), key=lambda r: r[0]))
            rows.append(split_costs(f"esys_{scene}", runs, os.path.basename(packing)))
    return rows


def split_costs(kind, runs, packing):
    """One throughput row from three runs (s1 and s2 steps at the scene's records, s2 with records far apart)."""
    (cpu1, _, a1), (cpu2, rss, a2), (cpu3, _, a3) = runs
    n = int(a2["particles"])
    steps1, steps2, steps3 = int(a1["steps"]), int(a2["steps"]), int(a3["steps"])
    dense = (cpu2 - cpu1) / (steps2 - steps1)  # CPU s per step at the scene's records
    setup = max(0.0, cpu1 - steps1 * dense)
    sparse = (cpu3 - setup) / steps3
    rec_dense, rec_sparse = a2["records"] / steps2, a3["records"] / steps3
    record = max(0.0, (dense - sparse) / max(rec_dense - rec_sparse, 1e-12) / n)
    bare = dense - record * n * rec_dense
    row = {"kind": kind, "packing_kind": "gengeo", "packing": packing, "particles": n, "steps": steps2, "cpu_s": cpu2,
           "setup_cpu_s": setup, "particle_steps_per_cpu_s": n / dense, "bare_particle_steps_per_cpu_s": n / bare,
           "record_cpu_s_per_particle": record, "records_per_step": rec_dense, "max_rss_mb": rss}
    print(f"{kind}: {n} particles, {steps1}/{steps2} steps in {cpu1:.1f}/{cpu2:.1f} s, {cpu3:.1f} with sparse "
          f"records: {n / bare / 1e6:.3f} M particle-steps/s bare, {record * 1e6:.3f} us per record and particle, "
          f"set-up {setup:.1f} s", flush=True)
    return row


def settle_row(config):
    """The default water's settling (Snakemake benchmark and the settled file's attributes)."""
    settled = calving.water_settled(config)
    a = record_attrs(settled)
    cpu, rss = benchmark_tsv(os.path.join(ROOT, MEASURE_DIR, "benchmarks", "calving", "settle.tsv"))
    n, steps = int(a["particles"]), int(a["steps"])
    water = config["packings"][config["calving"]["water_packing"]]
    return {"kind": "calving_settle", "packing_kind": "gengeo", "packing": os.path.basename(settled), "particles": n,
            "steps": steps, "cpu_s": cpu, "setup_cpu_s": 0.0, "particle_steps_per_cpu_s": n * steps / cpu,
            "bare_particle_steps_per_cpu_s": n * steps / cpu, "record_cpu_s_per_particle": 0.0,
            "max_rss_mb": rss, "settle_time_s": float(a["settle_time_s"]), "water_height_m": water["dims"][1]}


def gengeo_row(config):
    """GenGeo's memory: max RSS against particles over the packings made under MEASURE_DIR."""
    points = []
    for path in glob.glob(os.path.join(ROOT, MEASURE_DIR, "benchmarks", "packings", "*.tsv")):
        packing = os.path.join(ROOT, MEASURE_DIR, "packings", os.path.basename(path)[:-4] + ".h5")
        if os.path.exists(packing):
            cpu, rss = benchmark_tsv(path)
            points.append((int(record_attrs(packing)["particles"]), rss, cpu))
    points.sort()
    slope = np.polyfit([p[0] for p in points], [p[1] for p in points], 1)[0] if len(points) > 1 else 0.0
    n, rss, cpu = points[-1]
    return {"kind": "packing_gengeo", "packing_kind": "gengeo", "packing": f"{len(points)} packings", "particles": n,
            "cpu_s": cpu, "max_rss_mb": rss, "rss_mb_per_particle": max(0.0, float(slope))}


def packings_made():
    """gengeo_counts.csv and settle_times.csv: every GenGeo packing and settled water made here (under results*/
    and results_check/*/), for the cost model's counts, packing times and settling times."""
    import h5py
    found = sorted(glob.glob(os.path.join(ROOT, "results*", "packings", "*.h5"))
                   + glob.glob(os.path.join(ROOT, "results_check", "*", "packings", "*.h5")))
    counts, settles = {}, {}
    for path in found:
        name, made_in = os.path.basename(path)[:-3], os.path.relpath(os.path.dirname(os.path.dirname(path)), ROOT)
        with h5py.File(path, "r") as f:
            a = dict(f.attrs)
        if name.startswith("gengeo_"):
            rmin, rmax = json.loads(a["radius_range_requested"])
            counts[name] = {"packing_id": name, "shape": str(a["shape"]), "dims": str(a["dims"]), "rmin": rmin,
                            "rmax": rmax, "insert_fails": int(a["insert_fails"]), "particles": int(a["particles"]),
                            "seconds": float(a["wall_seconds"]), "made_in": made_in}
        elif name.startswith("calving_water_settled_") and a.get("status") == "ok":
            settles[name] = {"water_packing_id": name[len("calving_water_settled_"):], "particles": int(a["particles"]),
                             "steps": int(a["steps"]), "settle_time_s": float(a["settle_time_s"]), "made_in": made_in}
    stamp = f"({time.strftime('%Y-%m-%d')})"
    write_csv(GENGEO_COUNTS, list(counts.values()), [
        "GenGeo packings made on this machine (the cost model's particle counts and packing times besides",
        f"results/tables/packings.csv). Made by: python -m analysis.cost.estimate --packings-made {stamp};",
        "seconds: GenGeo's wall time (one thread)."])
    write_csv(SETTLE_TIMES, list(settles.values()), [
        "Settled calving waters made on this machine: simulated time to rest (the cost model's settling time).",
        f"Made by: python -m analysis.cost.estimate --packings-made {stamp}"])
    print(f"{len(counts)} GenGeo packings -> {os.path.relpath(GENGEO_COUNTS, ROOT)}, "
          f"{len(settles)} settled waters -> {os.path.relpath(SETTLE_TIMES, ROOT)}")


def measure(sizes, params_from=None, scenes_only=False, only=None):
    started = time.time()
    if only:
        new = measure_scenes(set(only))
        kinds = {r["kind"] for r in new}
        rows = [r for r in read_csv(THROUGHPUT) if r["kind"] not in kinds]
        with open(THROUGHPUT) as f:
            head = [line[2:].rstrip("\n") for line in f if line.startswith("#")]
        write_csv(THROUGHPUT, rows + new, head + [
            f"Rows {', '.join(sorted(kinds))} re-measured alone: {MEASURE_COMMAND} --only {' '.join(only)}  "
            f"({time.strftime('%Y-%m-%d')}, {os.uname().nodename}, {time.time() - started:.0f} s)"])
        print(f"wrote {os.path.relpath(THROUGHPUT, ROOT)} ({', '.join(sorted(kinds))} re-measured)")
        packings_made()
        return
    if scenes_only:
        rows = [r for r in read_csv(THROUGHPUT) if r["kind"] in ("compression", "packing")]
        with open(THROUGHPUT) as f:
            made = [line[2:].strip() for line in f if line.startswith(("# Made by:", "# compression rows"))]
        params_note = "Compression rows kept from: " + (made[-1] if made else "an earlier measurement") + "."
    else:
        rows, params = measure_compression(sizes, params_from)
        params_note = (f"Compression params: set {params.get('set_id')} ({params_from or 'config/config.yaml'}), "
                       "max_steps as below, strain_cap 0.5.")
    rows += measure_scenes()
    write_csv(THROUGHPUT, rows, [
        "Measured cost of the scene scripts (yade -j1) and of the packers on this machine; the cost model's input.",
        f"Made by: {MEASURE_COMMAND}" + (" --scenes-only" if scenes_only else f" --sizes {' '.join(map(str, sizes))}")
        + (f" --params-from {params_from}" if params_from else "")
        + f"  ({time.strftime('%Y-%m-%d')}, {os.uname().nodename}, {time.time() - started:.0f} s)",
        params_note + " CPU seconds from wait4 (user+sys).",
        "kind=compression: two runs of steps1 < steps (the row's steps) per packing; throughput = particles x "
        "extra steps / extra CPU s; setup_cpu_s = what the shorter run spent besides its steps.",
        "kind=brazilian|stretching|calving: the scene on config.yaml's packing (analysis/cost/measure.py SCENE_RUNS),"
        " two step counts plus one with records far apart: bare throughput, CPU s per record and particle.",
        "kind=esys_<scene>: the same for the ESyS-Particle twin (ESYS_RUNS; launch.py, one worker: wall seconds of"
        " one core), bonds 1000 x stronger so that no run ends before its steps; max_rss_mb: one rank.",
        "kind=calving_settle, packing_gengeo: from the Snakemake benchmarks of those jobs under " + MEASURE_DIR + ".",
        "kind=packing: one make_packing.py run (its steps and CPU seconds).",
        "network_over_pwave: the bonded network's time-step bound over the P-wave bound (record attributes)."])
    print(f"wrote {os.path.relpath(THROUGHPUT, ROOT)}")
    packings_made()


def measure_light(case_names):
    """CPU seconds and RSS of the rules that simulate nothing, from the Snakemake benchmarks of check cases
    that have run (analysis/cost/estimate_check.yaml; each case's own dry run names its benchmark files)."""
    from analysis.cost.check import case_config, cases, measured
    from analysis.cost.pricing import planned_jobs
    from analysis.cost.scenes import scene_of
    rows = {}
    for name, case in cases(case_names).items():
        configfiles, targets = case_config(name, case)
        for job in planned_jobs(configfiles, targets=targets, forceall=True):
            if scene_of(job) is not None or not job["benchmark"]:
                continue
            real = measured(job)
            if real["cpu_s"] != real["cpu_s"]:
                continue
            old = rows.get(job["rule"], {"rule": job["rule"], "cpu_s": 0.0, "max_rss_mb": 0.0, "source": []})
            rows[job["rule"]] = {"rule": job["rule"], "cpu_s": max(old["cpu_s"], real["cpu_s"]),
                                 "max_rss_mb": max(old["max_rss_mb"], real["max_rss_mb"]),
                                 "source": old["source"] + [job["benchmark"]]}
    if not rows:
        raise SystemExit(f"no finished benchmarks of table rules in the cases {case_names}: run --check on them first")
    out = [dict(r, source=" ".join(r["source"])) for r in sorted(rows.values(), key=lambda r: r["rule"])]
    write_csv(LIGHT_RULES, out, [
        "CPU seconds and max RSS (MB) of the rules that simulate nothing (tables, figures, audits): the largest over",
        "the Snakemake benchmarks named in `source`. Made by: python -m analysis.cost.estimate --measure-light "
        f"{' '.join(case_names)}  ({time.strftime('%Y-%m-%d')})"])
    print(f"{len(out)} rules -> {os.path.relpath(LIGHT_RULES, ROOT)}")
