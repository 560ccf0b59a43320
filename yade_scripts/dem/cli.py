"""Command line of every scene script: `yade -n -jN -x <scene>.py --params P.json --out R.h5 ...`.
"""
import json
import os
import sys


def parse_args(argv=None, extra=()):
    """Parse the scene's command line. `extra` lists additional required file options."""
    import argparse

    parser = argparse.ArgumentParser()
    parser.add_argument("--params", required=True, help="JSON file or JSON string of run parameters")
    parser.add_argument("--out", required=True, help="HDF5 record to write (atomically)")
    # Wall-clock minutes between checkpoints (0: none). The workflow sets it from config key
    # yade.checkpoint_minutes through DEM_CHECKPOINT_MINUTES, outside the run's params: it changes
    # nothing in the result, so changing it must not make Snakemake rerun finished runs.
    parser.add_argument("--checkpoint-minutes", type=float,
                        default=float(os.environ.get("DEM_CHECKPOINT_MINUTES") or 0.0))
    for name in extra:
        parser.add_argument("--" + name, required=True)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    text = args.params
    params = json.loads(open(text).read() if os.path.exists(text) else text)
    return args, params
