"""What leaving out what a scene does not need saves: wall time with and without each item.

    python -m analysis.cost.leave_out_savings --config config/config.yaml --tables results/tables \
        --compression-packing P.h5 --brazilian-packing P.h5 --stretching-packing P.h5 \
        [--calving-ice P.h5 --calving-water W.h5] [--runs results/runs] [--steps 3000] [--repeat 2]

Part 1, measured with the real YADE: each scene script is run on a short run capped at `--steps`
steps (from the start, so it includes set-up, bonding and the velocity ramp), once with the item and
once without, `--repeat` times each, alternating, and the minimum wall time is kept (other processes
share the cores). Items: gravity in the compression test (param `gravity`, left out by default);
rotations and the moment law in stretching (`rotations: true`); the records (compression and Brazilian
`records_per_transit`, stretching `record_strain`, calving `sample_rate_hz`); the calving receivers
(empty receiver lists); checkpoints (`--checkpoint-minutes`, compression). Overrides go to the scene
scripts as JSON params, exactly as the workflow passes its own; nothing in the config changes.
Scene features that do not exist at all (VTK output, gravity outside calving, checkpoints in calving)
are listed from the scene scripts' source, without a run.

Part 2, steps saved by stopping at failure: every finished record under `--runs` (or, where a scene has
none here, its committed table) gives the steps it took; against them, the steps our own run would need
to reach the study's loading end (compression: the 5 % strain cap, the study's total platen travel;
Brazilian: the study's 0.2 mm of plate travel and our displacement cap; stretching: the study's
2e5 x 1e-5 s of pulling; calving: the study's 2e6 x 1e-4 study-s) and the study's fixed step counts.

Writes leave_out_savings.csv|md (one row per scene and item) and leave_out_steps.csv|md (one row per run).
"""
import argparse
import copy
import glob
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np
import pandas as pd
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from analysis.records import read_record  # noqa: E402
from analysis.tables import check_records, check_tables, write_table  # noqa: E402
from plan import brazilian, calving, stretching, uniaxial_compression  # noqa: E402
from plan.config import table_provenance  # noqa: E402
from plan.scenes import SCENES  # noqa: E402

SCRIPTS = os.path.join(ROOT, "yade_scripts")
COMPRESSION_SET = "d2260_t07"   # a study set (Table 4 Test 7); elastic over a capped run
GRAVITY = 9.81
RECORDS_OFF = 1e-6              # records_per_transit that leaves one record at the end of a capped run


def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


# ------------------------------------------------------------------------------------------------
# Run parameters: the workflow's own (plan/), capped at `steps` steps


def compression_params(config, steps):
    return dict(uniaxial_compression.run_params(config, COMPRESSION_SET), max_steps=steps)


def brazilian_params(config, run_id, steps):
    return dict(brazilian.run_params(config, run_id), max_steps=steps)


def stretching_params(config, model, velocity, steps, rotations=False):
    return dict(stretching.params_for(config, model, velocity, rotations=rotations), max_steps=steps)


def calving_params(config, scenario_height, overhang, steps):
    params = copy.deepcopy(calving.run_params(config, calving.scenario_id(scenario_height, overhang)))
    # A capped run: the shortest preload the scene allows, then `steps` steps in all.
    params["preload"]["max_time_s"] = params["preload"]["min_time_s"]
    params["max_steps"] = steps
    return params


# ------------------------------------------------------------------------------------------------
# Measuring


def run_scene(script, files, params, workdir, checkpoint_minutes=0.0):
    """One YADE run; returns the process wall time and the record's attributes."""
    out = os.path.join(workdir, f"run_{len(os.listdir(workdir))}.h5")
    cmd = ["yade", "-n", "-j1", "-x", os.path.join(SCRIPTS, script)]
    for name, path in files.items():
        cmd += [f"--{name}", path]
    cmd += ["--params", json.dumps(params), "--out", out, "--checkpoint-minutes", str(checkpoint_minutes)]
    start = time.time()
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          env=dict(os.environ, DEM_CHECKPOINT_MINUTES=str(checkpoint_minutes)))
    wall = time.time() - start
    if proc.returncode != 0 or not os.path.exists(out):
        raise SystemExit(f"{' '.join(cmd[:6])} failed ({proc.returncode}):\n{proc.stdout[-3000:]}")
    attrs = read_record(out).attrs
    os.remove(out)
    return wall, attrs


