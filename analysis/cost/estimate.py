"""Before submitting: the planned jobs per rule and their cost in core-hours and memory.

    python -m analysis.cost.estimate --config config/paper.yaml      # or: make estimate CONFIG=config/paper.yaml
    python -m analysis.cost.estimate --config config/paper.yaml --per-job
    python -m analysis.cost.estimate --config config/paper.yaml --resources   # YAML for the config's resources:
    python -m analysis.cost.estimate --measure [--scenes-only]       # re-measure analysis/cost/throughput.csv (YADE)
    python -m analysis.cost.estimate --packings-made                 # gengeo_counts.csv, settle_times.csv
    python -m analysis.cost.estimate --measure-light smoke           # light_rules.csv from a check case's run
    python -m analysis.cost.estimate --check [CASE ...]              # results/tables/estimate_check.csv|md
    python -m analysis.cost.estimate --calibrate-stop 'results/runs/uniaxial_compression/*.h5'

The planned jobs come from Snakemake's own dry run (`snakemake --dry-run --printshellcmds`) of the
config, so every rule, wildcard, resource request and YADE command line is the workflow's own.

Cost of a job (one YADE thread: core-seconds = CPU seconds; analysis/cost/scenes.py, one model per scene):
    cpu = setup(N) + steps x (bare step cost at N + records per step x N x cost of a record per particle)
- steps: the scene's stop over its loading rate and time step, dt = dt_fraction x min(Eq. 21, P-wave, network
  bound), the network bound / P-wave bound interpolated in rmax/rmin from finished runs. Compression: the
  failure strain a (C/E)^b fitted to finished records (stop_strain.csv). Brazilian: the plate travel at the stop
  / D of the default discs. Stretching: the clamp strain at the stop per model and velocity of the default runs
  (dt also capped by max_strain_per_step). Calving: preload, free fall of the ledge height plus the break-off
  delay of the default runs, after_impact_s; the water's settling time measured on the default tank.
  The upper bound ("core-h max") takes every run to its cap (strain cap, displacement cap, max_time_s).
- throughput: measured per scene (`--measure`, analysis/cost/throughput.csv), carried to other sizes with the
  compression curve's shape; set-up and memory from the same runs.
- N: the packing file if it exists, else a GenGeo packing's count from the default study's GenGeo packings
  (results/tables/packings.csv; `model.GenGeoModel`) or the grown packer's target count.
- Rules that simulate nothing (tables, figures): their measured CPU seconds (light_rules.csv).
"""
import argparse
import glob
import json
import math
import os
import re
import shlex
import subprocess

import numpy as np

from analysis.cost.model import ROOT, SNAKEMAKE, STOP_STRAIN, THROUGHPUT, write_csv  # noqa: E402
from analysis.cost.scenes import CostModel  # noqa: E402
from plan import config as plan_config  # noqa: E402

SAFETY = 1.5  # suggested Slurm runtime = SAFETY x the longest job's expected CPU time (one core per job)
MAX_JOB_MINUTES = 1440  # longest runtime suggested for one Slurm job; longer runs checkpoint and retry


# ------------------------------------------------------------------------------------------------
# The plan: Snakemake's dry run


def planned_jobs(configfiles, targets=(), extra=(), forceall=False):
    """Jobs of a dry run: list of dicts rule, wildcards, resources, shell, benchmark, output."""
    cmd = [SNAKEMAKE, "--dry-run", "--printshellcmds", "--nocolor", "--workflow-profile", "none", *targets,
           "--configfile", *configfiles, *extra]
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


def resources_key(job, est):
    """The `resources:` key of the config that sizes a job (rules/*.smk: resources_for)."""
    if job["rule"] == "stability_run":
        return "stability_run"
    scene = est.get("scene") if est else None
    if scene is None:
        return "calibration_step" if job["rule"].startswith("calibration_") else "tables"
    scene = scene[len("esys_"):] if scene.startswith("esys_") else scene  # an ESyS run takes its YADE twin's
    return {"uniaxial_compression": "uniaxial_compression_run", "brazilian": "brazilian_run",
            "stretching": "stretching_run", "calving": "calving_run", "calving_settle": "calving_settle",
            "packing_gengeo": "packing", "packing_grown": "packing"}[scene]


