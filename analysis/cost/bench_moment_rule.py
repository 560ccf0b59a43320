"""ESyS's breaking rule with the moments in YADE (engine_model esys, MomentRule): its cost and its error (`make bench`).

    python analysis/cost/bench_moment_rule.py [--config config/config.yaml] [--repeats 2]

Per case (the default study's compression d2260_t07 on its cylinder, the Brazilian disc g200, and the smoke disc
g333 of config/smoke.yaml), full runs to the scene's own stop, one YADE thread each, one after the other:
- engine_model yade (YADE's conventions, force-only C++ rule): the cost reference;
- engine_model esys with the scheduled rule (the default) and with every bond refreshed every step (the
  reference of the rule), each also with the loading velocity x 1.0001: a perturbation far below any physical
  change, whose effect on the peak is the run's own chaotic scatter, the floor under which "the same" cannot be
  asked of two rules.
Printed: stepping-loop seconds per step (the least of `--repeats` runs) and its ratio to engine_model yade, the
peak (stress or load), its difference from the every-step run, the step at which a refresh first found a broken
bond, the refreshes per step and the late breaks (bonds found above 1 with moments more than a step old).
Asserts nothing; the figures go into docs/engine_comparison.md.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from analysis.cost.model import SNAKEMAKE  # noqa: E402
from analysis.records import read_record  # noqa: E402
from plan import brazilian, config as plan_config, packings, uniaxial_compression  # noqa: E402

CASES = (("compression d2260_t07", "config/config.yaml", "uniaxial_compression", "d2260_t07"),
         ("Brazilian g200", "config/config.yaml", "brazilian", "brazilian_g200"),
         ("Brazilian g333 (smoke)", "config/smoke.yaml", "brazilian", "brazilian_g333"))


def case_params(config_files, scene, run_id):
    config = plan_config.load(*config_files)
    if scene == "brazilian":
        return config, brazilian.run_params(config, run_id), packings.packing_file(config, run_id)
    p = uniaxial_compression.run_params(config, run_id)
    return config, p, packings.packing_file(config, config[scene]["packing"])


def ensure_packing(path, config_files):
    if not os.path.exists(os.path.join(ROOT, path)):
        args = [SNAKEMAKE, "--profile", "profiles/default", "--cores", "1", path]
        for f in config_files[1:]:
            args += ["--configfile", f]
        subprocess.run(args, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def run(scene, packing, params, out):
    subprocess.run(["yade", "-n", "-j1", "-x", f"yade_scripts/{scene}.py", "--packing", packing, "--params",
                    json.dumps(params), "--out", out], cwd=ROOT, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.STDOUT)
    r = read_record(out)
    a, s = r.attrs, r.series
    peak = float((s.stress_axial if "stress_axial" in s else s.load).max())
    loop_s, loop_steps = a.get("loop_seconds", a["wall_seconds"]), a.get("loop_steps", a["steps"])
    return {"s_per_step": loop_s / loop_steps, "peak": peak, "first_break": a.get("esys_rule_first_break_found", -1),
            "refreshes_per_step": a.get("esys_rule_refreshes", 0) / max(1, a["steps"]),
            "late": a.get("esys_rule_late_breaks", 0), "steps": a["steps"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--repeats", type=int, default=2, help="timed runs of engine_model yade and of the scheduled rule")
    parser.add_argument("--cases", type=int, nargs="+", default=list(range(len(CASES))), help="which of CASES")
    args = parser.parse_args()
    print(f"{'case':<24} {'variant':<26} {'ms/step':>8} {'x yade':>7} {'peak':>12} {'vs every':>9} "
          f"{'1st break':>9} {'refr/step':>9} {'late':>5} {'steps':>6}")
    with tempfile.TemporaryDirectory() as work:
        for label, base, scene, run_id in [CASES[k] for k in args.cases]:
            files = [args.config] + ([base] if base != "config/config.yaml" else [])
            _, p, packing = case_params(files, scene, run_id)
            ensure_packing(packing, files)
            speed = "velocity_over_c"
            variants = [("yade", dict(p, engine_model="yade"), args.repeats),
                        ("esys scheduled", dict(p, engine_model="esys"), args.repeats),
                        ("esys scheduled, v x 1.0001", dict(p, engine_model="esys", **{speed: p[speed] * 1.0001}), 1),
                        ("esys every step", dict(p, engine_model="esys", esys_rule="every_step"), 1),
                        ("esys every step, v x 1.0001", dict(p, engine_model="esys", esys_rule="every_step",
                                                             **{speed: p[speed] * 1.0001}), 1)]
            if scene == "uniaxial_compression":
                for _, params, _ in variants:   # brittle sets take v/c from velocity_per_strength
                    params["velocity_per_strength"] = p["velocity_per_strength"] * (params[speed] / p[speed])
            results = {}
            for name, params, repeats in variants:
                runs = [run(scene, packing, params, os.path.join(work, f"{run_id}_{len(results)}_{k}.h5"))
                        for k in range(repeats)]
                best = min(runs, key=lambda r: r["s_per_step"])
                results[name] = best
            ref = results["esys every step"]
            for name, r in results.items():
                print(f"{label:<24} {name:<26} {1e3 * r['s_per_step']:>8.3f} "
                      f"{r['s_per_step'] / results['yade']['s_per_step']:>7.2f} {r['peak']:>12.5g} "
                      f"{100 * (r['peak'] / ref['peak'] - 1):>8.2f}% {r['first_break']:>9} "
                      f"{r['refreshes_per_step']:>9.1f} {r['late']:>5} {r['steps']:>6}", flush=True)


if __name__ == "__main__":
    main()
