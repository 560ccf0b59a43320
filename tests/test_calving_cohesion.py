"""The cohesion search of the calving design goals (docs/calving_cohesion.md): the table's logic on
synthetic record attributes, the config checks, and that config.yaml uses the committed table's choice."""
import copy
import math
import os

import pytest
import yaml

from analysis import calving_cohesion as cc
from analysis.claims import calving as calving_claims
from conftest import ROOT, default_config
from plan import calving_cohesion as plan_cc
from plan.checks import ConfigError, require, validate_config

pytestmark = []  # needs neither an engine nor Snakemake

TABLE = os.path.join(ROOT, "results", "tables", "calving_cohesion.csv")


def attrs(scenario, cohesion, detached=True, kept=1.0, fragments_ge3=5, largest=0.1, status="ok"):
    """The record attributes analysis/calving_cohesion.py reads, as yade_scripts/calving.py writes them."""
    return {"params": {"scenario": scenario, "ice": {"cohesion_Pa": cohesion}}, "status": status,
            "stop_reason": "end: 0.5 s after impact" if detached else "no break-off", "detached": detached,
            "main_body_kept_fraction": kept, "falling_fragments": fragments_ge3 + 3,
            "falling_fragments_ge3": fragments_ge3, "largest_fragment_share": largest, "wall_seconds": 12.0}


def physical(scenario, cohesion):
    """A caricature of the physics: too weak, the main body falls; too strong, the overhang holds and the block does
    not shatter; in between all three goals hold."""
    if cohesion < 8e5:
        return attrs(scenario, cohesion, kept=0.4)
    if cohesion > 1.5e6:
        return attrs(scenario, cohesion, detached=False, fragments_ge3=0, largest=float("nan"))
    return attrs(scenario, cohesion)


GRID = [5e5, 7e5, 1e6, 1.4e6, 2e6]


def rows(make, scenarios=("h5_L10", "h10_L11"), grid=GRID):
    return [cc.goals_row(make(s, c)) for s in scenarios for c in grid]


def test_goal_thresholds_are_the_claims_own():
    assert cc.KEPT_FRACTION is calving_claims.KEPT_FRACTION
    assert cc.PIECE_SHARE is calving_claims.PIECE_SHARE
    assert cc.breaks_into_pieces is calving_claims.breaks_into_pieces


def test_each_goal_from_the_attributes():
    k = calving_claims.KEPT_FRACTION
    assert cc.goals_row(attrs("h5_L10", 1e6))["meets_all"]
    assert cc.goals_row(attrs("h5_L10", 1e6, kept=k))["main_body_kept"]  # >= the threshold
    assert not cc.goals_row(attrs("h5_L10", 1e6, kept=k - 1e-3))["main_body_kept"]
    assert not cc.goals_row(attrs("h5_L10", 1e6, detached=False))["meets_all"]
    # pieces: two fragments of >= 3, or the largest below the share
    assert cc.goals_row(attrs("h5_L10", 1e6, fragments_ge3=2, largest=0.9))["breaks_into_pieces"]
    assert cc.goals_row(attrs("h5_L10", 1e6, fragments_ge3=1, largest=calving_claims.PIECE_SHARE - 0.01))["breaks_into_pieces"]
    one_block = cc.goals_row(attrs("h5_L10", 1e6, fragments_ge3=1, largest=0.95))
    assert not one_block["breaks_into_pieces"] and not one_block["meets_all"]
    assert not cc.goals_row(attrs("h5_L10", 1e6, fragments_ge3=0, largest=float("nan")))["breaks_into_pieces"]
    assert not cc.goals_row(attrs("h5_L10", 1e6, status="unstable"))["meets_all"]


def test_only_the_middle_admissible_is_chosen():
    choice = cc.choose(rows(physical))
    assert choice["admissible"] == [1e6, 1.4e6]
    assert choice["chosen"] == 1e6  # the centre of 0.84-1.67e6 is as far from both: a tie, to the study's side
    assert choice["interval"] == (1e6, 1.4e6)
    assert (choice["failing_below"], choice["failing_above"]) == (7e5, 2e6)

    def only_middle(s, c):
        return physical(s, c) if c == 1.4e6 else attrs(s, c, kept=0.5)

    choice = cc.choose(rows(only_middle))
    assert choice["admissible"] == [1.4e6] and choice["chosen"] == 1.4e6
    assert choice["interval"] == (1.4e6, 1.4e6) and (choice["failing_below"], choice["failing_above"]) == (1e6, 2e6)


def test_equal_runs_tie_to_the_study_side_then_the_larger():
    def not_1e6(s, c):
        return attrs(s, c, kept=0.5) if c == 1e6 else attrs(s, c)

    choice = cc.choose(rows(not_1e6, grid=[7e5, 1e6, 1.4e6]))
    assert choice["chosen"] == 1.4e6  # log(1.4) < log(1/0.7)
    assert "also admissible" in choice["note"]
    choice = cc.choose(rows(not_1e6, grid=[5e5, 1e6, 2e6]))
    assert choice["chosen"] == 2e6


def test_the_centre_not_the_edge_nearest_the_study():
    def weak_at_1e6(s, c):
        return attrs(s, c, kept=0.5) if c <= 1e6 else attrs(s, c)

    grid = [1e6, 2e6, 4e6, 8e6]
    choice = cc.choose(rows(weak_at_1e6, grid=grid))
    assert choice["admissible"] == [2e6, 4e6, 8e6]
    # bounds sqrt(1e6 x 2e6) and the open end 8e6: centre 3.4e6; 2e6, the admissible value nearest the study's 1e6,
    # is the one a little weaker scenario would push out
    assert choice["chosen"] == 4e6 and "open end" in choice["note"]


