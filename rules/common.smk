# Validation at start, paths, resources and the thin adapters from wildcards to the study's plan. The plan itself
# (which runs exist, their parameters, packings, checks and outputs) is the importable package plan/, one module per
# scene (plan.scenes.SCENES) and per cross-cutting study; the rules only wire its files.
import glob
import json
import os
import shutil
import sys
from functools import partial

sys.path.insert(0, workflow.basedir)
from plan import (audit, brazilian, calibration, calving, calving_cohesion, claims, engine_comparison, ladder,  # noqa: E402
                  packings, radius_ratio, sample_size, stability, stretching, uncertainty, uniaxial_compression)
from plan.checks import require, validate_config  # noqa: E402
from plan.config import (enabled, resources, retries, study_reference_files as reference_files, table_provenance,  # noqa: E402
                         threads)
from plan.scenes import SCENES, study_outputs as study_targets  # noqa: E402

# The deferred rules (ladder, radius ratio, engine comparison, calibrate) are checked when their jobs are requested.
validate_config(config, ladder=False)

RESULTS = config["results_dir"]
# The executable as an absolute path where it is installed (provenance; a bare "yade" would also read as a
# prefix of the yade_scripts/ inputs to `snakemake --lint`).
YADE = shutil.which(config["yade"]["executable"]) or config["yade"]["executable"]
# Checkpoint interval for the YADE scripts (dem.parse_args reads it); an environment variable rather than
# a param, so that changing it never makes Snakemake rerun a finished run (docs/cluster.md).
os.environ.update(DEM_CHECKPOINT_MINUTES=str(config["yade"].get("checkpoint_minutes", 0)))
# the venv that runs Snakemake also runs the analysis; with a container (config container.image), the image's venv
PYTHON = config["container"]["python"] if config.get("container", {}).get("image") else sys.executable
GENGEO_PYTHON = config["gengeo"]["python"]  # Debian's python3-gengeo imports only in /usr/bin/python3
GL_PYTHON = calibration.grainlearning_python(config)
# What every scene shares (yade_scripts/dem/, one module per concern): an input of every YADE rule, so a
# changed module reruns the scenes that import it.
DEM_PACKAGE = sorted(os.path.relpath(p, workflow.basedir) for p in glob.glob(os.path.join(workflow.basedir, "yade_scripts", "dem", "*.py")))
# What the ESyS scenes import: their own folder and plain-Python modules of yade_scripts/ and packing/.
ESYS_SHARED = [os.path.relpath(p, workflow.basedir) for p in sorted(glob.glob(os.path.join(workflow.basedir, "esys_scripts", "*.py")))]
ESYS_SHARED += list(engine_comparison.SHARED_MODULES)
CALIB = f"{RESULTS}/calibration"
# `make tables` (config tables_only): no rule packs or simulates, so records and packings are plain inputs (a missing
# one is an error; nothing reruns whatever changed in scripts, params or yade.executable: test_tables_without_yade.py).
# A config key: Snakemake reads the Snakefile before it knows the targets (workflow.dag_settings is set after).
TABLES_ONLY = config["tables_only"]


def tables_only_required(wildcards):
    """Input function of the tables target; without tables_only its records would be made or rerun as any target's."""
    if not TABLES_ONLY:
        raise WorkflowError("`snakemake tables` rebuilds the tables from the records on disk only: add "
                            "`--config tables_only=True` (make tables does)")
    return []


def to_json(params):
    """A dict onto a command line: the only place the plan's dicts become text."""
    return json.dumps(params, sort_keys=True)


TABLE_PROVENANCE = to_json(table_provenance(config))  # every table rule's --provenance: its engine_model, tier columns
NO_ENGINE_PROVENANCE = to_json(table_provenance(config, engine=False))  # that of a table made from no engine run


resources_for = partial(resources, config)  # resources_for(rule_name)
threads_for = partial(threads, config)


def retries_for(rule_name):
    """The rule's retries in the Snakemake that submits jobs; none in a Slurm job step's own, where `retries:` would
    rerun a run signalled before the time limit inside the same job (tests/test_slurm_checkpoint.py)."""
    return retries(config, rule_name) if workflow.is_main_process else None


packing_file = partial(packings.packing_file, config)  # packing_file(name, ext="h5")
PACKING_SPECS = packings.specs(config)  # packing id -> spec of every packing a rule may make (ladder rungs included)


