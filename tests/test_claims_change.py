"""claims_before_after (analysis/claims_change.py): which way a verdict moved between two stages, and its cause."""
import pandas as pd

from analysis.claims_change import compare, direction

pytestmark = []  # needs neither an engine nor Snakemake


def test_direction():
    assert direction("reproduced", "reproduced") == ""
    assert direction("partly reproduced", "reproduced") == "closer to the study"
    assert direction("reproduced", "not reproduced") == "further from the study"
    assert direction("reproduced", "undecided (too few points)") == "now undecided"
    assert direction("", "reproduced") == "only after"


def test_cause_is_the_model_change_or_the_claims_own_test(tmp_path):
    before, after = tmp_path / "before", tmp_path / "after"
    before.mkdir()
    after.mkdir()
    pd.DataFrame([{"claim": "c1", "ours": "R^2 0.99", "verdict": "reproduced"},
                  {"claim": "c2", "ours": "x", "verdict": "reproduced"}]).to_csv(before / "brazilian_claims.csv",
                                                                                 index=False)
    pd.DataFrame([{"claim": "c1", "ours": "curvature", "verdict": "undecided (wide)", "test": "curvature test",
                   "uncertainty": "seed sd 25 %"},
                  {"claim": "c2", "ours": "x", "verdict": "reproduced", "test": "t", "uncertainty": "u"}]).to_csv(
        after / "brazilian_claims.csv", index=False)
    frame = compare([("ESyS model", str(before))], str(after)).set_index("claim")
    assert frame.loc["c1", "changed"] == "now undecided"
    assert frame.loc["c1", "why"] == "test: curvature test; uncertainty: seed sd 25 %"
    assert frame.loc["c2", "why"] == ""
    # after a model change the cause is the model's (MODEL_WHY), not the test
    frame = compare([("YADE model", str(before))], str(after)).set_index("claim")
    assert "plate contact" in frame.loc["c1", "why"]