def test_every_scenario_must_meet_all_goals():
    def main_body_falls_at_h10(s, c):
        return attrs(s, c, kept=0.3) if s == "h10_L11" else attrs(s, c)

    choice = cc.choose(rows(main_body_falls_at_h10))  # the negative control: the main body falls
    assert choice["admissible"] == [] and choice["chosen"] is None


def test_none_admissible_is_reported_as_none(tmp_path):
    frame, choice = cc.table(rows(lambda s, c: attrs(s, c, kept=0.5)))
    assert choice["chosen"] is None and cc.NONE_ADMISSIBLE in choice["note"]
    row = frame[frame.row == "choice"].iloc[0]
    assert math.isnan(row.cohesion_Pa) and row.admissible_Pa == "none" and not row.meets_all
    out = tmp_path / "calving_cohesion.csv"
    cc.write_table(frame, str(out), str(tmp_path / "calving_cohesion.md"), markdown=cc.markdown(frame, choice))
    assert cc.chosen_cohesion(str(out)) is None
    assert "None admissible" in (tmp_path / "calving_cohesion.md").read_text()


def test_table_round_trip(tmp_path):
    frame, choice = cc.table(rows(physical))
    assert list(frame.row) == ["run"] * 10 + ["choice"]
    out = tmp_path / "t.csv"
    cc.write_table(frame, str(out), None, float_format=cc.FLOAT_FORMAT)
    assert cc.chosen_cohesion(str(out)) == 1e6
    grid = [1.23456e6, 1.5e6]
    frame, choice = cc.table(rows(lambda s, c: attrs(s, c), grid=grid))
    cc.write_table(frame, str(out), None, float_format=cc.FLOAT_FORMAT)
    assert cc.chosen_cohesion(str(out)) == 1.23456e6  # the %g label's digits survive the CSV


def test_plan_runs_and_params():
    config = default_config()
    runs = plan_cc.runs(config)
    section = config["calving_cohesion"]
    assert "h5_L10_C1e+06" in runs and len(runs) == len(section["scenarios"]) * len(section["cohesions_Pa"])
    p = plan_cc.params_of(config, "h5_L10", "%g" % section["cohesions_Pa"][1])
    assert p["ice"]["cohesion_Pa"] == section["cohesions_Pa"][1] and p["after_impact_s"] == config["calving_cohesion"]["after_impact_s"]
    assert config["calving"]["ice"]["cohesion_Pa"] == default_config()["calving"]["ice"]["cohesion_Pa"]  # unchanged
    assert plan_cc.record(config, "h5_L10", 5e5).endswith("runs/calving_cohesion/h5_L10_C500000.h5")  # the %g label
    require("calving_cohesion", config)


def test_bad_scenario_names_the_key():
    config = default_config()
    config["calving_cohesion"]["scenarios"] = ["h5_L10", "h7_L10"]
    with pytest.raises(ConfigError) as info:
        require("calving_cohesion", config)
    assert "calving_cohesion.scenarios" in str(info.value) and "'h7_L10'" in str(info.value)
    assert "h5_L10" in str(info.value)  # the allowed ones are listed


@pytest.mark.parametrize("key, value, words", [
    ("cohesions_Pa", [1e6, -1e5], "calving_cohesion.cohesions_Pa.1"),
    ("cohesions_Pa", [1e6, 1e6], "calving_cohesion.cohesions_Pa': [1000000.0, 1000000.0] repeats a value"),
    ("after_impact_s", 0, "calving_cohesion.after_impact_s"),
    ("scenarios", ["five"], "calving_cohesion.scenarios.0"),
])
def test_schema_names_the_key(key, value, words):
    config = default_config()
    config["calving_cohesion"][key] = value
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    assert words in str(info.value)


def test_no_section_or_no_calving_scene_is_refused():
    config = default_config()
    del config["calving_cohesion"]
    validate_config(config)  # optional at start
    with pytest.raises(ConfigError, match="calving_cohesion"):
        require("calving_cohesion", config)
    config = default_config()
    config["scenes"] = ["uniaxial_compression"]
    with pytest.raises(ConfigError, match="calving scene is not in scenes"):
        require("calving_cohesion", config)


def test_smoke_section_fits_the_smoke_scenario():
    from plan.config import load

    require("calving_cohesion", load("config/smoke.yaml"))


def test_config_uses_the_tables_choice():
    if not os.path.exists(TABLE):
        pytest.skip("results/tables/calving_cohesion.csv is absent: `snakemake calving_cohesion` has not been run "
                    "and committed, so config.yaml's calving.ice.cohesion_Pa is not yet the search's choice")
    with open(os.path.join(ROOT, "config", "config.yaml")) as f:
        config = yaml.safe_load(f)
    chosen = cc.chosen_cohesion(TABLE)
    if chosen is None:
        pytest.skip("the committed search found no admissible cohesion (its choice row says so): config.yaml's "
                    "calving.ice.cohesion_Pa is not this search's result")
    assert config["calving"]["ice"]["cohesion_Pa"] == pytest.approx(chosen, rel=1e-12)
    import pandas as pd

    runs = pd.read_csv(TABLE).query("row == 'run'")
    searched = copy.deepcopy(config["calving_cohesion"])
    assert sorted(set(runs.scenario)) == sorted(searched["scenarios"])
    assert sorted(set(runs.cohesion_Pa)) == sorted(float(c) for c in searched["cohesions_Pa"])