def scene_packing(scene, key="packing"):
    """The packing a scene's section names under `key` ([] when the scene is not run)."""
    return packing_file(config[scene][key]) if enabled(config, scene) else []


def run_pattern(runs):
    """A wildcard constraint matching exactly these run ids."""
    return "|".join(runs) if runs else "no_runs"


def plan_lookup(plan_function, *wildcard_names, study=None):
    """Input or params function: `plan_function(config, *those wildcards)`, after the check of `study` if given (an
    optional study of plan.checks.DEFERRED, checked only when one of its jobs is planned)."""
    def lookup(wildcards):
        if study:
            require(study, config)
        return plan_function(config, *(getattr(wildcards, name) for name in wildcard_names))
    return lookup


def params_of(plan_params, *wildcard_names, study=None):
    """Params function: plan_lookup's parameters of a job as JSON."""
    lookup = plan_lookup(plan_params, *wildcard_names, study=study)
    return lambda wildcards: to_json(lookup(wildcards))


get_packer_args = plan_lookup(lambda config, pid: packings.packer_args(PACKING_SPECS[pid]), "packing_id")
get_gengeo_args = plan_lookup(lambda config, pid: packings.gengeo_args(PACKING_SPECS[pid]), "packing_id")


# ------------------------------------------------------------------------------------------------
# The scenes' runs, the stability sweep and the radius ratio: wildcards -> the plan's parameters
def get_run_params(scene):
    """Params function of a scene's run rule whose wildcard is the run id (`run_id`; a new scene needs no adapter)."""
    return params_of(SCENES[scene].run_params, "run_id")


get_uniaxial_params = params_of(uniaxial_compression.run_params, "set_id")
get_stretching_params = params_of(lambda config, model, v: stretching.run_params(config, f"{model}_v{v}"), "model", "vlabel")
get_calving_params = params_of(calving.run_params, "scenario")
get_calving_settle_params = params_of(calving.settle_params)
get_stability_params = params_of(stability.run_params, "run")
get_radius_ratio_params = params_of(radius_ratio.run_params, "packing", "set_id", study="radius_ratio")


# ------------------------------------------------------------------------------------------------
# Ladder (rules/ladder.smk): every rung is its scene's own run rule on a scaled packing, dt fraction or rate
def ladder_checked(wildcards=None):
    require("ladder", config)
    return []


def get_ladder_packing(scene, which=0):
    return plan_lookup(lambda config, rung: ladder.packing_file(config, scene, rung, which), "rung", study="ladder")


def get_ladder_params(scene):
    return params_of(lambda config, rung: ladder.run_params(config, scene, rung), "rung", study="ladder")


def ladder_arg(wildcards=None):
    """--ladder for the table scripts whose claims carry the ladder's resolution error ('' before `snakemake ladder`)."""
    path = ladder.table_on_disk(config)
    return f"--ladder {path}" if path else ""


get_ladder_water = plan_lookup(ladder.water_settled, "rung")
ladder_digest = plan_lookup(ladder.table_digest)  # a param of the tables that read --ladder: a rerun ladder reruns them


# ------------------------------------------------------------------------------------------------
# Seed scatter (rules/uncertainty.smk): a case of the default study on the packing of another seed
def get_uncertainty_packing(scene):
    return plan_lookup(lambda config, case, seed: uncertainty.packing_file(config, scene, case, int(seed)), "case", "seed")


def get_uncertainty_params(scene):
    return params_of(lambda config, case, seed: uncertainty.run_params(config, scene, case, int(seed)), "case", "seed")


def get_seed_scatter(wildcards):
    """The seed-scatter table every claims table reads ([] when the config asks for no seeds)."""
    return uncertainty.outputs(config)[:1]


def scatter_arg(wildcards, input):
    """--scatter for a table script (nothing without a scatter table: its claims say 'no seed scatter measured')."""
    scatter = getattr(input, "scatter", [])
    return f"--scatter {scatter}" if scatter else ""


# ------------------------------------------------------------------------------------------------
# Engine comparison (rules/engine_comparison.smk): every ESyS run through esys_scripts/launch.py, its ranks on `workers`
# cores of their own (the master's MPI wait spins otherwise, one core more per job), killed whole after timeout_minutes
ESYS_LAUNCH_PARAMS = {"python": PYTHON, "workers": lambda wildcards: engine_comparison.esys(config)["workers"],
                      "timeout": lambda wildcards: engine_comparison.esys(config)["timeout_minutes"]}
