"""`--check`: the estimate against real runs (results/tables/estimate_check.csv|md).

    python -m analysis.cost.estimate --check                 # every case of analysis/cost/estimate_check.yaml
    python -m analysis.cost.estimate --check smoke default   # some of them

For each case: the estimate of its jobs is made first, as a user makes it before any run (packings counted
by the GenGeo model with the case's own packings left out of its points, not read from files); then Snakemake
runs the jobs on one core; then each job's CPU seconds (its Snakemake benchmark's wall time: one thread on a
core of its own) and its record (particles, steps) are put beside the prediction. Finished jobs are not rerun.
"""
import os
import subprocess

import numpy as np
import yaml

from analysis.cost.model import ROOT, SNAKEMAKE, TABLES, benchmark_tsv
from analysis.cost.pricing import planned_jobs
from analysis.cost.scenes import CostModel

CASES = os.path.join(ROOT, "analysis", "cost", "estimate_check.yaml")
TARGET = 0.30  # |predicted / measured - 1| on every simulating row
SHORT_S = 5.0  # jobs shorter than this are mostly YADE's or GenGeo's start-up: listed, not counted
# where the model's stop data (stop_strain.csv, the committed tables of model.FinishedRuns) come from the default
# study's own runs: on the default case (and engine_default, whose ESyS runs are engine_comparison.csv's) only the
# throughput side of these rows is out of sample
IN_SAMPLE_SCENES = {"uniaxial_compression", "brazilian", "stretching", "calving"}


def note(scene, seconds, ratio):
    if seconds == seconds and seconds < SHORT_S:
        return f"under {SHORT_S:g} s: start-up dominated, not counted"
    if scene == "calving_settle" and abs(ratio - 1.0) > TARGET:
        return "settling time: no law found (model.settle_time)"
    if scene == "packing_gengeo" and abs(ratio - 1.0) > TARGET:
        return "GenGeo's time: a power law of N and insert_fails"
    return ""


def cases(names=()):
    with open(CASES) as f:
        all_cases = yaml.safe_load(f)["cases"]
    unknown = [n for n in names if n not in all_cases]
    if unknown:
        raise SystemExit(f"unknown case(s) {unknown} in {os.path.relpath(CASES, ROOT)}: {sorted(all_cases)}")
    return {n: c for n, c in all_cases.items() if not names or n in names}


def case_config(name, case):
    """Config files of a case (the case's own overrides written to results_check/<name>/case.yaml) and targets."""
    results_dir = case["config"]["results_dir"]
    path = os.path.join(ROOT, results_dir, "case.yaml")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        yaml.safe_dump(case["config"], f)
    targets = [os.path.join(results_dir, t) for t in case.get("targets", [])]
    return [*case["configfiles"], os.path.relpath(path, ROOT)], targets


def run_case(configfiles, targets):
    """Make `targets` with the workflow itself, one job at a time, under the config files; raise on failure."""
    proc = subprocess.run([SNAKEMAKE, "--cores", "1", "--nocolor", "--workflow-profile", "none", *targets,
                           "--configfile", *configfiles], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True)
    if proc.returncode != 0:
        raise SystemExit(f"snakemake failed:\n{proc.stdout[-4000:]}")


def measured(job):
    """Seconds and max RSS of a finished job (its Snakemake benchmark's wall time: every job here is one YADE or
    GenGeo thread with a core of its own, the check running one job at a time; `model.benchmark_tsv`), particles
    and steps of its output."""
    out = {"cpu_s": float("nan"), "max_rss_mb": float("nan"), "particles": float("nan"), "steps": float("nan")}
    if job["benchmark"] and os.path.exists(os.path.join(ROOT, job["benchmark"])):
        seconds, rss = benchmark_tsv(os.path.join(ROOT, job["benchmark"]))
        out.update(cpu_s=seconds, max_rss_mb=rss)
    path = os.path.join(ROOT, job["output"].split(", ")[0])
    if path.endswith(".h5") and os.path.exists(path):
        import h5py
        with h5py.File(path, "r") as f:
            a = dict(f.attrs)
        out["particles"] = float(a.get("particles", float("nan")))
        out["steps"] = float(a.get("steps", float("nan")))
    return out


def check(names=(), run=True):
    rows, seen = [], set()
    for name, case in cases(names).items():
        configfiles, targets = case_config(name, case)
        # Snakemake's dry run lists jobs in no fixed order: sorted, so that a rerun writes the same table
        jobs = sorted(planned_jobs(configfiles, targets=targets, forceall=True),
                      key=lambda j: (j["rule"], j["wildcards"], j["output"]))
        made_here = [j["wildcards"].split("packing_id=", 1)[1] for j in jobs if j["rule"] == "packing_gengeo"]
        model = CostModel(configfiles, use_files=False, exclude_packings=made_here)  # unseen packings only
        predictions = [(job, model.job(job)) for job in jobs]
        if run:
            print(f"case {name}: running {len(jobs)} jobs (Snakemake, one core) ...", flush=True)
            run_case(configfiles, targets)
        for job, est in predictions:
            if est is None or est.get("scene") is None:
                continue  # tables: their cost is a measured constant (light_rules.csv), not a prediction
            if job["output"] in seen:
                continue  # a packing two cases share: one row
            seen.add(job["output"])
            real = measured(job)
            ratio = est["cpu_s"] / real["cpu_s"] if real["cpu_s"] > 0 else float("nan")
            in_sample = ((name == "default" and est["scene"] in IN_SAMPLE_SCENES)
                         or (name == "engine_default" and est["scene"].startswith("esys_")))
            rows.append({
                "case": name, "rule": job["rule"], "job": job["wildcards"] or os.path.basename(job["output"].split(", ")[0]),
                "scene": est["scene"], "particles_predicted": est["particles"], "particles": real["particles"],
                "steps_predicted": est.get("steps", float("nan")), "steps": real["steps"],
                "cpu_s_predicted": est["cpu_s"], "cpu_s": real["cpu_s"], "predicted_over_measured": ratio,
                "mem_mb_predicted": est["mem_mb"], "max_rss_mb": real["max_rss_mb"],
                "within_target": bool(abs(ratio - 1.0) <= TARGET) if ratio == ratio else False,
                "stop_data": "in sample" if in_sample else "out of sample",
                "note": note(est["scene"], real["cpu_s"], ratio),
            })
            print(f"  {job['rule']:28} {rows[-1]['job'][:40]:40} CPU s predicted {est['cpu_s']:9.1f} measured "
                  f"{real['cpu_s']:9.1f}  ({ratio:.2f})", flush=True)
    return rows