def suggested_resources(items, checkpoint_minutes):
    """runtime (min), mem_mb and retries for the jobs of one resources key: SAFETY x the longest job, in one
    Slurm job of at most MAX_JOB_MINUTES if the scene checkpoints (then retries to cover the rest)."""
    longest = max(e["cpu_s"] for _, e in items) / 60.0
    need = max(10, math.ceil(SAFETY * longest))
    out = {"runtime": need, "mem_mb": max(500, int(math.ceil(1.25 * max(e["mem_mb"] for _, e in items) / 100.0) * 100))}
    if need > MAX_JOB_MINUTES and all(e.get("checkpointed") for _, e in items):
        out["runtime"] = MAX_JOB_MINUTES
        per_job = MAX_JOB_MINUTES - (checkpoint_minutes or MAX_JOB_MINUTES)  # work lost at each timeout
        out["retries"] = math.ceil(need / max(per_job, 1)) if checkpoint_minutes else None
    return out


def estimate(configfiles, per_job=False, forceall=False, targets=(), extra=(), print_resources=False):
    """Print the estimate per rule (and per job); return (total core-h, upper core-h, rows per rule)."""
    model = CostModel(configfiles)
    jobs = planned_jobs(configfiles, targets=targets, extra=extra, forceall=forceall)
    by_rule, by_key = {}, {}
    for job in jobs:
        est = model.job(job)
        by_rule.setdefault(job["rule"], []).append((job, est))
        if est:
            by_key.setdefault(resources_key(job, est), []).append((job, est))
    print(f"Planned jobs ({'all, --forceall' if forceall else 'what a run would do now'}) for "
          f"{' + '.join(configfiles)}; throughput from {os.path.relpath(THROUGHPUT, ROOT)}:")
    header = (f"{'rule':30} {'jobs':>5} {'particles':>10} {'steps/job':>10} {'core-h':>10} {'core-h max':>11} "
              f"{'longest h':>10} {'mem MB/job':>11} {'runtime asked':>14} {'suggested':>10}")
    print(header)
    print("-" * len(header))
    total = total_upper = 0.0
    warnings, unmodelled = [], []
    checkpoint = model.config["yade"].get("checkpoint_minutes", 0)
    for rule, items in by_rule.items():
        ests = [e for _, e in items if e]
        if len(ests) < len(items):
            unmodelled.append(rule)
            continue
        asked = max(j["resources"].get("runtime", float("nan")) for j, _ in items)
        mem_asked = max(j["resources"].get("mem_mb", float("nan")) for j, _ in items)
        core_h = sum(e["cpu_s"] for e in ests) / 3600.0
        core_h_upper = sum(e["cpu_s_upper"] for e in ests) / 3600.0
        longest = max(e["cpu_s"] for e in ests)
        suggested = suggested_resources(items, checkpoint)
        mem = max(e["mem_mb"] for e in ests)
        particles = _median([e["particles"] for e in ests])
        steps = _median([e.get("steps", float("nan")) for e in ests])
        total += core_h
        total_upper += core_h_upper
        print(f"{rule:30} {len(items):5d} {particles:10.0f} {steps:10.3g} {core_h:10.3g} {core_h_upper:11.3g} "
              f"{longest / 3600:10.3g} {mem:11.0f} {asked:11.0f} min {suggested['runtime']:6d} min")
        key = resources_key(items[0][0], ests[0])
        need = longest / 60.0 * SAFETY
        if asked == asked and asked < need:
            if ests[0].get("checkpointed") and checkpoint and asked < 2 * checkpoint:
                warnings.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {longest / 60:.0f} "
                                f"min of one core and a job this short saves few checkpoints (every {checkpoint} min):"
                                f" raise resources.{key}.runtime to {suggested['runtime']}"
                                + (f" with retries {suggested['retries']}" if suggested.get("retries") else ""))
            elif ests[0].get("checkpointed") and checkpoint:
                retries_needed = math.ceil(need / max(asked - checkpoint, 1)) - 1
                retries = plan_config.retries(model.config, key)
                if retries is None or retries < retries_needed:
                    warnings.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about "
                                    f"{longest / 60:.0f} min of one core; it checkpoints every {checkpoint} min and "
                                    f"resumes on a retry: set resources.{key}.retries to at least {retries_needed} "
                                    f"(now {'the profile' if retries is None else retries}) or raise the runtime")
            elif ests[0].get("checkpointed"):
                warnings.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {longest / 60:.0f} "
                                f"min: raise resources.{key}.runtime, or set yade.checkpoint_minutes and "
                                f"resources.{key}.retries (a timed-out run then resumes)")
            else:
                warnings.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {longest / 60:.0f} "
                                f"min and cannot resume after a timeout: raise resources.{key}.runtime to "
                                f"{suggested['runtime']}")
        if mem_asked == mem_asked and mem_asked < mem:
            warnings.append(f"{rule}: mem_mb {mem_asked:.0f} asked, about {mem:.0f} MB needed")
        if any(e.get("capped") for e in ests) and not rule.startswith("stability"):  # stability: max_steps is its plan
            warnings.append(f"{rule}: some runs would stop at max_steps before their stop rule")
        if per_job:
            for job, e in items:
                print(f"    {job['wildcards'] or os.path.basename(job['output'].split(', ')[0]):48} "
                      f"N {e['particles']:9.0f}  steps {e.get('steps', float('nan')):10.3g}  "
                      f"core-h {e['cpu_s'] / 3600:8.3g} (max {e['cpu_s_upper'] / 3600:.3g})")
    print("-" * len(header))
    print(f"{'total':30} {len(jobs):5d} {'':10} {'':10} {total:10.3g} {total_upper:11.3g}")
    print(f"failure strain model (compression): {model.stop_a:.3g} (C/E)^{model.stop_b:.3g} from "
          f"{os.path.relpath(STOP_STRAIN, ROOT)}; where the other scenes stop: {', '.join(model.finished.sources)}; "
          "'core-h max' runs every job to its cap")
    for w in warnings:
        print("WARNING:", w)
    for rule in unmodelled:
        print(f"NO COST MODEL: {rule} ({len(by_rule[rule])} jobs) is not in the total")
    if print_resources:
        print("\n# resources for the config (python -m analysis.cost.estimate --resources):\nresources:")
        for key, items in sorted(by_key.items()):
            r = suggested_resources(items, checkpoint)
            longest = max(e["cpu_s"] for _, e in items) / 3600.0
            fields = ", ".join(f"{k}: {v}" for k, v in r.items() if v is not None)
            print(f"  {key}: {{{fields}}}   # {len(items)} jobs, longest {longest:.3g} core-h")
    return total, total_upper, by_rule


