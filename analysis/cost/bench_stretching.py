"""Benchmark: what leaving out rotations saves in the stretching scene.

    .venv/bin/python analysis/cost/bench_stretching.py [--config config/config.yaml] [--model D] [--velocity 0.01]
                                                  [--repeat 1] [--packing P.h5] [--json out.json]

Runs the same stretching run twice with the real YADE: once as the study's non-rotational bonds
(NRotBondPrms: rotations blocked, CohFrictMat momentRotationLaw=False; what the workflow runs) and
once with the rotational law (rotations free, moment law on, bonds with the bending and twisting
springs of Eq. 19 at E = normalK). Prints, per variant, the steps, the time step, the CPU time per step
of the engines (the run's CPU time minus the CPU time of the Python records), the record cost and the
whole run, and the saving from leaving out rotations. CPU time, not wall time, is compared: other
processes share the cores. The packing is the config's stretching packing under results_dir/packings
(build it with `snakemake <that file>`), or --packing.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from plan import config as plan_config, packings, stretching  # noqa: E402


def run_once(packing, params, workdir, tag):
    out = os.path.join(workdir, f"{tag}.h5")
    start = time.time()
    proc = subprocess.run(["yade", "-n", "-j1", "-x", os.path.join(ROOT, "yade_scripts", "stretching.py"),
                           "--packing", packing, "--params", json.dumps(params), "--out", out],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - start
    if proc.returncode != 0 or not os.path.exists(out):
        raise SystemExit(f"yade failed ({proc.returncode}):\n{proc.stdout[-3000:]}")
    with h5py.File(out, "r") as f:
        a = dict(f.attrs)
    steps = int(a["steps"])
    engine_cpu = float(a["cpu_seconds"]) - float(a["record_cpu_seconds"])
    return {
        "steps": steps,
        "dt": float(a["dt"]),
        "engine_ms_per_step": 1e3 * engine_cpu / steps,
        "record_cpu_s": float(a["record_cpu_seconds"]),
        "run_cpu_s": float(a["cpu_seconds"]),
        "process_wall_s": wall,
        "split_strain": float(a["split_strain"]),
        "stop_reason": str(a["stop_reason"]),
    }


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=os.path.join(ROOT, "config", "config.yaml"))
    ap.add_argument("--model", default="D")
    ap.add_argument("--velocity", type=float, default=1.0e-2, help="m/s each clamp")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--packing")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    config = plan_config.load(a.config)  # a variant (config/smoke.yaml) merged over config.yaml, as Snakemake does
    packing = a.packing or plan_config.in_root(packings.packing_file(config, config["stretching"]["packing"]))
    if not os.path.exists(packing):
        raise SystemExit(f"packing {packing} is missing: build it first, e.g. `.venv/bin/snakemake --cores 1 {packing}`")
    results = {"nrot": [], "rot": []}
    with tempfile.TemporaryDirectory() as work:
        for k in range(a.repeat):  # alternate, so that a change of machine load hits both variants
            for variant, rotations in (("nrot", False), ("rot", True)):
                params = stretching.params_for(config, a.model, a.velocity, rotations=rotations)
                results[variant].append(run_once(packing, params, work, f"{variant}{k}"))
    best = {v: min(runs, key=lambda r: r["engine_ms_per_step"]) for v, runs in results.items()}
    nrot, rot = best["nrot"], best["rot"]
    per_step = 1.0 - nrot["engine_ms_per_step"] / rot["engine_ms_per_step"]
    per_run = 1.0 - nrot["run_cpu_s"] / rot["run_cpu_s"]
    print(f"stretching benchmark: model {a.model} (normalK {config['stretching']['models'][a.model]:g}), "
          f"{1e3 * a.velocity:g} mm/s each clamp, packing {os.path.basename(packing)}, best of {a.repeat}")
    print(f"{'variant':<34}{'steps':>8}{'dt (s)':>11}{'engine ms/step':>16}{'records CPU s':>15}"
          f"{'run CPU s':>11}{'wall s':>9}{'split strain':>14}")
    for name, r in (("non-rotational (NRot, as run)", nrot), ("rotational law (moments on)", rot)):
        print(f"{name:<34}{r['steps']:>8}{r['dt']:>11.3e}{r['engine_ms_per_step']:>16.3f}{r['record_cpu_s']:>15.2f}"
              f"{r['run_cpu_s']:>11.2f}{r['process_wall_s']:>9.1f}{r['split_strain']:>14.4f}")
    print(f"saving from leaving out rotations: {100 * per_step:.1f} % of the engine CPU time per step, "
          f"{100 * per_run:.1f} % of the run's CPU time")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"model": a.model, "velocity": a.velocity, "runs": results, "saving_per_step": per_step,
                       "saving_per_run": per_run}, f, indent=1)


if __name__ == "__main__":
    main()
