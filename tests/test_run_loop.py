"""The shared run loop (dem.run_loop.run_until, dem.run_loop.advance) on the real YADE: stops, step cap, no leaked globals."""
from conftest import run_yade_json


def test_run_loop_keeps_the_scene_globals_and_stops_where_asked():
    result = run_yade_json("tests/yade/run_loop_globals.py")
    assert result["stop_reason"] == "done" and result["steps"] == 20
    assert result["iter"] == 27 + 3  # 20 in run_until, 7 in advance, 3 in the plain loop
    assert set(result["after_dem"].values()) == {"scene's own"}, result["after_dem"]
    # the YADE trap the loop's `_dem_` names guard against: a plain stepping function leaks its locals
    assert result["leaked"] == "local of plain_loop"
