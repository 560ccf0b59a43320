"""The cost of one more run of a claim's case, from the cost model (analysis/cost/) on Snakemake's own dry run.

One more seed of a case is its scene's run on a GenGeo packing of another seed: the run's core-hours plus those of
making its packing (the calving ice slab; the settled water is shared). Priced on every job of the study target
(`--forceall`) of the given config files, so that the study's scale is priced with config/paper.yaml's own packings,
time steps and stops.
"""
import re

from analysis.cost.pricing import planned_jobs
from analysis.cost.scenes import CostModel

# the run rules and how their wildcards name the seed-scatter case
RUN_CASE = {
    "uniaxial_compression_run": lambda w: w["set_id"],
    "brazilian_run": lambda w: w["run_id"],
    "stretching_run": lambda w: f"{w['model']}_v{w['vlabel']}",
    "calving_run": lambda w: w["scenario"],
}
PACKING_OPTION = re.compile(r"--(?:packing|ice) (\S+)")


def wildcards(text):
    """'case=A_v5, seed=3' -> {'case': 'A_v5', 'seed': '3'}."""
    return dict(part.split("=", 1) for part in text.split(", ") if "=" in part) if text else {}


def run_costs(configfiles):
    """{case: core-hours of one more run of the case, its packing included} for every run of the study target."""
    model = CostModel(list(configfiles))
    jobs = planned_jobs(list(configfiles), targets=["study"], forceall=True)
    estimates = [(job, model.job(job)) for job in jobs]
    packing_h = {}
    for job, est in estimates:
        if job["rule"].startswith("packing") and est:
            for path in (job["output"] or "").split(", "):
                packing_h[path] = est["core_s"] / 3600.0
    out = {}
    for job, est in estimates:
        case_of = RUN_CASE.get(job["rule"])
        if case_of is None or not est:
            continue
        packing = PACKING_OPTION.search(job["shell"] or "")
        out[case_of(wildcards(job["wildcards"]))] = (est["core_s"] / 3600.0
                                                      + (packing_h.get(packing.group(1), 0.0) if packing else 0.0))
    return out
