"""The cost of a config's planned jobs: the jobs of Snakemake's own dry run priced by the cost model, per rule and
per resources key, with the resources each key should ask for and the wall time of the whole plan.

The library behind `python -m analysis.cost.estimate` (the command line, its printouts and docs/cluster.md's table),
analysis/cost/check.py and measure.py (the estimate against real runs) and analysis/claims/cost.py (the price of one
more run of a claim's case).

The planned jobs come from Snakemake's own dry run (`snakemake --dry-run --printshellcmds`) of the
config, so every rule, wildcard, resource request, thread count and YADE command line is the workflow's own.

Cost of a job (analysis/cost/scenes.py, one model per scene), its CPU time on one thread:
    cpu = setup(N) + steps x (bare step cost at N + records per step x N x cost of a record per particle)
and at `threads` t (the config's resources.<rule>.threads): wall = setup + (cpu - setup) / speed-up(t), core-seconds
= t x wall, the speed-up YADE's measured one (analysis/cost/thread_speedup.csv, analysis/cost/bench_threads.py).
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
Resources (`suggested_resources`): runtime SAFETY x the longest job's wall time (one Slurm job of at most
MAX_JOB_MINUTES plus retries where the scene checkpoints), 1.25 x its memory, threads where they pay
(`suggested_threads`).
"""
import heapq
import math
import os
import re
import subprocess

import numpy as np

from analysis.cost.model import ROOT, SNAKEMAKE
from analysis.cost.scenes import CostModel
from plan import config as plan_config

SAFETY = 1.5  # suggested Slurm runtime = SAFETY x the longest job's expected wall time
MAX_JOB_MINUTES = 1440  # longest runtime suggested for one Slurm job; longer runs checkpoint and retry
MIN_EFFICIENCY = 0.7  # threads are suggested only at a measured speed-up of at least this x threads


def _profile_jobs(path=os.path.join(ROOT, "profiles", "slurm", "config.yaml")):
    """profiles/slurm/config.yaml's `jobs`: Slurm jobs queued or running at one time (50 if it gives none)."""
    import yaml
    try:
        with open(path) as f:
            return int((yaml.safe_load(f) or {}).get("jobs", 50))
    except OSError:
        return 50


SLURM_JOBS = _profile_jobs()
PLAN_CORES = 256  # cores of the dry run: as under a cluster executor, no rule's threads are cut to this machine's
KEY_ORDER = ["packing", "uniaxial_compression_run", "stability_run", "brazilian_run", "stretching_run", "calving_settle",
             "calving_run", "calibration_step", "tables"]  # the order of the estimate's rows (the dry run's varies)


# ------------------------------------------------------------------------------------------------
# The plan: Snakemake's dry run


def planned_jobs(configfiles, targets=(), extra=(), forceall=False):
    """Jobs of a dry run: list of dicts rule, wildcards, resources, threads, shell, benchmark, input, output."""
    cmd = [SNAKEMAKE, "--dry-run", "--printshellcmds", "--nocolor", "--workflow-profile", "none", "--cores",
           str(PLAN_CORES), *targets, "--configfile", *configfiles, *extra]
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
                   "benchmark": None, "threads": 1, "input": [], "output": None}
            jobs.append(job)
            continue
        if job is None:
            continue
        field = re.match(r"^\s+(\w+): (.*)$", line)
        if field:
            key, value = field.groups()
            if key in ("wildcards", "output"):
                job[key] = value
            elif key == "input":
                job["input"] = value.split(", ")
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


# ------------------------------------------------------------------------------------------------
# Resources: what each rule asks, what it needs


def suggested_threads(items, model):
    """Threads for the jobs of one resources key: one, unless the longest job at one thread needs more than one Slurm
    job (SAFETY x its CPU time above MAX_JOB_MINUTES: it sets the study's wall time, and a run that cannot resume
    would time out) and its scene's speed-up is measured at a thread count with an efficiency (speed-up / threads)
    of at least MIN_EFFICIENCY: then the largest such count. Never for ESyS runs (their workers are their own config)."""
    job, est = max(items, key=lambda item: item[1]["cpu_s"])
    scene = est.get("scene") or ""
    if model is None or scene.startswith("esys_") or SAFETY * est["cpu_s"] / 60.0 <= MAX_JOB_MINUTES:
        return 1
    paying = [t for t in model.speedup.threads(scene) if model.speedup(scene, est["particles"], t) / t >= MIN_EFFICIENCY]
    return max(paying, default=1)


