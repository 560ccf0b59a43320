"""The shared run loop (dem.run_loop.run_until, dem.run_loop.advance) on the real YADE: stops, step cap, no leaked
globals; its progress lines (dem.log.Progress): the step, the share of the nearest planned end, the time left, the
scene's load and intact bonds, in the real YADE and in every scene's log of the smoke study."""
import re

import pytest

from conftest import run_yade, run_yade_json
from yade_scripts.dem import log as dem_log

pytestmark = []  # per test: the time-left arithmetic needs no engine

# step, share of an end, the time left (or, on the last line, the stop), simulated time, the values shown
LINE = re.compile(r"\] step (?P<step>\d+) \((?P<share>\d+\.\d) % of the (?P<end>[^)]+)\), "
                  r"(?:about (?P<left>.+?) left|stops after (?P<took>.+?) of wall time \((?P<reason>.+)\)|"
                  r"time left not known yet); t=\S+ s (?P<values>.*)$")


def progress_lines(text):
    return [m for m in map(LINE.search, text.splitlines()) if m]


def values(match):
    return dict(item.split("=") for item in match["values"].split())


@pytest.mark.engine
def test_run_loop_keeps_the_scene_globals_and_stops_where_asked():
    result = run_yade_json("tests/yade/run_loop_globals.py")
    assert result["stop_reason"] == "done" and result["steps"] == 20
    assert result["iter"] == 27 + 3  # 20 in run_until, 7 in advance, 3 in the plain loop
    assert set(result["after_dem"].values()) == {"scene's own"}, result["after_dem"]
    # the YADE trap the loop's `_dem_` names guard against: a plain stepping function leaks its locals
    assert result["leaked"] == "local of plain_loop"


@pytest.mark.engine
def test_progress_lines_give_the_share_of_the_nearest_end_the_time_left_and_the_values():
    proc = run_yade("tests/yade/run_loop_progress.py")
    lines = progress_lines(proc.stdout)
    planned, plain = [m for m in lines if int(m["step"]) <= 40], [m for m in lines if int(m["step"]) > 40]
    # every 2nd record of 5 steps; the criterion's step 40 is nearer than the step cap 100
    assert [int(m["step"]) for m in planned] == [10, 20, 30, 40], proc.stdout[-3000:]
    assert [m["share"] for m in planned] == ["25.0", "50.0", "75.0", "100.0"]
    assert {m["end"] for m in planned} == {"end at step 40"}
    assert all(m["left"] for m in planned[:-1]) and planned[-1]["reason"] == "done"
    assert [values(m) for m in planned] == [{"load": f"{2.5 * s:g}", "bonds_intact": "7"} for s in (10, 20, 30, 40)]
    # without a Progress: the share of the step cap and every number of the state
    assert plain[0]["end"] == "step cap 120" and plain[0]["share"] == f"{100 * 50 / 120:.1f}"
    assert plain[-1]["reason"] == "step cap 120" and values(plain[-1]) == {"load": "300", "bonds_intact": "7"}


def test_time_left_is_the_rest_of_the_way_at_the_pace_so_far(monkeypatch):
    clock = [100.0]
    monkeypatch.setattr(dem_log.time, "time", lambda: clock[0])
    progress = dem_log.Progress(shown=["stress", ("bonds_intact", lambda s: 1000 - s["broken"])],
                                ends=[lambda s: (s["strain"], 0.05, "strain cap 0.05")])
    progress.open()
    progress.begin({"strain": 0.005, "stress": 1e6, "broken": 0}, 50, 10000)
    clock[0] = 130.0  # 0.005 -> 0.015 in 30 s: the 0.035 left take 105 s
    line = progress.line({"strain": 0.015, "stress": 3.5e6, "broken": 12}, 150, 1e-4, 10000)
    assert line == "step 150 (30.0 % of the strain cap 0.05), about 1 min 45 s left; t=1.000e-04 s " \
                   "stress=3.5e+06 bonds_intact=988"
    # the step cap is the nearer end once its share is larger; the pace is then the steps'
    line = progress.line({"strain": 0.015, "stress": 3.5e6, "broken": 12}, 4050, 1e-4, 10000)
    assert "(40.5 % of the step cap 10000), about 45 s left;" in line  # 4000 steps in 30 s, 5950 to go: 44.6 s
    clock[0] = 4000.0
    assert "stops after 1 h 05 min of wall time (failure)" in progress.line(
        {"strain": 0.02, "stress": 0.0, "broken": 500}, 200, 1e-4, 10000, reason="failure")


@pytest.mark.engine
@pytest.mark.workflow
def test_every_scene_log_has_progress_lines_with_the_load_and_the_intact_bonds(smoke_results):
    load = {"uniaxial_compression": "stress_axial", "brazilian": "load", "stretching": "stress", "calving": "block_y"}
    for scene, key in load.items():
        logs = sorted((smoke_results / "logs" / scene).glob("*.log"))
        logs = [p for p in logs if p.stem != "settle"]
        assert logs, scene
        for path in logs:
            lines = progress_lines(path.read_text())
            assert lines, f"no progress line in {path}"
            last = lines[-1]
            assert last["reason"] and float(last["share"]) > 0, (path, last.group(0))
            assert key in values(last) and int(values(last)["bonds_intact"]) > 0, (path, last.group(0))
            assert all(m["left"] or m["reason"] for m in lines[1:]), path