def loop_seconds(attrs):
    """Wall time of the run's stepping loop where the scene records it, else its script wall time."""
    for key in ("loop_seconds", "run_seconds"):
        if key in attrs:
            return float(attrs[key])
    return float(attrs["wall_seconds"])


def measure(scene, item, left_out, script, files, with_item, without_item, repeat, workdir, note=""):
    """Run both variants `repeat` times, alternating; keep the minimum of each wall time."""
    runs = {"with": [], "without": []}
    for k in range(repeat):
        for variant, (params, ckpt) in (("with", with_item), ("without", without_item)):
            wall, attrs = run_scene(script, files, params, workdir, ckpt)
            runs[variant].append((wall, loop_seconds(attrs), attrs))
            log(f"{scene} / {item} / {variant} #{k + 1}: {wall:.2f} s process, {loop_seconds(attrs):.2f} s loop, "
                f"{attrs['steps']} steps, dt {attrs['dt']:.3e}")
    best = {v: (min(r[0] for r in rs), min(r[1] for r in rs), rs[0][2]) for v, rs in runs.items()}
    w, wo = best["with"], best["without"]
    # noise: the largest spread of one variant's repeats (max - min over min), process wall time
    noise = max(100.0 * (max(r[0] for r in rs) - min(r[0] for r in rs)) / min(r[0] for r in rs)
                for rs in runs.values())
    extra = []
    if w[2]["steps"] != wo[2]["steps"] or not math.isclose(w[2]["dt"], wo[2]["dt"], rel_tol=1e-9):
        extra.append(f"with: {w[2]['steps']} steps of {w[2]['dt']:.3e} s, without: {wo[2]['steps']} steps of "
                     f"{wo[2]['dt']:.3e} s")
    if "checkpoints_saved" in w[2] and w[2]["checkpoints_saved"]:
        extra.append(f"{w[2]['checkpoints_saved']} checkpoints saved in the run with them, "
                     f"{(w[0] - wo[0]) / w[2]['checkpoints_saved']:.3f} s each")
    return {
        "scene": scene, "item": item, "left_out_in_workflow": left_out, "how": "measured",
        "steps": int(wo[2]["steps"]), "particles": int(wo[2].get("particles", -1)), "repeats": repeat,
        "wall_with_s": w[0], "wall_without_s": wo[0], "saving_s": w[0] - wo[0],
        "saving_pct": 100.0 * (w[0] - wo[0]) / w[0],
        "loop_with_s": w[1], "loop_without_s": wo[1], "loop_saving_pct": 100.0 * (w[1] - wo[1]) / w[1],
        # loop time per simulated second: differs from loop_saving_pct where the item changes dt (rotations)
        "saving_equal_sim_time_pct": 100.0 * (1.0 - (wo[1] / (wo[2]["steps"] * wo[2]["dt"]))
                                              / (w[1] / (w[2]["steps"] * w[2]["dt"]))),
        "noise_pct": noise,
        "beyond_noise": bool(abs(100.0 * (w[0] - wo[0]) / w[0]) > noise),
        "note": "; ".join([note] + extra if note else extra),
    }


def absent_items():
    """Features no scene script builds at all, read from the scripts' source (no run needed)."""
    rows = []
    for scene, module in SCENES.items():
        with open(os.path.join(ROOT, module.SCRIPT)) as f:
            src = f.read()
        if not re.search(r"VTKRecorder|export\.VTK|vtk", src, re.I):
            rows.append({"scene": scene, "item": "VTK output", "left_out_in_workflow": "yes",
                         "how": "not built (no VTKRecorder or VTK export in the scene script)"})
        if scene in ("brazilian", "stretching") and not re.search(r"\.gravity\s*=", src):
            rows.append({"scene": scene, "item": "gravity", "left_out_in_workflow": "yes",
                         "how": "not built (NewtonIntegrator gravity stays 0)"})
        if "Checkpoint(" not in src:
            rows.append({"scene": scene, "item": "checkpoints", "left_out_in_workflow": "yes",
                         "how": "not available in this scene script (dem.checkpoint.Checkpoint not used)"})
    return rows


