# Brittle fracture with YADE: a reproduction of Klejment (2020), see README.md.
#
#   snakemake --profile profiles/default                 the whole default (laptop-scale) study
#   snakemake --profile profiles/default tables --config tables_only=True   tables and figures from finished records only
#   snakemake --configfile config/smoke.yaml ...         the tiny scenario the integration tests run

from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"

# Every job in the workflow's image when config `container.image` is set (docs/container.md; with
# --software-deployment-method apptainer, as in profiles/slurm-apptainer); empty: no container.
if config.get("container", {}).get("image"):
    from snakemake.settings.types import DeploymentMethod

    if DeploymentMethod.APPTAINER not in workflow.deployment_settings.deployment_method:
        raise WorkflowError("config container.image needs --software-deployment-method apptainer (profiles/slurm-apptainer)")

    container: config["container"]["image"]


report: "report/workflow.rst"  # `make report`: results/report.html, every table and figure flagged report() in rules/


include: "rules/common.smk"
include: "rules/packing.smk"
include: "rules/uniaxial_compression.smk"
include: "rules/calving.smk"
include: "rules/brazilian.smk"
include: "rules/stretching.smk"
include: "rules/uncertainty.smk"
include: "rules/claims.smk"
include: "rules/ladder.smk"
include: "rules/audit.smk"
include: "rules/stability.smk"
include: "rules/radius_ratio.smk"
include: "rules/engine_comparison.smk"
include: "rules/sample_size.smk"  # the headline at the study's resolution (uses the ESyS rule above); `snakemake sample_size`
include: "rules/calibration.smk"
include: "rules/calving_cohesion.smk"  # the ice cohesion of the design goals; `snakemake calving_cohesion`


rule all:
    default_target: True
    input:
        study_targets(config),
        claims.outputs(config),  # every verdict in one table; what would decide the undecided ones
        audit.outputs(config),  # the study's settings against its stability bound (no YADE)
        stability.outputs(config),  # the stability sweep (docs/stability.md; about 6 minutes on one core)


rule study:
    # `snakemake study`: the scenes' runs and tables only (no audit, no stability sweep), e.g. on one's own
    # parameter sets and materials (README "Your own material", config/examples/own_material.yaml).
    input:
        study_targets(config),
        claims.outputs(config),


rule calibrate:
    # `snakemake calibrate`: every calibration of config `calibration:` (README "Calibration", docs/calibration.md), e.g.
    # --configfile config/calibration_identify.yaml; not in the default target.
    input:
        calibration_targets,


rule tables:
    # Rebuilds every table and figure from the records on disk; a missing record is an error, not a rerun: with
    # `--config tables_only=True` (make tables) the rule files define no rule that packs or simulates (rules/common.smk).
    input:
        tables_only_required,
        study_targets(config),
        claims.outputs(config),
        audit.outputs(config),
        stability.outputs(config),
