"""Before submitting: the planned jobs per rule and their cost in core-hours and memory.

The command line and its printouts; the planning and pricing are analysis/cost/pricing.py's, the cost model of a job
analysis/cost/scenes.py's.

    python -m analysis.cost.estimate --config config/paper.yaml      # or: make estimate CONFIG=config/paper.yaml
    python -m analysis.cost.estimate --config config/paper.yaml --per-job
    python -m analysis.cost.estimate --config config/paper.yaml --forceall --resources   # the config's resources:
    python -m analysis.cost.estimate --config config/paper.yaml --markdown    # docs/cluster.md's paper-scale table
    python -m analysis.cost.estimate --measure [--scenes-only]       # re-measure analysis/cost/throughput.csv (YADE)
    python -m analysis.cost.estimate --packings-made                 # gengeo_counts.csv, settle_times.csv
    python -m analysis.cost.estimate --measure-light smoke           # light_rules.csv from a check case's run
    python -m analysis.cost.estimate --check [CASE ...]              # results/tables/estimate_check.csv|md
    python -m analysis.cost.estimate --calibrate-stop 'results/runs/uniaxial_compression/*.h5'
"""
import argparse
import glob
import json
import os
import shlex

from analysis.cost.model import ROOT, STOP_STRAIN, THREAD_SPEEDUP, THROUGHPUT, write_csv
from analysis.cost.pricing import SLURM_JOBS, median, summarize

FIXED_THREADS = {"packing", "tables", "calibration_step"}  # keys whose rules run one thread whatever the config says


def print_estimate(s, per_job=False):
    print(f"Planned jobs ({'all, --forceall' if s['forceall'] else 'what a run would do now'}) for "
          f"{' + '.join(s['configfiles'])}; throughput from {os.path.relpath(THROUGHPUT, ROOT)}, threads' speed-up "
          f"from {os.path.relpath(THREAD_SPEEDUP, ROOT)}:")
    header = (f"{'rule':32} {'jobs':>5} {'particles':>10} {'steps/job':>10} {'threads':>7} {'core-h':>10} "
              f"{'core-h max':>11} {'longest h':>10} {'mem MB/job':>11} {'runtime asked':>14} {'suggested':>10}")
    print(header)
    print("-" * len(header))
    for r in s["rows"]:
        print(f"{r['rule']:32} {r['jobs']:5d} {median(r['particles']):10.0f} {r['steps']:10.3g} {r['threads']:7d} "
              f"{r['core_h']:10.3g} {r['core_h_upper']:11.3g} {r['longest_h']:10.3g} {r['mem_mb']:11.0f} "
              f"{r['asked']['runtime']:10.0f} min {r['suggested']['runtime']:6d} min")
        if per_job:
            for job, e in r["items"]:
                print(f"    {job['wildcards'] or os.path.basename(job['output'].split(', ')[0]):48} "
                      f"N {e['particles']:9.0f}  steps {e.get('steps', float('nan')):10.3g}  "
                      f"core-h {e['core_s'] / 3600:8.3g} (max {e['core_s_upper'] / 3600:.3g})  "
                      f"wall h {e['wall_s'] / 3600:8.3g} at {e['threads']} threads")
    print("-" * len(header))
    print(f"{'total':32} {len(s['jobs']):5d} {'':10} {'':10} {'':7} {s['core_h']:10.3g} {s['core_h_upper']:11.3g}")
    model = s["model"]
    print(f"failure strain model (compression): {model.stop_a:.3g} (C/E)^{model.stop_b:.3g} from "
          f"{os.path.relpath(STOP_STRAIN, ROOT)}; where the other scenes stop: {', '.join(model.finished.sources)}; "
          "'core-h max' runs every job to its cap; core-h = threads x wall; "
          f"the plan on {SLURM_JOBS} Slurm jobs at a time: about {s['makespan_h']:.3g} h of wall time")
    for w in s["warnings"]:
        print("WARNING:", w)
    for rule, n in s["unmodelled"]:
        print(f"NO COST MODEL: {rule} ({n} jobs) is not in the total")


def print_resources(s):
    print("\n# resources for the config (python -m analysis.cost.estimate --resources):\nresources:")
    for key, (r, items) in s["suggestions"].items():
        longest = max(items, key=lambda item: item[1]["cpu_s"])[1]
        wall = s["model"].wall_at(longest, r["threads"])
        fields = ", ".join(f"{k}: {v}" for k, v in r.items()
                           if v is not None and not (k == "threads" and key in FIXED_THREADS))
        note = (f", {wall / 3600:.3g} h of wall at {r['threads']} threads (speed-up "
                f"{longest['cpu_s'] / wall:.2f})" if r["threads"] > 1 else "")
        print(f"  {key}: {{{fields}}}   # {len(items)} jobs, longest {longest['cpu_s'] / 3600:.3g} h of one core{note}")