def measured_rows(config, files, steps, repeat, workdir):
    rows = []
    # --- compression: gravity, records, checkpoints ---------------------------------------------------
    if files.get("compression_packing"):
        f = {"packing": files["compression_packing"]}
        base = compression_params(config, steps)
        rows.append(measure("uniaxial_compression", "gravity (9.81 m/s2)", "yes", "uniaxial_compression.py", f,
                            (dict(base, gravity=GRAVITY), 0.0), (base, 0.0), repeat, workdir,
                            note=f"set {COMPRESSION_SET}; gravity is one vector add per body in NewtonIntegrator"))
        rows.append(measure("uniaxial_compression", "records (records_per_transit "
                            f"{base['records_per_transit']:g} vs one at the end)", "no (the tables read them)",
                            "uniaxial_compression.py", f, (base, 0.0), (dict(base, records_per_transit=RECORDS_OFF), 0.0),
                            repeat, workdir, note="cost of the records the tables use, for scale"))
        ckpt = 0.02
        rows.append(measure("uniaxial_compression", f"checkpoints every {ckpt * 60:g} s of wall time", "yes (checkpoint_minutes 0)",
                            "uniaxial_compression.py", f, (base, ckpt), (base, 0.0), repeat, workdir,
                            note="an interval far shorter than any cluster use, so that a short run saves several"))
    # --- Brazilian: records -----------------------------------------------------------------------------
    if files.get("brazilian_packing"):
        run_id = files["brazilian_run_id"]
        base = brazilian_params(config, run_id, steps)
        rows.append(measure("brazilian", f"records (records_per_transit {base['records_per_transit']:g} vs one at the end)",
                            "no (the tables read them)", "brazilian.py", {"packing": files["brazilian_packing"]},
                            (base, 0.0), (dict(base, records_per_transit=RECORDS_OFF), 0.0), repeat, workdir,
                            note=f"disc {run_id}"))
    # --- stretching: rotations + moment law, records --------------------------------------------------------
    if files.get("stretching_packing"):
        f = {"packing": files["stretching_packing"]}
        model, velocity = "G", config["stretching"]["velocities"][0]
        without = stretching_params(config, model, velocity, steps)
        with_rot = stretching_params(config, model, velocity, steps, rotations=True)
        rows.append(measure("stretching", "rotations and moment law", "yes", "stretching.py", f,
                            (with_rot, 0.0), (without, 0.0), repeat, workdir,
                            note=f"model {model} at {1e3 * velocity:g} mm/s; with rotations the bonds also get "
                                 "bending and twisting springs and the network bound includes rotations"))
        # "Off": one record after `steps` steps (the scene's own loop does not cap a chunk at max_steps)
        _, attrs = run_scene("stretching.py", f, without, workdir)
        one_record = steps * 2.0 * velocity * float(attrs["dt"]) / float(attrs["length"])
        rows.append(measure("stretching", f"records (record_strain {without['record_strain']:g} vs one at the end)",
                            "no (the tables read them)", "stretching.py", f, (without, 0.0),
                            (dict(without, record_strain=one_record), 0.0), repeat, workdir,
                            note="the split stop is checked at records: off only for a capped run"))
    # --- calving: receivers, records ---------------------------------------------------------------------------
    if files.get("calving_ice") and files.get("calving_water"):
        f = {"ice": files["calving_ice"], "water": files["calving_water"]}
        scene = config["calving"]
        base = calving_params(config, scene["heights_m"][0], scene["overhangs_m"][0], steps)
        no_receivers = dict(base, receivers={"water": [], "ice": []})
        rows.append(measure("calving", "receivers (6 water + 4 ice)", "no (Tables 14, 15 read them)", "calving.py", f,
                            (base, 0.0), (no_receivers, 0.0), repeat, workdir,
                            note="preload cut to its minimum time; a receiver is one particle sampled every record"))
        # Fewer records: one per preload time (the preload also advances in record-sized chunks; a
        # longer chunk would run past the cap).
        fewer = 1.0 / base["preload"]["min_time_s"]
        rows.append(measure("calving", f"records (sample_rate_hz {scene['sample_rate_hz']:g} vs {fewer:g})",
                            "no (the tables read them)", "calving.py", f, (base, 0.0),
                            (dict(base, sample_rate_hz=fewer), 0.0), repeat, workdir,
                            note="each record also checks break-off (union-find over the bonds) and contact with "
                                 f"the water; {scene['sample_rate_hz'] / fewer:g} x fewer records, not none"))
    return rows


# ------------------------------------------------------------------------------------------------
# Steps saved by stopping at failure


def ramped_time(travel, speed, ramp_time):
    """Time for a wall ramped linearly from 0 to `speed` over `ramp_time` to travel `travel`."""
    if travel <= 0.5 * speed * ramp_time:
        return math.sqrt(2.0 * travel * ramp_time / speed)
    return travel / speed + 0.5 * ramp_time


