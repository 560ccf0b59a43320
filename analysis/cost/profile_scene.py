"""Where a YADE step goes on the study's model, and what YADE's own options save (`make bench`).

    python analysis/cost/profile_scene.py [--config config/config.yaml] [--steps 2000]

Builds the compression scene of the default study (strong bonds on its GenGeo cylinder, the config's engine_model) by
running yade_scripts/uniaxial_compression.py up to its records (analysis/cost/yade_profile.py, inside YADE), loads
the sample elastically (nothing breaks) for --steps steps with O.timingEnabled and prints each engine's share of the time; then the
same number of steps from the same state for each variant: YADE's collider verletDist, the law's total (not
incremental) form, energy tracking off, the ramp's PyRunner every 100 steps instead of 10, and without ESyS's rule
(MomentRule's PyRunner dead: what the rule costs while nothing breaks). Prints ms per step and the ratio to the
scene as it runs; asserts nothing.
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from analysis.cost import STRONG_BONDS  # noqa: E402
from plan import config as plan_config, packings, uniaxial_compression  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--config", default="config/config.yaml")
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args()
    config = plan_config.load(args.config)
    params = uniaxial_compression.run_params(config, "bench", material=STRONG_BONDS)
    params["strain_cap"] = 0.5
    packing = packings.packing_file(config, config["uniaxial_compression"]["packing"])
    if not os.path.exists(os.path.join(ROOT, packing)):
        raise SystemExit(f"{packing} is missing: run `make study` (or snakemake {packing}) first")
    proc = subprocess.run(["yade", "-n", "-j1", "-x", "analysis/cost/yade_profile.py", packing, json.dumps(params),
                           str(args.steps)], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = [line[len("PROFILE "):] for line in proc.stdout.splitlines() if line.startswith("PROFILE ")]
    if proc.returncode != 0 or not lines:
        raise SystemExit(f"the profile run failed:\n{proc.stdout[-3000:]}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