def suggested_resources(items, checkpoint_minutes, model=None):
    """runtime (min), mem_mb, threads and retries for the jobs of one resources key: `suggested_threads`, SAFETY x
    the longest job's wall time at those threads, in one Slurm job of at most MAX_JOB_MINUTES if the scene
    checkpoints (then retries to cover the rest: SAFETY x the longest job over a job's runtime less the work lost at
    a timeout, one checkpoint interval), else in one job however long; 1.25 x the largest memory."""
    threads = suggested_threads(items, model)
    walls = [model.wall_at(e, threads) if model is not None else e["cpu_s"] for _, e in items]
    need = max(10, math.ceil(SAFETY * max(walls) / 60.0))
    out = {"runtime": need, "mem_mb": max(500, int(math.ceil(1.25 * max(e["mem_mb"] for _, e in items) / 100.0) * 100)),
           "threads": threads}
    if need > MAX_JOB_MINUTES and all(e.get("checkpointed") for _, e in items):
        out["runtime"] = MAX_JOB_MINUTES
        per_job = MAX_JOB_MINUTES - (checkpoint_minutes or MAX_JOB_MINUTES)  # work lost at each timeout
        out["retries"] = math.ceil(need / max(per_job, 1)) if checkpoint_minutes else None
    return out


def rule_warnings(rule, key, items, model, checkpoint):
    """Why a rule's jobs may not finish as the config asks: runtime below SAFETY x the longest job's wall time (at
    the threads asked; with the retries a checkpointing scene needs), memory below the largest job's, step caps."""
    ests = [e for _, e in items]
    asked = max(j["resources"].get("runtime", float("nan")) for j, _ in items)
    mem_asked = max(j["resources"].get("mem_mb", float("nan")) for j, _ in items)
    longest = max(ests, key=lambda e: e["wall_s"])
    wall = longest["wall_s"]
    at = f" at {longest['threads']} threads" if longest["threads"] > 1 else " of one core"
    need = wall / 60.0 * SAFETY
    out = []
    if asked == asked and asked < need:
        if ests[0].get("checkpointed") and checkpoint and asked < 2 * checkpoint:
            out.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {wall / 60:.0f} min{at} and "
                       f"a job this short saves few checkpoints (every {checkpoint} min): raise resources.{key}.runtime")
        elif ests[0].get("checkpointed") and checkpoint:
            retries_needed = math.ceil(need / max(asked - checkpoint, 1)) - 1
            retries = plan_config.retries(model.config, key)
            if retries is None or retries < retries_needed:
                out.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {wall / 60:.0f} min{at}; "
                           f"it checkpoints every {checkpoint} min and resumes on a retry: set resources.{key}.retries "
                           f"to at least {retries_needed} (now {'the profile' if retries is None else retries}) or "
                           "raise the runtime")
        elif ests[0].get("checkpointed"):
            out.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {wall / 60:.0f} min{at}: "
                       f"raise resources.{key}.runtime, or set yade.checkpoint_minutes and resources.{key}.retries "
                       "(a timed-out run then resumes)")
        else:
            out.append(f"{rule}: runtime {asked:.0f} min asked, the longest job needs about {wall / 60:.0f} min{at} "
                       f"and cannot resume after a timeout: raise resources.{key}.runtime to {math.ceil(need)}")
    if mem_asked == mem_asked and mem_asked < max(e["mem_mb"] for e in ests):
        out.append(f"{rule}: mem_mb {mem_asked:.0f} asked, about {max(e['mem_mb'] for e in ests):.0f} MB needed")
    if any(e.get("capped") for e in ests) and not rule.startswith("stability"):  # stability: max_steps is its plan
        out.append(f"{rule}: some runs would stop at max_steps before their stop rule")
    unpriced = sorted({e["scene"] or rule for e in ests if e["threads"] > 1 and not (e["scene"] or "").startswith("esys_")
                       and not model.speedup.threads(e["scene"])})
    if unpriced:
        out.append(f"{rule}: {longest['threads']} threads asked, but no speed-up is measured for {', '.join(unpriced)} "
                   "(analysis/cost/thread_speedup.csv): priced as one thread's wall time on every core asked")
    return out


# ------------------------------------------------------------------------------------------------
# The estimate