def study_settings(reference):
    with open(os.path.join(reference, "study_settings.yaml")) as f:
        return yaml.safe_load(f)


def steps_row(scene, run, status, stop_reason, steps, dt, steps_to_study_end, study_end, study_steps, wall_s,
              s_per_step, source, **extra):
    """One row of leave_out_steps.csv: a run's steps against the steps to the study's loading end."""
    return {"scene": scene, "run": run, "status": status, "stop_reason": stop_reason, "steps": int(steps), "dt_s": dt,
            "steps_to_study_end": int(steps_to_study_end), "study_end": study_end, "study_steps": int(study_steps),
            "wall_s": wall_s, "s_per_step": s_per_step, "source": source, **extra}


def compression_steps(records, study):
    rows = []
    study_steps = int(study["uniaxial_compression"]["time_steps"])
    for path in records:
        r = read_record(path)
        a = r.attrs
        cap = a["params"]["strain_cap"]
        t_cap = ramped_time(0.5 * cap * a["sample_height"], a["platen_speed"], a["ramp_time"])
        rows.append(steps_row("uniaxial_compression", a["params"]["set_id"], a["status"], a["stop_reason"], a["steps"],
                              a["dt"], math.ceil(t_cap / a["dt"]), f"strain cap {cap:g} (the study's platen travel)",
                              study_steps, a["wall_seconds"],
                              a.get("loop_seconds", a["wall_seconds"]) / max(1, a.get("loop_steps", a["steps"])),
                              os.path.relpath(path, ROOT)))
    return rows


def brazilian_steps(records, committed, config, study):
    bz = study["brazilian_test"]
    study_travel = float(bz["loading"]["stop_displacement_m"])
    study_d = 10e-3  # the study's disc diameter (study_settings: diameter 10 mm); ours is scaled the same
    end = f"plate travel {study_travel / study_d:g} D (the study's 0.2 mm of 10 mm)"
    rows = []
    if records:
        for path in records:
            a = read_record(path).attrs
            travel = study_travel / study_d * a["disc_diameter"]
            t_end = ramped_time(travel, a["plate_speed"], a["ramp_time"])
            t_cap = ramped_time(a["params"]["displacement_cap"] * a["disc_diameter"], a["plate_speed"], a["ramp_time"])
            rows.append(steps_row("brazilian", a["params"]["run_id"], a["status"], a["stop_reason"], a["steps"], a["dt"],
                                  math.ceil(t_end / a["dt"]), end, bz["time_steps"], a["wall_seconds"],
                                  a["wall_seconds"] / a["steps"], os.path.relpath(path, ROOT),
                                  steps_to_our_cap=int(math.ceil(t_cap / a["dt"]))))
    elif os.path.exists(committed):
        table = pd.read_csv(committed)
        scene = config["brazilian"]
        for _, t in table.iterrows():
            d = 2.0 * config["packings"][t.run_id]["dims"][0]
            speed = scene["velocity_over_c"] * math.sqrt(scene["young"] * scene["units"]["young_to_Pa"] / scene["density"])
            ramp = scene["ramp_transits"] * d / (speed / scene["velocity_over_c"])
            t_end = ramped_time(study_travel / study_d * d, speed, ramp)
            t_cap = ramped_time(scene["displacement_cap"] * d, speed, ramp)
            rows.append(steps_row("brazilian", t.run_id, t.status, t.stop_reason, t.steps, t.dt_s,
                                  math.ceil(t_end / t.dt_s), end, bz["time_steps"], t.wall_seconds,
                                  t.wall_seconds / t.steps,
                                  os.path.relpath(committed, ROOT) + " (committed table; speed and ramp from the config)",
                                  steps_to_our_cap=int(math.ceil(t_cap / t.dt_s))))
    return rows


