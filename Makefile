# Two commands do all the set-up on a fresh Debian 12 machine:
#   make study   installs what is missing, then runs the whole default (laptop-scale) study
#   make test    installs what is missing, then runs the test suite
# Both are idempotent: the install steps are stamp files that are only rebuilt when their inputs change.

SHELL := /bin/bash
VENV ?= .venv
# GrainLearning 2.0.5 needs numpy < 2; the workflow's venv has numpy 2 (snakemake-executor-plugin-slurm 2.8.0 needs
# numpy >= 2.4.5), so the calibration's GrainLearning steps get a venv of their own (config grainlearning.python).
VENV_GL ?= .venv-gl
# The venv is built on Debian's own python3, the same interpreter YADE embeds.
PYTHON ?= /usr/bin/python3
SNAKEMAKE := $(VENV)/bin/snakemake
CORES ?= 2
CONFIG ?= config/config.yaml
# the calibrations `make calibrate` runs (README "Calibration"): the two worked examples
CALIBRATION ?= config/calibration_identify.yaml config/calibration_sandstone.yaml
DEBIAN_PACKAGES := $(shell grep -v '^#' container/debian-packages.txt)
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: help study test test-fast report bench tables ladder uncertainty engine calibrate estimate estimate-check lint install clean-runs

help:  ## this list
	@grep -E '^[a-z][a-z-]*:.*## ' $(MAKEFILE_LIST) | sed -E 's/^([a-z-]+):.*## /\1\t/' | awk -F'\t' '{printf "  make %-22s %s\n", $$1, $$2}'

install: $(VENV)/.installed $(VENV_GL)/.installed .debian-installed  ## Debian's yade, GenGeo, ESyS-Particle and the two venvs (each step only when missing)

# YADE scripts, GenGeo (python3-gengeo, the packer) and ESyS-Particle 2.3.5 (esys-particle, esys_scripts/) run on
# Debian's system Python: Debian's python3 packages only.
.debian-installed: container/debian-packages.txt
	@missing=""; for p in $(DEBIAN_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	@yade --version 2>/dev/null | head -1 || (echo "yade not runnable after install" && exit 1)
	@touch $@

# Debian's chromium opens the HTML report in tests/test_report.py (the test suite's only use of it, so not in the
# study's package list or the container)
.chromium-installed:
	@command -v chromium >/dev/null 2>&1 || { echo "installing Debian's chromium (the report's browser test)"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends chromium; }
	@touch $@

$(VENV)/.installed: requirements.txt | .debian-installed
	@test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q --disable-pip-version-check -r requirements.txt
	@touch $@

$(VENV_GL)/.installed: requirements-calibration.txt | .debian-installed
	@test -x $(VENV_GL)/bin/python || $(PYTHON) -m venv $(VENV_GL)
	$(VENV_GL)/bin/pip install -q --disable-pip-version-check -r requirements-calibration.txt
	@touch $@

study: install  ## the whole default (laptop-scale) study: every scene, table and figure (CONFIG=... for another)
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) --cores $(CORES)

test: install .chromium-installed  ## the test suite: real YADE, real Slurm, the report in a real browser (about 20 min)
	$(VENV)/bin/python -m pytest tests -v -ra

# The tests that run no engine, no Snakemake and no Slurm (pytest.ini's markers); the install is make test's venv step
test-fast: $(VENV)/.installed  ## the tests that need neither YADE, ESyS, GenGeo, Snakemake nor Slurm (a few minutes)
	$(VENV)/bin/python -m pytest tests -q -m "not engine and not workflow and not slurm and not study_size"

bench: install  ## speed figures: throughput, YADE against ESyS, profile, checkpoint sizes, threads (prints, asserts nothing)
	$(VENV)/bin/python analysis/cost/benchmark.py --config $(CONFIG)
	$(VENV)/bin/python analysis/cost/bench_esys.py --config $(CONFIG)
	$(VENV)/bin/python analysis/cost/profile_scene.py --config $(CONFIG)
	$(VENV)/bin/python analysis/cost/bench_checkpoint.py
	# YADE's OpenMP speed-up on the study's packings (about 18 min; analysis/cost/thread_speedup.csv, read by the estimate)
	$(VENV)/bin/python analysis/cost/bench_threads.py --config config/paper.yaml

# Error against run time: every scene's resolution ladder (results/tables/error_vs_runtime*.csv, README.md)
ladder: install  ## error against run time: every scene's resolution ladder
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) --cores $(CORES) ladder

# The seed scatter behind every verdict alone (results/tables/seed_scatter.csv; `make study` builds it for the claims)
uncertainty: install  ## the seed scatter behind every verdict
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) --cores $(CORES) uncertainty

# ESyS-Particle 2.3.5 beside YADE (results/tables/engine_comparison.csv|md; docs/engine_comparison.md)
engine: install  ## ESyS-Particle 2.3.5 beside YADE on the same packings
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) --cores $(CORES) engine_comparison

# Micro parameters from macro targets, GrainLearning driving the runs (results/calibration/, docs/calibration.md)
calibrate: install  ## micro parameters from macro targets (GrainLearning)
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) $(CALIBRATION) --cores $(CORES) calibrate

# Rebuild every table and figure from finished records only (no simulation is rerun).
tables: install  ## every table and figure again from finished records (no simulation)
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) --cores $(CORES) tables --config tables_only=True

# Snakemake's HTML report of a finished study (front text report/workflow.rst, each flagged table and figure with its
# caption, report/report.css); nothing is rerun, a missing table is an error
REPORT ?= results/report.html
report: install  ## the HTML report of a finished study: every table and figure with its caption, the claims summary first (REPORT=results/report.html)
	$(SNAKEMAKE) --profile profiles/default --configfile $(CONFIG) --report $(REPORT) --report-stylesheet report/report.css

# Planned jobs, core-hours and memory per rule before a cluster run: make estimate CONFIG=config/paper.yaml
estimate: install  ## planned jobs, core-hours and memory per rule (CONFIG=config/paper.yaml for the study's scale)
	$(VENV)/bin/python -m analysis.cost.estimate --config $(CONFIG)

# The estimate against real runs of every scene at two sizes (results/tables/estimate_check.csv|md; about 30 min)
estimate-check: install  ## the estimate against real runs of every scene (about 30 min)
	$(VENV)/bin/python -m analysis.cost.estimate --check

lint: install  ## snakemake --lint
	$(SNAKEMAKE) --lint --configfile $(CONFIG)

# The container's package list and venvs are the tested ones (container/test.sh, docs/container.md; needs root; 7 min
# with a fresh root, 3 min reusing it): a Debian 12 root from container/debian-packages.txt runs the smoke study,
# whose tables must be those of the host's smoke run
container-test: install  ## the container's package list and venvs, tested in a Debian 12 root (root, 3-7 min)
	container/test.sh

.PHONY: container-test

# A study-size Brazilian disc (21,469 particles) in 3-minute jobs through profiles/slurm on the single-node Slurm of
# cluster/slurm_up.sh: cut by Slurm's signal, resumed from its checkpoint, its record equal to an uncut run's
# (tests/test_slurm_checkpoint.py; needs root; about 8 minutes, docs/cluster.md)
slurm-checkpoint-test: install  ## a study-size disc cut by Slurm and resumed (root, about 8 min)
	$(VENV)/bin/python -m pytest -m study_size tests/test_slurm_checkpoint.py -v -s

.PHONY: slurm-checkpoint-test
