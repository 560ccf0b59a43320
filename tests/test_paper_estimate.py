"""config/paper.yaml's resources and docs/cluster.md's paper-scale table cannot go stale:
both are checked against the cost estimate of config/paper.yaml itself (one Snakemake dry run, shared by the tests
of this file; no YADE). Threads are priced as the estimate prices them: core-hours = threads x wall, wall = one
thread's CPU time / the measured speed-up (analysis/cost/thread_speedup.csv).
"""
import os
import re

import pytest

from analysis.cost import estimate, pricing
from analysis.cost.model import ThreadSpeedup
from analysis.cost.scenes import CostModel

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "cluster.md")
BEGIN, END = "<!-- python -m analysis.cost.estimate --config config/paper.yaml --markdown -->", "<!-- end of the estimate -->"


@pytest.fixture(scope="module")
def paper():
    """The estimate of every job of config/paper.yaml, packings counted as before any run (the docs' table)."""
    return pricing.summarize(["config/paper.yaml"], forceall=True, use_files=False)


@pytest.mark.workflow
def test_paper_resources_leave_no_warning(paper):
    """Every rule of the paper plan asks for at least SAFETY x its longest job's wall time (at its threads; with the
    retries a checkpointing scene needs) and its largest job's memory, and every rule has a cost model."""
    assert not paper["warnings"], "\n".join(paper["warnings"])
    assert not paper["unmodelled"], paper["unmodelled"]


@pytest.mark.workflow
def test_paper_threads_are_the_suggested_ones_and_priced(paper):
    """The threads paper.yaml asks for are the estimate's suggestion, and a job at t threads costs t x its wall."""
    for row in paper["rows"]:
        if row["light"] or row["rule"].startswith("packing"):
            continue
        assert row["threads"] == paper["suggestions"][row["key"]][0]["threads"], row["rule"]
        for job, est in row["items"]:
            assert est["threads"] == job["threads"] == row["threads"]
            assert est["core_s"] == pytest.approx(est["threads"] * est["wall_s"])


@pytest.mark.workflow
def test_cluster_doc_table_is_the_estimates(paper):
    """docs/cluster.md's paper-scale table and totals are what `estimate --markdown` prints for config/paper.yaml."""
    with open(DOC) as f:
        doc = f.read()
    m = re.search(re.escape(BEGIN) + r"\n(.*?)\n" + re.escape(END), doc, re.DOTALL)
    assert m, f"{DOC} has no block between {BEGIN!r} and {END!r}"
    assert m.group(1).strip() == estimate.markdown(paper).strip(), (
        "docs/cluster.md is stale: paste the output of `python -m analysis.cost.estimate --config config/paper.yaml "
        "--markdown` between its markers")


class _SpeedupOnly(CostModel):
    """A cost model with nothing but a thread speed-up table (what add_wall_time and the suggestion read)."""

    def __init__(self, path):
        self.speedup = ThreadSpeedup(path)


def _speedup_model(tmp_path, speedup):
    path = tmp_path / "thread_speedup.csv"
    path.write_text("scene,particles,threads,speedup\n"
                    f"uniaxial_compression,1000,2,{speedup}\nuniaxial_compression,100000,2,{speedup}\n")
    return _SpeedupOnly(str(path))


def test_threads_cost_their_cores_and_pay_only_on_long_jobs(tmp_path):
    model = _speedup_model(tmp_path, 1.6)
    est = {"scene": "uniaxial_compression", "particles": 50000, "cpu_s": 100 * 3600.0, "cpu_s_upper": 200 * 3600.0,
           "setup_s": 3600.0, "mem_mb": 4000.0, "checkpointed": True}
    two = model.add_wall_time(dict(est), 2)
    assert two["wall_s"] == pytest.approx(3600 + 99 * 3600 / 1.6) and two["core_s"] == pytest.approx(2 * two["wall_s"])
    one = model.add_wall_time(dict(est), 1)
    assert one["wall_s"] == one["core_s"] == est["cpu_s"]
    unmeasured = model.add_wall_time(dict(est, scene="calving"), 2)  # no speed-up measured: no gain, two cores
    assert unmeasured["wall_s"] == est["cpu_s"] and unmeasured["core_s"] == 2 * est["cpu_s"]
    # a run longer than one Slurm job gets the threads that pay (efficiency 0.8 >= MIN_EFFICIENCY) ...
    r = pricing.suggested_resources([({}, est)], 30, model)
    assert r["threads"] == 2 and r["runtime"] == pricing.MAX_JOB_MINUTES
    assert r["retries"] == -(-pricing.SAFETY * two["wall_s"] / 60 // (pricing.MAX_JOB_MINUTES - 30))
    # ... a short one, or one whose speed-up does not pay, stays on one thread
    assert pricing.suggested_resources([({}, dict(est, cpu_s=3600.0, setup_s=60.0))], 30, model)["threads"] == 1
    slow = _speedup_model(tmp_path, 1.2)
    assert pricing.suggested_resources([({}, est)], 30, slow)["threads"] == 1
    # a run that cannot resume gets the whole runtime it needs, at the threads that pay
    plain = dict(est, checkpointed=False)
    r = pricing.suggested_resources([({}, plain)], 30, model)
    assert r["threads"] == 2 and r["runtime"] == -(-pricing.SAFETY * two["wall_s"] / 60 // 1) and "retries" not in r
