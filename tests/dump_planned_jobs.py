"""Every job the workflow plans, in a form two versions of the workflow can be compared in (`diff`).

    .venv/bin/python tests/dump_planned_jobs.py --out /tmp/before      # on the old code
    .venv/bin/python tests/dump_planned_jobs.py --out /tmp/after       # on the new code
    diff -r /tmp/before /tmp/after

For each config and target below, Snakemake's own dry run (`--dry-run --forceall --printshellcmds`) lists every
job: rule, wildcards, inputs, outputs, log, benchmark, threads, resources and the shell command with its params
filled in (every rule of this workflow is a `shell:` rule, so the params are all in it). Run-dependent lines (job
ids, dates, the reason) are dropped, the jobs sorted (and the inputs of target rules, whose order is moot), and the
folders written <VENV> and <ROOT>, so the dump changes only when what runs changes.
One file per (config, target); a dry run that fails is dumped as its error.
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SNAKEMAKE = os.path.join(os.path.dirname(sys.executable), "snakemake")
CONFIGS = {
    "default": ["config/config.yaml"],
    "smoke": ["config/smoke.yaml"],
    "paper": ["config/paper.yaml"],
    "own_material": ["config/examples/own_material.yaml"],
    "calving_planar": ["config/examples/calving_planar.yaml"],
    "calibration": ["config/calibration_identify.yaml", "config/calibration_sandstone.yaml"],
}
TARGETS = ["all", "study", "ladder", "radius_ratio", "engine_comparison", "leave_out_savings", "stability",
           "calibrate"]
DROPPED = re.compile(r"^\s+(jobid|reason): |^\[.*\d{4}\]$|^\s*$")


def dry_run(configfiles, target):
    cmd = [SNAKEMAKE, "--dry-run", "--forceall", "--printshellcmds", "--nocolor", "--workflow-profile", "none",
           "--cores", "2", target, "--configfile", *configfiles]
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return proc.returncode, proc.stdout


def normalised(returncode, text):
    """The jobs of a dry run, each a block of its own lines, sorted; or the error of a failed one."""
    lines = text.splitlines()
    if returncode != 0:
        start = next((k + 1 for k, line in enumerate(lines) if line.startswith(("Building DAG", "Config MD5"))), 0)
        failure = "\n".join(line for line in lines[start:] if not line.startswith("Building DAG"))
        return _portable("FAILED\n" + re.sub(r"line \d+", "line N", failure) + "\n")
    blocks, block = [], None
    for line in lines:
        if re.match(r"^(local)?(rule|checkpoint) \w+:$", line):
            block = [line]
            blocks.append(block)
        elif block is not None:
            if line.startswith(("Job stats:", "Reasons:", "This was a dry-run", "Would remove")):
                block = None
            elif not DROPPED.match(line):
                block.append(line)
    for b in blocks:
        if not any(line.startswith("    output: ") for line in b):  # a target rule: the order of its inputs is moot
            b[:] = [("    input: " + ", ".join(sorted(line[len("    input: "):].split(", "))))
                    if line.startswith("    input: ") else line for line in b]
    return _portable("\n\n".join(sorted("\n".join(b) for b in blocks)) + "\n")


def _portable(text):
    """The venv's and the workflow's folders as <VENV> and <ROOT>: two clones give the same dump."""
    return text.replace(os.path.dirname(os.path.dirname(sys.executable)) + "/", "<VENV>/").replace(ROOT, "<ROOT>")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="folder for the dumps (one file per config and target)")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    for name, configfiles in CONFIGS.items():
        for target in TARGETS:
            code, text = dry_run(configfiles, target)
            dump = normalised(code, text)
            with open(os.path.join(args.out, f"{name}__{target}.txt"), "w") as f:
                f.write(dump)
            print(f"{name:13s} {target:18s} {'failed' if code else str(dump.count(chr(10) + chr(10)) + 1) + ' jobs'}")


if __name__ == "__main__":
    main()