def stretching_steps(records, committed, config, study):
    st = study["uniaxial_stretching"]
    t_study = float(st["time_steps"]) * float(st["time_step_s"])
    end = f"{t_study:g} s of pulling (the study's {int(st['time_steps'])} x {st['time_step_s']:g} s)"
    rows = []
    if records:
        for path in records:
            a = read_record(path).attrs
            p = a["params"]
            t_cap = ramped_time(0.5 * p["strain_cap"] * a["length"], p["velocity"], p["ramp_time_s"])
            rows.append(steps_row("stretching", os.path.basename(path)[:-3], a["status"], a["stop_reason"], a["steps"],
                                  a["dt"], math.ceil(t_study / a["dt"]), end, st["time_steps"], a["wall_seconds"],
                                  a["run_seconds"] / a["steps"], os.path.relpath(path, ROOT),
                                  steps_to_our_cap=int(math.ceil(t_cap / a["dt"]))))
    elif os.path.exists(committed):
        table = pd.read_csv(committed)
        scene = config["stretching"]
        ly = config["packings"][scene["packing"]]["dims"][1]
        for _, t in table.iterrows():
            v = t.velocity_mm_s * 1e-3
            t_cap = ramped_time(0.5 * scene["strain_cap"] * ly, v, scene["ramp_time_s"])
            rows.append(steps_row("stretching", f"{t.model}_v{t.velocity_mm_s:g}", t.status, t.stop_reason, t.steps,
                                  t.dt_s, math.ceil(t_study / t.dt_s), end, st["time_steps"], t.cpu_s,
                                  t.cpu_s / t.steps,
                                  os.path.relpath(committed, ROOT) + " (committed table; wall = CPU s of the run)",
                                  steps_to_our_cap=int(math.ceil(t_cap / t.dt_s))))
    return rows


def calving_steps(records, committed, config, study):
    from analysis.calving import time_factor
    cv = study["glacier_calving"]
    t_study = float(cv["time_steps"]) * float(cv["time_step_s"]) / time_factor(config["calving"]["gravity"])
    after = config["calving"]["after_impact_s"]
    end = f"{t_study:.3g} s after release (the study's {int(cv['time_steps'])} x {cv['time_step_s']:g} study-s)"
    rows = []
    if records:
        for path in records:
            a = read_record(path).attrs
            post = int(a["steps"]) - int(a["preload_steps"])
            rows.append(steps_row("calving", os.path.basename(path)[:-3], a["status"], a["stop_reason"], a["steps"],
                                  a["dt"], int(a["preload_steps"]) + math.ceil(t_study / a["dt"]), end, cv["time_steps"],
                                  a["wall_seconds"], a["wall_seconds"] / a["steps"], os.path.relpath(path, ROOT),
                                  post_release_steps=post))
    elif os.path.exists(committed):
        # No records here: dt and the preload steps from a straight line through (t_end, steps) of the
        # scenarios (same dt and preload assumed for all; t_end = t_impact + after_impact_s).
        table = pd.read_csv(committed)
        t_end = table.t_impact_s + after
        slope, intercept = np.polyfit(t_end, table.steps, 1)
        dt = 1.0 / slope
        for _, t in table.iterrows():
            rows.append(steps_row("calving", f"h{t.height_m:g}_V{t.volume_m3:g}", t.status, f"end: {after:g} s after impact",
                                  t.steps, dt, intercept + math.ceil(t_study / dt), end, cv["time_steps"], t.wall_seconds,
                                  t.wall_seconds / t.steps,
                                  os.path.relpath(committed, ROOT) + f" (committed table; dt {dt:.3g} s and "
                                  f"{intercept:.0f} preload steps fitted over the scenarios)"))
    return rows


def steps_summary(steps):
    """Per scene: our steps against those to the study's loading end and, where it differs, to our own cap."""
    rows = []
    for scene, g in steps.groupby("scene", sort=False):
        ok = g[g.status == "ok"]
        stopped = ok[~ok.stop_reason.str.contains("cap")]
        ends = [("steps_to_study_end", "the study's loading end", g.study_end.iloc[0])]
        if "steps_to_our_cap" in ok and ok.steps_to_our_cap.notna().all() and len(ok):
            ends.append(("steps_to_our_cap", "our own cap", "the scene's own cap (displacement_cap, strain_cap)"))
        for column, label, what in ends:
            ours, to_end = ok.steps.sum(), ok[column].sum()
            wall_ours = ok.wall_s.sum()
            wall_end = wall_ours + ((ok[column] - ok.steps) * ok.s_per_step).sum()
            rows.append({
                "scene": scene, "item": f"steps after the stop criterion (run to {label} instead)",
                "left_out_in_workflow": "yes", "how": "from the runs' steps (leave_out_steps.csv)",
                "steps": int(ours), "runs": len(ok), "runs_stopped_before_cap": len(stopped),
                "steps_to_end": int(to_end), "study_fixed_steps": int(ok.study_steps.sum()),
                "wall_with_s": wall_end, "wall_without_s": wall_ours, "saving_s": wall_end - wall_ours,
                "saving_pct": 100.0 * (wall_end - wall_ours) / wall_end if wall_end > 0 else float("nan"),
                "steps_saving_pct": 100.0 * (to_end - ours) / to_end,
                "steps_vs_study_fixed_pct": 100.0 * (1.0 - ours / ok.study_steps.sum()),
                "note": f"end: {what}; source: {g.source.iloc[0]}; wall with = ours + the extra steps x each "
                        "run's s/step (estimated)",
            })
    return rows


