"""The summary of every verdict (analysis/claims/summary.py) and the tiers beside it (config claims.tiers): the
summary's counts are the scenes' tables' own, and a second tier's verdicts come in by configuration alone.
Pure Python but the last test, which asks Snakemake's dry run."""
import os

import numpy as np
import pandas as pd
import pytest

from analysis.claim_stats import bounded_verdict
from analysis.claims import record, summary
from conftest import ROOT, snakemake

pytestmark = []  # the tests that run an engine or Snakemake carry their markers

TABLES = os.path.join(ROOT, "results", "tables")
SCENE_TABLES = [os.path.join(TABLES, f"{p}_claims.csv") for p in ("uniaxial", "brazilian", "stretching", "calving")]


def claim(scene, cid, value, band=0.1, threshold=0.5):
    d = record.Decision("share", [value], [band], f">= {threshold}",
                        lambda v, b: bounded_verdict(v[0], b[0], threshold), cases=["c"])
    return record.Claim(scene, cid, f"{cid} holds", "the study's words", "ours", d.verdict(), "test",
                        decision=d, summary_study="about 0.6")


def write_scene(tmp_path, scene, claims, tiers=None):
    path = str(tmp_path / f"{scene}_claims.csv")
    record.write(claims, path, scene, tiers=tiers)
    return path


def test_counts_are_the_scene_tables_own(tmp_path):
    a = write_scene(tmp_path, "a", [claim("a", "high", 0.9), claim("a", "low", 0.1), claim("a", "near", 0.55)])
    b = write_scene(tmp_path, "b", [claim("b", "high", 0.8)])
    table = summary.summary([record.read(a), record.read(b)])
    assert list(table.id) == ["high", "low", "near", "high"]
    grid = summary.counts(table).set_index("scene")
    assert grid.loc["a", "reproduced"] == 1 and grid.loc["a", "not reproduced"] == 1
    assert grid.loc["a", "undecided"] == 1 and grid.loc["b", "reproduced"] == 1
    assert grid.loc["all scenes", "claims"] == 4
    assert table.ours.iloc[0] == "share 0.9 +- 0.1" and table.study.iloc[0] == "about 0.6"


def test_repeated_ids_and_a_rule_that_disagrees_are_refused():
    with pytest.raises(ValueError, match="used twice"):
        record.frame([claim("a", "x", 0.9), claim("a", "x", 0.1)])
    d = record.Decision("share", [0.9], [0.1], ">= 0.5", lambda v, b: bounded_verdict(v[0], b[0], 0.5))
    with pytest.raises(AssertionError, match="decision's rule gives"):
        record.Claim("a", "x", "c", "s", "o", "not reproduced", "t", decision=d)


def test_a_second_tier_adds_its_verdict_column(tmp_path):
    other = tmp_path / "other"
    other.mkdir()
    theirs = write_scene(other, "a", [claim("a", "near", 0.9), claim("a", "only_theirs", 0.9)])
    ours = write_scene(tmp_path, "a", [claim("a", "near", 0.55), claim("a", "only_ours", 0.1)],
                       tiers={"study_scale": theirs})
    table = record.read(ours)
    assert list(table.verdict_study_scale) == ["reproduced", ""]
    assert "study_scale: reproduced" in open(ours.replace(".csv", ".md")).read()
    s = summary.summary([table])
    assert "verdict_study_scale" in s.columns
    assert "Tier study_scale" in summary.markdown(s)


def test_the_committed_summary_counts_equal_the_scene_tables():
    committed = pd.read_csv(os.path.join(TABLES, "claims_summary.csv"), keep_default_na=False)
    scenes = pd.concat([record.read(p) for p in SCENE_TABLES], ignore_index=True)
    assert len(committed) == len(scenes)
    assert list(zip(committed.scene, committed.id, committed.verdict)) == list(zip(scenes.scene, scenes.id,
                                                                                    scenes.verdict))
    assert summary.counts(committed).equals(summary.counts(scenes))
    head = open(os.path.join(TABLES, "claims_summary.md")).read()
    assert summary.counts(scenes).to_markdown(index=False) in head


@pytest.mark.workflow
def test_a_tier_in_the_config_reaches_every_scene_table_rule(tmp_path):
    folder = tmp_path / "decide_tables"
    folder.mkdir()
    proc = snakemake("--dry-run", "--printshellcmds", "--forceall", "--workflow-profile", "none",
                     "--configfile", "config/smoke.yaml", "--config", f"results_dir={tmp_path}/results",
                     f"claims={{'tiers': {{'decide': '{folder}'}}, 'study_scale': ['config/paper.yaml']}}",
                     "--", "study")
    shells = [line for line in proc.stdout.splitlines() if "_tables --records" in line]
    assert len(shells) == 4
    for prefix in ("uniaxial", "brazilian", "stretching", "calving"):
        assert any(f"--tier decide={folder}/{prefix}_claims.csv" in s for s in shells), prefix


def test_the_readme_shows_the_committed_counts():
    committed = pd.read_csv(os.path.join(TABLES, "claims_summary.csv"), keep_default_na=False)
    readme = open(os.path.join(ROOT, "README.md")).read()
    assert summary.counts(committed).to_markdown(index=False) in readme


def test_the_readme_counts_the_decidable_claims_as_the_power_table_does():
    import re

    power = pd.read_csv(os.path.join(TABLES, "claims_power.csv"))
    readme = open(os.path.join(ROOT, "README.md")).read()
    said = re.search(r"(\d+) of the (\d+) are decidable by more samples", readme.replace("\n", " "))
    assert said and (int(said.group(1)), int(said.group(2))) == (int(power.design.notna().sum()), len(power))


def test_a_claim_without_a_value_shows_its_own_words(tmp_path):
    d = record.Decision("share", [np.nan], [0.0], ">= 0.5", lambda v, b: "not testable here")
    c = record.Claim("a", "x", "c", "s", "too few runs", "not testable here", "t", decision=d)
    path = write_scene(tmp_path, "a", [c])
    assert summary.summary([record.read(path)]).ours.iloc[0] == "too few runs"