def summarize(configfiles, forceall=False, targets=(), extra=(), use_files=True):
    """The estimate of a config's planned jobs: a dict of rows (one per rule), warnings, the rules with no model,
    suggested resources per key, totals and the wall time of the whole plan on SLURM_JOBS Slurm jobs."""
    model = CostModel(configfiles, use_files=use_files)
    jobs = planned_jobs(configfiles, targets=targets, extra=extra, forceall=forceall)
    by_rule, by_key = {}, {}
    for job in jobs:
        est = model.job(job)
        by_rule.setdefault(job["rule"], []).append((job, est))
        if est:
            by_key.setdefault(resources_key(job, est), []).append((job, est))
    checkpoint = model.config["yade"].get("checkpoint_minutes", 0)
    rows, warnings, unmodelled = [], [], []
    for rule, items in sorted(by_rule.items(), key=lambda kv: _row_order(kv[0], kv[1])):
        items.sort(key=lambda item: item[0]["output"])
        ests = [e for _, e in items if e]
        if len(ests) < len(items):
            unmodelled.append((rule, len(items)))
            continue
        key = resources_key(items[0][0], ests[0])
        job0 = items[0][0]
        rows.append({
            "rule": rule, "key": key, "jobs": len(items), "light": ests[0].get("scene") is None,
            "particles": [e["particles"] for e in ests if e["particles"] == e["particles"]],
            "steps": median([e.get("steps", float("nan")) for e in ests]),
            "threads": max(e["threads"] for e in ests),
            "core_h": sum(e["core_s"] for e in ests) / 3600.0,
            "core_h_upper": sum(e["core_s_upper"] for e in ests) / 3600.0,
            "longest_h": max(e["wall_s"] for e in ests) / 3600.0,
            "mem_mb": max(e["mem_mb"] for e in ests),
            "asked": {"runtime": max(j["resources"].get("runtime", float("nan")) for j, _ in items),
                      "mem_mb": max(j["resources"].get("mem_mb", float("nan")) for j, _ in items),
                      "threads": job0["threads"], "retries": plan_config.retries(model.config, key)},
            "suggested": suggested_resources(items, checkpoint, model),
            "items": items})
        warnings += rule_warnings(rule, key, items, model, checkpoint)
    suggestions = {key: (suggested_resources(items, checkpoint, model), items) for key, items in sorted(by_key.items())}
    return {"configfiles": list(configfiles), "forceall": forceall, "model": model, "jobs": jobs, "rows": rows,
            "warnings": warnings, "unmodelled": unmodelled, "suggestions": suggestions, "checkpoint": checkpoint,
            "core_h": sum(r["core_h"] for r in rows), "core_h_upper": sum(r["core_h_upper"] for r in rows),
            "makespan_h": makespan([(j, e) for r in rows for j, e in r["items"]], SLURM_JOBS, checkpoint) / 3600.0}


def _row_order(rule, items):
    """Rows by resources key (KEY_ORDER), a key's own rule before the rules that reuse it, then by name."""
    est = next((e for _, e in items if e), None)
    key = resources_key(items[0][0], est) if est else "tables"
    return (KEY_ORDER.index(key) if key in KEY_ORDER else len(KEY_ORDER), rule.startswith("uncertainty_"), rule)


def slurm_wall_s(job, est, checkpoint_minutes):
    """Wall seconds of a job under Slurm: its wall time, plus, for a run longer than its runtime that resumes from
    checkpoints, up to one checkpoint interval of lost work per timeout (queue waits not counted)."""
    runtime = job["resources"].get("runtime", float("nan"))
    wall = est["wall_s"]
    if est.get("checkpointed") and checkpoint_minutes and runtime == runtime and wall > 60 * runtime:
        lost = 60 * checkpoint_minutes
        wall += lost * math.floor(wall / max(60 * runtime - lost, 1))
    return wall


def makespan(items, slots, checkpoint_minutes):
    """Wall seconds of the whole plan with `slots` jobs at a time: each job as soon as its inputs are made (the
    jobs' inputs and outputs of the dry run), the longest ready job first."""
    index = {}
    for i, (job, _) in enumerate(items):
        for path in (job["output"] or "").split(", "):
            index[path] = i
    deps = [{index[p] for p in job.get("input", []) if p in index} - {i} for i, (job, _) in enumerate(items)]
    wall = [slurm_wall_s(job, est, checkpoint_minutes) for job, est in items]
    done, running, pending, now = {}, [], set(range(len(items))), 0.0
    while pending or running:
        ready = sorted((i for i in pending if deps[i] <= done.keys()), key=lambda i: (-wall[i], items[i][0]["output"]))
        for i in ready[:slots - len(running)]:
            pending.discard(i)
            heapq.heappush(running, (now + wall[i], i))
        if not running:  # inputs made by no planned job: start them anyway
            deps = [set() for _ in deps]
            continue
        now, i = heapq.heappop(running)
        done[i] = now
    return now


def median(values):
    values = [v for v in values if v == v]
    return float(np.median(values)) if values else float("nan")