def _num(x):
    """A figure of the Markdown table: thousands separated, about three significant digits."""
    if x != x:
        return "-"
    if x >= 99.5:
        return f"{x:,.0f}"
    if x >= 0.995:
        return f"{x:#.3g}"
    return f"{x:.2f}" if x >= 0.005 else "< 0.01"


def _asked(a):
    parts = [f"{a['runtime']:,.0f} min" if a["runtime"] == a["runtime"] else "profile default",
             f"{a['mem_mb']:,.0f} MB" if a["mem_mb"] == a["mem_mb"] else "profile default"]
    if a["threads"] > 1:
        parts.append(f"{a['threads']} threads")
    if a["retries"] is not None:
        parts.append(f"retries {a['retries']}")
    return ", ".join(parts)


def markdown(s):
    """The Markdown table of docs/cluster.md (section 1, paper scale) and the sentence of totals under it."""
    lines = ["| rule | jobs | particles (median) | threads | core-hours | upper bound | longest job (wall) | "
             "memory/job | resources asked |", "|---|---|---|---|---|---|---|---|---|"]
    light = [r for r in s["rows"] if r["light"]]
    for r in s["rows"]:
        if r["light"]:
            continue
        n = r["particles"]
        particles = f"{median(n):,.0f}" + (f" ({min(n):,.0f}-{max(n):,.0f})" if min(n) != max(n) else "")
        lines.append(f"| {r['rule']} | {r['jobs']} | {particles} | {r['threads']} | {_num(r['core_h'])} | "
                     f"{_num(r['core_h_upper'])} | {_num(r['longest_h'])} h | {r['mem_mb'] / 1000:.1f} GB | "
                     f"{_asked(r['asked'])} |")
    if light:
        asked = {_asked(r["asked"]) for r in light}
        lines.append(f"| tables ({len(light)} rules) | {sum(r['jobs'] for r in light)} | - | 1 | "
                     f"{_num(sum(r['core_h'] for r in light))} | {_num(sum(r['core_h_upper'] for r in light))} | "
                     f"{_num(max(r['longest_h'] for r in light))} h | {max(r['mem_mb'] for r in light) / 1000:.1f} GB | "
                     f"{'; '.join(sorted(asked))} |")
    lines.append(f"| **total** | {len(s['jobs'])} | | | **{_num(s['core_h'])}** | {_num(s['core_h_upper'])} | | | |")
    longest = max((r for r in s["rows"]), key=lambda r: r["longest_h"])
    lines += ["", f"Total {_num(s['core_h'])} core-hours (upper bound {_num(s['core_h_upper'])}); the longest job "
              f"({longest['rule']}, {longest['threads']} thread{'s' if longest['threads'] > 1 else ''}) takes "
              f"{_num(longest['longest_h'])} h of wall time; with {SLURM_JOBS} jobs at a time the whole plan takes "
              f"about {s['makespan_h']:.0f} h ({s['makespan_h'] / 24:.1f} days) of wall time (queue waits not counted)."]
    from analysis.cost.check import study_costs
    lines += ["", "Where the study gives a cost (one core; analysis/cost/check.py, study_costs):"]
    lines += [f"- {c['case']}: the study {c['study']}; here {c['estimate here']}."
              for c in study_costs(s["model"], [item for r in s["rows"] for item in r["items"]])]
    for w in s["warnings"]:
        lines.append(f"WARNING: {w}")
    for rule, n in s["unmodelled"]:
        lines.append(f"NO COST MODEL: {rule} ({n} jobs) is not in the total")
    return "\n".join(lines)


def estimate(configfiles, per_job=False, forceall=False, targets=(), extra=(), print_resources_block=False):
    """Print the estimate per rule (and per job); return (total core-h, upper core-h, rows per rule)."""
    s = summarize(configfiles, forceall=forceall, targets=targets, extra=extra)
    print_estimate(s, per_job)
    if print_resources_block:
        print_resources(s)
    return s["core_h"], s["core_h_upper"], {r["rule"]: r["items"] for r in s["rows"]}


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
    ap.add_argument("--markdown", action="store_true",
                    help="docs/cluster.md's paper-scale table: every job (--forceall), packings counted by the model "
                         "as before any run (the same on every machine)")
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
    elif a.markdown:
        print(markdown(summarize(a.config, forceall=True, targets=a.targets, use_files=False)))
    else:
        estimate(a.config, per_job=a.per_job, forceall=a.forceall, targets=a.targets, print_resources_block=a.resources)


if __name__ == "__main__":
    main()
