"""A scene subset plans its own scenes only: with `--config scenes=[X]` over config/config.yaml the
default target's dry run has X's packings, runs, seed-scatter runs and tables (and the stability sweep, a sweep of
short compression runs on the compression cylinder, only with uniaxial_compression), and no job, packing or output of
another scene; with all four scenes it plans each scene's runs exactly as the config names them.

Snakemake's own dry runs only (no YADE, no packer), all five at once: each spends most of its ~11 s waiting in
Snakemake's start-up (about 2 s of CPU), so together they take little more than one.
"""
import concurrent.futures
import os
import re
import subprocess

import pytest

from conftest import ROOT, SNAKEMAKE
from dump_planned_jobs import normalised
from plan import stability, uncertainty
from plan.config import load
from plan.packings import packing_file
from plan.scenes import SCENES

pytestmark = [pytest.mark.workflow]

ALL = list(SCENES)
# Jobs of the default target that belong to no scene: each reads or lists the enabled scenes' files only.
SHARED_RULES = {"all", "packing_gengeo", "packings_table", "seed_scatter", "claims_summary", "claims_power",
                "claims_before_after", "study_settings_audit"}
# Every rule of a scene in the default target (config/config.yaml plans each of them).
SCENE_RULES = {
    "uniaxial_compression": {"uniaxial_compression_run", "uniaxial_compression_tables",
                             "uncertainty_uniaxial_compression", "stability_run", "stability_table"},
    "brazilian": {"brazilian_run", "brazilian_tables", "uncertainty_brazilian"},
    "stretching": {"stretching_run", "stretching_tables", "uncertainty_stretching"},
    "calving": {"calving_settle", "calving_run", "calving_tables", "uncertainty_calving"},
}
RUN_RULES = {scene: f"{scene}_run" for scene in ALL}


def scene_packing_names(config, scene):
    """The config packings a scene runs on, read from its section (the stability sweep's is the compression scene's:
    short compression runs, rules/stability.smk)."""
    if scene == "uniaxial_compression":
        return [config[scene]["packing"], config["stability"]["packing"]]
    if scene == "brazilian":
        return list(config[scene]["packings"])
    if scene == "stretching":
        return [config[scene]["packing"]]
    return [config[scene]["ice_packing"], config[scene]["water_packing"]]


def seedless(path):
    """A packing file's id without its seed: the packing of any seed (the seed scatter repacks with others)."""
    return re.sub(r"_s\d+_", "_s*_", os.path.basename(path).rsplit(".", 1)[0])


def planned(scenes):
    """The default target's jobs for `scenes`: [(rule, [outputs], [inputs])] from `snakemake -n --forceall`."""
    cmd = [SNAKEMAKE, "--dry-run", "--forceall", "--nocolor", "--workflow-profile", "none", "--cores", "2", "all",
           "--configfile", "config/config.yaml", "--config", f"scenes=[{','.join(scenes)}]"]
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-5000:]
    jobs = []
    for block in normalised(proc.returncode, proc.stdout).strip().split("\n\n"):
        lines = block.splitlines()
        fields = {line.split(": ", 1)[0].strip(): line.split(": ", 1)[1].split(", ")
                  for line in lines[1:] if line.startswith("    ") and ": " in line}
        jobs.append((re.match(r"^(?:local)?(?:rule|checkpoint) (\w+):$", lines[0]).group(1),
                     fields.get("output", []), fields.get("input", [])))
    return jobs


@pytest.fixture(scope="session")
def plans():
    """Dry runs of every single scene and of all four, side by side."""
    cases = {scene: [scene] for scene in ALL} | {"all": ALL}
    with concurrent.futures.ThreadPoolExecutor(max_workers=len(cases)) as pool:
        futures = {name: pool.submit(planned, scenes) for name, scenes in cases.items()}
        return {name: future.result() for name, future in futures.items()}


def outputs(jobs):
    return {path for _, outs, _ in jobs for path in outs}


@pytest.mark.parametrize("scene", ALL)
def test_a_single_scene_plans_its_own_jobs_only(plans, scene):
    config = load(overrides={"scenes": [scene]})
    jobs = plans[scene]
    rules = {rule for rule, _, _ in jobs}
    others = [s for s in ALL if s != scene]

    # by rule: the scene's own (every one of them) and the shared ones; nothing of another scene
    assert SCENE_RULES[scene] <= rules, sorted(SCENE_RULES[scene] - rules)
    assert rules <= SHARED_RULES | SCENE_RULES[scene], sorted(rules - SHARED_RULES - SCENE_RULES[scene])
    assert not [r for r in rules if any(other in r for other in others)]
    assert sum(rule == RUN_RULES[scene] for rule, _, _ in jobs) == len(SCENES[scene].runs(config)) > 0

    # by packing: the scene's packings (each seed of the seed scatter too) and no other scene's
    packed = {path for rule, outs, _ in jobs if rule == "packing_gengeo" for path in outs}
    own = {seedless(packing_file(config, name)) for name in scene_packing_names(config, scene)}
    foreign = {seedless(packing_file(config, name)) for other in others
               for name in scene_packing_names(config, other)} - own
    assert {seedless(path) for path in packed} == own
    assert not {seedless(path) for path in packed} & foreign
    assert packing_file(config, scene_packing_names(config, scene)[0]) in packed

    # by output path: no record, table or figure of another scene (or of the stability sweep outside compression)
    results = config["results_dir"]
    prefixes = [f"{results}/runs/{other}/" for other in others]
    prefixes += [f"{results}/runs/uncertainty/{other}/" for other in others]
    prefixes += [f"{results}/{kind}/{SCENES[other].PREFIX}_" for other in others for kind in ("tables", "figures")]
    if scene != "uniaxial_compression":
        prefixes += [f"{results}/runs/stability/", f"{results}/tables/stability."]
    target_inputs = next(ins for rule, _, ins in jobs if rule == "all")
    assert not [p for p in outputs(jobs) | set(target_inputs) if p.startswith(tuple(prefixes))]
    assert set(SCENES[scene].outputs(config)) <= set(target_inputs)


def test_all_scenes_plan_every_scene_as_the_config_names_it(plans):
    config = load()
    assert config["scenes"] == ALL or sorted(config["scenes"]) == sorted(ALL)
    jobs = plans["all"]
    counts = {}
    for rule, _, _ in jobs:
        counts[rule] = counts.get(rule, 0) + 1
    for scene in ALL:
        assert counts[RUN_RULES[scene]] == len(SCENES[scene].runs(config)) > 0
        assert counts[f"uncertainty_{scene}"] == len(uncertainty.cases(config, scene)) * len(uncertainty.seeds(config))
    assert counts["stability_run"] == len(stability.runs(config)) > 0
    # every scene's records and the sweep's, and nothing that no single scene plans
    records = {path for scene in ALL for path in SCENES[scene].records(config)} | set(stability.records(config))
    assert records <= outputs(jobs)
    assert outputs(jobs) == set().union(*(outputs(plans[scene]) for scene in ALL))
