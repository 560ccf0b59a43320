"""ESyS-Particle beside YADE (`make bench`, after analysis/cost/benchmark.py): particle-steps per second of the
compression scene (BrittleBeam bonds in both codes) on the same GenGeo cylinder, ESyS on one and two workers, YADE
on one and two threads, and the ratios ESyS/YADE; prints, asserts nothing.

    python analysis/cost/bench_esys.py [--config config/config.yaml] [--steps 10000] [--packing NAME]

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
import shlex
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from analysis.cost import STRONG_BONDS  # noqa: E402
from analysis.records import read_record  # noqa: E402
from plan import config as plan_config, engine_comparison, packings, uniaxial_compression  # noqa: E402


def gengeo_packing(config, name):
    """The config's packing `name`, made with packing/gengeo_packing.py under results/benchmarks/packings/ if missing."""
    spec = packings.resolved(config, config["packings"][name])
    path = os.path.join(ROOT, "results", "benchmarks", "packings", f"esys_bench_{packings.packing_id(config, spec)}.h5")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run(shlex.split(f"{config['gengeo']['python']} packing/gengeo_packing.py {packings.packer_args(spec)} "
                                   f"{packings.gengeo_args(spec)}") + ["--out", path],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return path


def params(config, steps, workers):
    """The workflow's compression run with strong bonds (seed 1), capped at `steps`, with ESyS's settings."""
    p = uniaxial_compression.run_params(config, "bench", material=STRONG_BONDS)
    p.update({"seed": 1, "max_steps": steps, "strain_cap": 0.5, **engine_comparison.esys_settings(config),
              "esys_workers": workers})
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
    config = plan_config.load(args.config)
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
