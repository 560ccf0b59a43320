"""ESyS-Particle beside YADE (`make bench`, after analysis/benchmark.py): particle-steps per second of the
compression scene (BrittleBeam bonds in both codes) on the same GenGeo cylinder, ESyS on one and two workers, YADE
on one and two threads, and the ratios ESyS/YADE; prints, asserts nothing.

    python analysis/bench_esys.py [--config config/config.yaml] [--steps 10000] [--packing NAME]

The packing is the config's `uniaxial_compression.packing` (a GenGeo cylinder) or NAME of its `packings`, made with packing/gengeo_packing.py
under results/benchmarks/packings/ if missing. Both engines run the scene with strong bonds (elastic throughout)
for a fixed number of steps; the rate is particles x steps / the stepping loop's seconds of each record.
ESyS with two workers splits the cylinder along its axis (mpiDimList [1, 1, 2]). ESyS runs through
esys_scripts/launch.py, as in the workflow: W workers on W cores, the master sharing the first (its MPI wait
yields instead of spinning), so "1 worker" and "1 thread" both mean one core.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
from analysis.records import read_record  # noqa: E402

SET = {"set_id": "bench", "density": 2260.0, "young_Pa": 1e11, "poisson": 0.25, "cohesion_Pa": 1e10,
       "tan_angle": 1.0, "seed": 1}  # strong bonds: elastic throughout the capped run


def gengeo_packing(config, name):
    spec = config["packings"][name]
    g = {**config["gengeo"]["defaults"], **spec.get("gengeo", {})}
    name = (f"esys_bench_{'x'.join(map(str, spec['dims']))}_{spec['radius_range'][0]}-{spec['radius_range'][1]}"
            f"_s{spec['seed']}_f{g['insert_fails']}")
    path = os.path.join(ROOT, "results", "benchmarks", "packings", name + ".h5")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run([config["gengeo"]["python"], "packing/gengeo_packing.py", "--shape", "cylinder",
                        "--dims", *map(str, spec["dims"]), "--radius-range", *map(str, spec["radius_range"]),
                        "--seed", str(spec["seed"]), "--insert-fails", str(g["insert_fails"]),
                        "--max-iter", str(g["max_iter"]), "--tolerance", str(g["tolerance"]),
                        "--bond-tolerance", str(g["bond_tolerance"]), "--length-unit", str(g["length_unit"]),
                        "--out", path], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return path


def params(config, steps, workers):
    scene = config["uniaxial_compression"]
    p = {k: scene[k] for k in scene if k not in ("packing", "parameter_sets", "sets", "units")}
    esys = config["engine_comparison"]["esys"]
    p.update(SET)
    p.update({"max_steps": steps, "strain_cap": 0.5, "esys_workers": workers, "esys_viscosity": esys["viscosity"],
              "esys_static_mu": esys["static_mu"]})
    return json.dumps(p)


def rate(out):
    a = read_record(out).attrs
    return a["particles"], a["loop_steps"], a["particles"] * a["loop_steps"] / a["loop_seconds"] / 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--steps", type=int, default=10000)
    parser.add_argument("--packing", help="a GenGeo cylinder of the config's packings (default: the compression's)")
    args = parser.parse_args()
    with open(os.path.join(ROOT, args.config)) as f:
        config = yaml.safe_load(f)
    packing = gengeo_packing(config, args.packing or config["uniaxial_compression"]["packing"])
    print(f"# compression scene on {os.path.basename(packing)}, {args.steps} steps, Mps/s = 1e6 particle-steps/s")
    print(f"{'engine':>14} {'particles':>9} {'steps':>6} {'Mps/s':>7}")
    with tempfile.TemporaryDirectory() as work:
        results = {}
        for workers in (1, 2):
            out = os.path.join(work, f"esys{workers}.h5")
            cmd = [sys.executable, "esys_scripts/launch.py", "--workers", str(workers), "--timeout-minutes", "30",
                   "esys_scripts/uniaxial_compression.py", "--packing", packing,
                   "--params", params(config, args.steps, workers), "--out", out]
            proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if proc.returncode != 0:
                raise SystemExit(f"ESyS failed:\n{proc.stdout[-3000:]}")
            results[f"ESyS {workers} worker{'s' * (workers > 1)}"] = rate(out)
        for threads in (1, 2):
            out = os.path.join(work, f"yade{threads}.h5")
            proc = subprocess.run(["yade", "-n", f"-j{threads}", "-x", "yade_scripts/uniaxial_compression.py",
                                   "--packing", packing, "--params", params(config, args.steps, 1), "--out", out],
                                  cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if proc.returncode != 0:
                raise SystemExit(f"YADE failed:\n{proc.stdout[-3000:]}")
            results[f"YADE {threads} thread{'s' * (threads > 1)}"] = rate(out)
        for name, (particles, steps, mps) in results.items():
            print(f"{name:>14} {particles:>9} {steps:>6} {mps:>7.3f}", flush=True)
        yade1 = results["YADE 1 thread"][2]
        for name, (_, _, mps) in results.items():
            print(f"# {name}: {mps / yade1:.2f} x YADE on one thread")
        for n in (1, 2):
            esys, yade = results[f"ESyS {n} worker{'s' * (n > 1)}"][2], results[f"YADE {n} thread{'s' * (n > 1)}"][2]
            print(f"# ESyS/YADE at {n} worker(s)/thread(s): {esys / yade:.2f}")


if __name__ == "__main__":
    main()
