"""Every committed table says what made it: its columns engine_model and tier hold the default config's
(config/config.yaml as the workflow merges it), so a change of the model cannot leave a table behind silently; and the
checks of analysis/tables.py that refuse a stale record or table. No YADE, no Snakemake."""
import glob
import json
import os

import h5py
import pandas as pd
import pytest

from analysis.tables import (PROVENANCE_COLUMNS, ProvenanceError, check_records, check_tables, stamped,
                             with_provenance_line, write_table)
from plan.config import NO_ENGINE, ROOT, load, table_provenance

pytestmark = []  # needs neither an engine nor Snakemake

TABLES = os.path.join(ROOT, "results", "tables")
# Tables made from no engine run (their rules pass table_provenance(config, engine=False)): the packings, GenGeo's
# count density, the audit of the study's printed settings.
ENGINE_FREE = {"packings", "gengeo_count_density", "study_settings_audit"}


def problems(csv_path, provenance, engine_free=()):
    """What is wrong with a table's provenance: missing columns, other values, a Markdown twin that does not say it."""
    name = os.path.splitext(os.path.basename(csv_path))[0]
    expected = dict(provenance, engine_model=NO_ENGINE) if name in engine_free else provenance
    frame = pd.read_csv(csv_path, dtype=str, keep_default_na=False)
    out = []
    for key in PROVENANCE_COLUMNS:
        if key not in frame.columns:
            out.append(f"{name}: no column {key}")
            continue
        other = sorted(set(frame[key]) - {expected[key]})  # a table without rows says it by its columns alone
        if other:
            out.append(f"{name}: {key} {other}, expected {expected[key]!r}")
    md = os.path.splitext(csv_path)[0] + ".md"
    if os.path.exists(md):
        text = open(md).read()
        if not all(key in text and expected[key] in text for key in PROVENANCE_COLUMNS):
            out.append(f"{name}.md: does not name {', '.join(f'{k} {expected[k]}' for k in PROVENANCE_COLUMNS)}")
    return out


def committed_tables():
    return sorted(glob.glob(os.path.join(TABLES, "*.csv")))


def test_the_default_config_names_its_model_and_tier():
    provenance = table_provenance(load())
    assert provenance == {"engine_model": load()["engine_model"], "tier": "laptop"}
    assert table_provenance(load("config/paper.yaml"))["tier"] == "study"
    assert table_provenance(load(), engine=False)["engine_model"] == NO_ENGINE


def test_every_committed_table_names_the_default_configs_model_and_tier():
    provenance = table_provenance(load())
    assert committed_tables(), f"no tables under {TABLES}"
    found = [p for path in committed_tables() for p in problems(path, provenance, ENGINE_FREE)]
    assert not found, ("tables not made with the default config's model and tier (regenerate them, or move them under "
                       "a folder that names what made them):\n" + "\n".join(found))


def test_engine_free_tables_exist_as_named():
    names = {os.path.splitext(os.path.basename(p))[0] for p in committed_tables()}
    assert ENGINE_FREE <= names


# ------------------------------------------------------------------------------------------------
# The checker and the stamp on tables of our own


PROVENANCE = {"engine_model": "esys", "tier": "laptop"}


def written(tmp_path, frame, provenance=PROVENANCE, markdown=None):
    path = str(tmp_path / "t.csv")
    write_table(frame, path, str(tmp_path / "t.md"), provenance=provenance, markdown=markdown)
    return path


def test_a_stamped_table_passes_and_carries_the_columns_first(tmp_path):
    path = written(tmp_path, pd.DataFrame({"a": [1, 2], "b": ["x", "y"]}))
    assert list(pd.read_csv(path).columns) == ["engine_model", "tier", "a", "b"]
    assert problems(path, PROVENANCE) == []


def test_a_table_without_the_columns_fails(tmp_path):
    path = str(tmp_path / "t.csv")
    write_table(pd.DataFrame({"a": [1]}), path, str(tmp_path / "t.md"))
    assert problems(path, PROVENANCE) == ["t: no column engine_model", "t: no column tier",
                                          "t.md: does not name engine_model esys, tier laptop"]


def test_a_table_of_another_model_or_tier_fails(tmp_path):
    path = written(tmp_path, pd.DataFrame({"a": [1]}), provenance={"engine_model": "yade", "tier": "laptop"})
    assert problems(path, PROVENANCE)[0].startswith("t: engine_model ['yade']")
    path = written(tmp_path, pd.DataFrame({"a": [1]}), provenance={"engine_model": "esys", "tier": "study"})
    assert problems(path, PROVENANCE)[0].startswith("t: tier ['study']")


def test_an_engine_free_table_says_none(tmp_path):
    path = written(tmp_path, pd.DataFrame({"a": [1]}), provenance={"engine_model": NO_ENGINE, "tier": "laptop"})
    assert problems(path, PROVENANCE, engine_free={"t"}) == []
    assert problems(path, PROVENANCE)  # not listed as engine-free: 'none' is not the config's model


def test_a_per_row_engine_column_stays_and_must_agree():
    frame = pd.DataFrame({"run": ["a", "b"], "engine_model": ["esys", "esys"]})
    out = stamped(frame, PROVENANCE)
    assert list(out.columns) == ["tier", "run", "engine_model"]
    with pytest.raises(ProvenanceError, match="engine_model yade"):
        stamped(pd.DataFrame({"engine_model": ["esys", "yade"]}), PROVENANCE)


def test_a_markdown_of_its_own_gets_the_provenance_line_under_its_title(tmp_path):
    written(tmp_path, pd.DataFrame({"a": [1]}), markdown="# Title\n\nbody\n")
    assert (tmp_path / "t.md").read_text() == "# Title\n\nMade with engine_model `esys`, tier `laptop`.\n\nbody\n"
    assert with_provenance_line("| a |\n", PROVENANCE).startswith("Made with engine_model `esys`")


def record(path, engine_model=None, engine=None):
    with h5py.File(path, "w") as f:
        f.attrs["params"] = json.dumps({} if engine_model is None else {"engine_model": engine_model})
        if engine:
            f.attrs["engine"] = engine
    return str(path)


def test_a_record_of_another_model_stops_the_table(tmp_path):
    ok = record(tmp_path / "ok.h5", "esys")
    esys_particle = record(tmp_path / "esys.h5", engine="esys-particle")  # ESyS-Particle's own: its rows say so
    check_records([ok, esys_particle], PROVENANCE)
    stale = record(tmp_path / "stale.h5", "yade")
    before_the_key = record(tmp_path / "old.h5")  # made before engine_model existed: YADE's own model
    with pytest.raises(ProvenanceError, match="yade: 2 records"):
        check_records([ok, stale, before_the_key], PROVENANCE)


def test_a_table_read_to_make_another_must_be_of_the_same_model(tmp_path):
    path = written(tmp_path, pd.DataFrame({"a": [1]}), provenance={"engine_model": "yade", "tier": "laptop"})
    with pytest.raises(ProvenanceError, match="engine_model yade"):
        check_tables([path], PROVENANCE)
    unstamped = str(tmp_path / "old.csv")
    pd.DataFrame({"a": [1]}).to_csv(unstamped, index=False)
    check_tables([unstamped], PROVENANCE)  # nothing to compare: the committed-tables test above finds it