ESYS_LAUNCH = ("{params.python} esys_scripts/launch.py --workers {params.workers} --timeout-minutes {params.timeout}"
               " {input.scene} --packing {input.packing} --params {params.run:q} --out {output.record} > {log} 2>&1")
get_esys_compression_params = params_of(engine_comparison.compression_params, "packing", "set_id", study="engine_comparison")
get_esys_brazilian_params = params_of(engine_comparison.brazilian_params, "packing", study="engine_comparison")
get_esys_stretching_params = params_of(lambda config, model, v, tag: engine_comparison.stretching_params(
    config, f"{model}_v{v}", tag), "model", "vlabel", "seed_tag", study="engine_comparison")
get_esys_calving_params = params_of(engine_comparison.calving_params, "scenario", study="engine_comparison")


# ------------------------------------------------------------------------------------------------
# Calibration (rules/calibration.smk): the lookups of Snakemake's checkpoints (a batch's samples, an iteration's
# state) are here; everything else in plan/calibration.py.
def calibration_samples_file(name, batch):
    """samples.csv of a batch, after its checkpoint ran (raises Snakemake's IncompleteCheckpointException before)."""
    if batch == "verify":
        return checkpoints.calibration_verify_samples.get(name=name).output.samples
    return checkpoints.calibration_samples.get(name=name, batch=batch).output.samples


def calibration_iterations(name):
    """The iterations up to the stop rule, each planned once the update before it ran (its checkpoint)."""
    return calibration.iterations_until_stop(config, name, lambda k: checkpoints.calibration_update.get(
        name=name, batch=f"iter{k}").output.state)


def get_calibration_collect_inputs(wildcards):
    if wildcards.batch == "truth":
        return {"records": calibration.records(config, wildcards.name, "truth")}
    samples = calibration_samples_file(wildcards.name, wildcards.batch)
    return {"records": calibration.records(config, wildcards.name, wildcards.batch, samples), "samples": samples}


def get_calibration_posterior_inputs(wildcards):
    return calibration.posterior_inputs(config, wildcards.name, calibration_iterations(wildcards.name))


def get_calibration_table_inputs(wildcards):
    calibration_samples_file(wildcards.name, "verify")  # the verification sample is proposed first
    return calibration.table_inputs(config, wildcards.name)


def get_calibration_step_spec(*keys):
    """Params function: the spec's `keys` only (a changed iteration limit, e.g., reruns no proposal and no run)."""
    return params_of(lambda config, name: calibration.step_spec(config, name, keys), "name")


def get_calibration_packing(scene):
    return lambda wildcards: packing_file(calibration.packing_name(config, wildcards.name, scene))


def calibration_input(key):
    """Params function: input `key` as shell words ('' while a checkpoint it depends on has not run: a dry run)."""
    def words(wildcards, input):
        value = getattr(input, key) if key in input.keys() else ""
        return value if isinstance(value, str) else " ".join(value)
    return words


# the input of the calibrate target (no other job needs it): planned and checked only when requested; without a
# calibration in the config the check says how to give one
calibration_targets = plan_lookup(calibration.outputs, study="calibrate")


# ------------------------------------------------------------------------------------------------
# Sample size (rules/sample_size.smk) and the cohesion search (rules/calving_cohesion.smk): the compression run rules
# (YADE's and ESyS's) on the study's cylinders by size; the calving run rule at the cohesions of `calving_cohesion`
def get_sample_size_params(engine):
    return params_of(lambda config, pid, set_id: sample_size.run_params(config, engine, pid, set_id),
                     "packing_id", "set_id", study="sample_size")


def get_sample_size_packing(ext="h5"):
    return plan_lookup(lambda config, pid: sample_size.packing_file(config, pid, ext), "packing_id")


get_calving_cohesion_params = params_of(calving_cohesion.params_of, "scenario", "cohesion", study="calving_cohesion")
# the calving_cohesion target's, likewise: a section that does not fit the calving scene is refused before any job
calving_cohesion_targets = plan_lookup(calving_cohesion.outputs, study="calving_cohesion")