# ------------------------------------------------------------------------------------------------


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--config", default=os.path.join(ROOT, "config", "config.yaml"))
    parser.add_argument("--config-json", help="the workflow's merged config as JSON (overrides --config)")
    parser.add_argument("--reference", default=os.path.join(ROOT, "reference"))
    parser.add_argument("--tables", required=True)
    parser.add_argument("--runs", default=None, help="records directory (default: <results_dir>/runs)")
    parser.add_argument("--compression-packing")
    parser.add_argument("--brazilian-packing")
    parser.add_argument("--brazilian-run-id", default=None, help="config packing name of --brazilian-packing")
    parser.add_argument("--stretching-packing")
    parser.add_argument("--calving-ice")
    parser.add_argument("--calving-water")
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--skip-measure", action="store_true", help="part 2 only (no YADE)")
    parser.add_argument("--only", nargs="*", default=None,
                        help="measure only these scenes (uniaxial_compression brazilian stretching calving)")
    args = parser.parse_args(argv)
    if args.config_json:
        config = json.loads(args.config_json)
    else:
        with open(args.config) as f:
            config = yaml.safe_load(f)
    study = study_settings(args.reference)
    runs = args.runs or os.path.join(ROOT, config["results_dir"], "runs")
    tables = args.tables

    rows = []
    if not args.skip_measure:
        files = {"compression_packing": args.compression_packing, "brazilian_packing": args.brazilian_packing,
                 "brazilian_run_id": args.brazilian_run_id or config["brazilian"]["packings"][0],
                 "stretching_packing": args.stretching_packing, "calving_ice": args.calving_ice,
                 "calving_water": args.calving_water}
        if args.only is not None:
            keep = {"uniaxial_compression": ["compression_packing"], "brazilian": ["brazilian_packing"],
                    "stretching": ["stretching_packing"], "calving": ["calving_ice", "calving_water"]}
            for scene, keys in keep.items():
                if scene not in args.only:
                    for key in keys:
                        files[key] = None
        with tempfile.TemporaryDirectory() as workdir:
            rows += measured_rows(config, files, args.steps, args.repeat, workdir)
    rows += absent_items()

    made_with = table_provenance(config)  # the runs above are the config's model; so must the records below be

    def records(scene):
        paths = sorted(glob.glob(os.path.join(runs, scene, "*.h5")))
        check_records(paths, made_with)
        return paths

    def committed(scene, name):
        """A committed table, read where `scene` has no records here; it must be of the config's model too."""
        path = os.path.join(ROOT, "results", "tables", name)
        if not records(scene) and os.path.exists(path):
            check_tables([path], made_with)
        return path
    steps = pd.DataFrame(compression_steps(records("uniaxial_compression"), study)
                         + brazilian_steps(records("brazilian"), committed("brazilian", "brazilian_scaling.csv"),
                                           config, study)
                         + stretching_steps(records("stretching"), committed("stretching", "stretching_strength.csv"),
                                            config, study)
                         + calving_steps(records("calving"), committed("calving", "calving_impact.csv"), config, study))
    if len(steps):
        steps["saving_vs_study_end_pct"] = 100.0 * (1.0 - steps.steps / steps.steps_to_study_end)
        steps["saving_vs_study_steps_pct"] = 100.0 * (1.0 - steps.steps / steps.study_steps)
        rows += steps_summary(steps)
        write_table(steps, os.path.join(tables, "leave_out_steps.csv"), os.path.join(tables, "leave_out_steps.md"),
                    provenance=made_with)
    frame = pd.DataFrame(rows)
    write_table(frame, os.path.join(tables, "leave_out_savings.csv"), os.path.join(tables, "leave_out_savings.md"),
                provenance=made_with)
    cols = [c for c in ("scene", "item", "wall_with_s", "wall_without_s", "saving_s", "saving_pct", "loop_saving_pct",
                        "saving_equal_sim_time_pct", "noise_pct", "beyond_noise",
                        "steps", "steps_to_end", "steps_saving_pct", "steps_vs_study_fixed_pct") if c in frame]
    print(frame[cols].to_string(index=False))


if __name__ == "__main__":
    main()