def _median(values):
    values = [v for v in values if v == v]
    return float(np.median(values)) if values else float("nan")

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
        "Axial strain at the end of finished compression runs, for the failure-strain model (analysis/cost/scenes.py).",
        f"Made by: python -m analysis.cost.estimate --calibrate-stop {' '.join(shlex.quote(p) for p in patterns)}"])
    print(f"{len(rows)} records -> {os.path.relpath(STOP_STRAIN, ROOT)}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", nargs="+", default=["config/paper.yaml"],
                    help="config file(s) to plan, merged over config/config.yaml in turn")
    ap.add_argument("--per-job", action="store_true", help="one line per job too")
    ap.add_argument("--forceall", action="store_true", help="plan every job, as if nothing existed")
    ap.add_argument("--resources", action="store_true", help="print the resources: block the estimate suggests")
    ap.add_argument("--measure", action="store_true", help="run the benchmarks and rewrite analysis/cost/throughput.csv")
    ap.add_argument("--scenes-only", action="store_true", help="--measure: keep the compression rows, re-measure the rest")
    ap.add_argument("--only", nargs="+", metavar="SCENE", choices=["brazilian", "stretching", "calving"],
                    help="--measure: re-measure these scenes alone (calving: with its settling), keep every other row")
    ap.add_argument("--sizes", type=int, nargs="*", default=[1500, 5000, 15000, 40000],
                    help="lattice benchmark sizes (particles) for --measure")
    ap.add_argument("--params-from", metavar="RECORD",
                    help="--measure: take the compression params from this finished record instead of config.yaml")
    ap.add_argument("--packings-made", action="store_true",
                    help="gengeo_counts.csv and settle_times.csv from the packings and waters made here (no YADE)")
    ap.add_argument("--measure-light", nargs="+", metavar="CASE",
                    help="light_rules.csv from the benchmarks of these cases of estimate_check.yaml (run first)")
    ap.add_argument("--check", nargs="*", metavar="CASE",
                    help="run the cases of analysis/cost/estimate_check.yaml (all if none named) against the estimate")
    ap.add_argument("--no-run", action="store_true", help="--check: compare with what has run, run nothing")
    ap.add_argument("--calibrate-stop", nargs="+", metavar="GLOB", help="finished records -> analysis/cost/stop_strain.csv")
    ap.add_argument("targets", nargs="*", help="targets of the dry run (default: the config's default target)")
    a = ap.parse_args(argv)
    if a.calibrate_stop:
        calibrate_stop(a.calibrate_stop)
    elif a.measure:
        from analysis.cost.measure import measure
        measure(a.sizes, a.params_from, a.scenes_only, a.only)
    elif a.packings_made:
        from analysis.cost.measure import packings_made
        packings_made()
    elif a.measure_light:
        from analysis.cost.measure import measure_light
        measure_light(a.measure_light)
    elif a.check is not None:
        from analysis.cost.check import main as check
        check(a.check, run=not a.no_run)
    else:
        estimate(a.config, per_job=a.per_job, forceall=a.forceall, targets=a.targets, print_resources=a.resources)


if __name__ == "__main__":
    main()