def study_costs(model=None, estimates=None):
    """The costs the study states (Section 4.3; Appendix A, Table A.1) and the estimate of the same case here: of
    config/paper.yaml's jobs, or of the given (job, estimate) pairs and their cost model (pricing.summarize's)."""
    if estimates is None:
        paper = ["config/paper.yaml"]
        model = CostModel(paper)
        estimates = [(j, model.job(j)) for j in planned_jobs(paper, forceall=True)]
    jobs = [(j, e) for j, e in estimates if j["rule"] in ("brazilian_run", "uniaxial_compression_run")]
    discs = [e for j, e in jobs if j["rule"] == "brazilian_run"]
    runs = [e for j, e in jobs if j["rule"] == "uniaxial_compression_run"]
    steps = float(np.median([e["steps"] for e in runs]))
    n_study = 1.0e5  # Table A.1's cylinder: "about 100 000 particles", radii 0.3-3 mm
    per_run_100k = (model.thr.setup(n_study) + steps * n_study / model.thr.compression_rate(n_study)) / 3600.0
    return [
        {"case": "Brazilian disc (Section 4.3)",
         "study": "5e4 to 2e6 particles, about 5e4 steps: 6-90 h on a 10-core workstation (60-900 core-hours)",
         "estimate here": f"{min(e['particles'] for e in discs):,}-{max(e['particles'] for e in discs):,} particles, "
                          f"{min(e['steps'] for e in discs):,.0f}-{max(e['steps'] for e in discs):,.0f} steps: "
                          f"{min(e['cpu_s'] for e in discs) / 3600:.2g}-{max(e['cpu_s'] for e in discs) / 3600:.2g} "
                          "core-hours (one core)"},
        {"case": "uniaxial compression, Table A.1 (one core)",
         "study": "about 100,000 particles, radii 0.3-3 mm, steps not stated: 412 min (6.9 core-hours)",
         "estimate here": f"100,000 particles, {steps:,.0f} steps (the median set, SI stability bound): "
                          f"{per_run_100k:.3g} core-hours; on GenGeo's {runs[0]['particles']:,} particles of "
                          f"Appendix B's settings: {float(np.median([e['cpu_s'] for e in runs])) / 3600:.3g} "
                          "core-hours per run (median)"},
    ]


def write_tables(rows, names):
    import pandas as pd

    from analysis.tables import PROVENANCE_COLUMNS, check_tables, provenance_line, stamped
    from plan.config import load, table_provenance

    # every case's config is merged over config.yaml: its engine_model is the runs', its tier this machine's (each
    # row's own size is its case)
    made_with = table_provenance(load())
    table = os.path.join(TABLES, "estimate_check")
    df = pd.DataFrame(rows)
    old = pd.read_csv(table + ".csv") if os.path.exists(table + ".csv") and names else None
    if old is not None:  # a check of some cases replaces those cases' rows only
        check_tables([table + ".csv"], made_with)  # rows of another model are not kept
        old = old.drop(columns=[c for c in PROVENANCE_COLUMNS if c in old])
        df = pd.concat([old[~old["case"].isin(df["case"].unique())], df], ignore_index=True)
    stamped(df, made_with).to_csv(table + ".csv", index=False, float_format="%.4g")
    sim = df[df["cpu_s"] >= SHORT_S]
    within = int(sim["within_target"].sum())
    with open(table + ".md", "w") as f:
        f.write("# The cost estimate against real runs\n\n" + provenance_line(made_with) + "\n\n"
                "Made by `python -m analysis.cost.estimate --check` (cases: analysis/cost/estimate_check.yaml). "
                "Predicted: `make estimate`'s model before the run (packings counted by the GenGeo model); "
                "measured: the job's Snakemake benchmark (wall time s of a one-thread job alone on its core, i.e. its CPU "
                "time; Snakemake's sampled cpu_time reads low for short jobs) and its record. "
                f"Target: predicted CPU within {TARGET:.0%} of measured. {within} of the {len(sim)} jobs of at least "
                f"{SHORT_S:g} s within it (shorter ones are listed; their time is mostly start-up). stop_data 'in "
                "sample': the scene's stop (failure strain, plate travel, clamp strain, impact delay) comes from "
                "the default study's own runs, so on those rows only the throughput is tested.\n\n")
        f.write(df.to_markdown(index=False, floatfmt=".4g"))
        f.write("\n\n## The study's own costs beside the estimate for the same case (config/paper.yaml)\n\n")
        f.write(pd.DataFrame(study_costs()).to_markdown(index=False))
        f.write("\n")
    print(f"wrote {os.path.relpath(table, ROOT)}.csv|md: {within} of {len(sim)} jobs of {SHORT_S:g} s or more "
          f"within {TARGET:.0%}")
    return df


def main(names=(), run=True):
    rows = check(names, run)
    write_tables(rows, names)
    return rows


if __name__ == "__main__":
    import sys
    main(sys.argv[1:])
