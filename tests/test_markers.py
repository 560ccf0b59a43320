"""The markers behind `make test-fast` (pytest.ini): every test module decides them, and a test that starts YADE,
ESyS, GenGeo, Snakemake or Slurm without its marker fails (tests/conftest.py)."""
import ast
import glob
import os
import sys

import pytest

from conftest import NEEDS, ROOT, RUNNING, MarkedPopen, missing_marker

pytestmark = []  # needs neither an engine nor Snakemake


class Item:
    """A stand-in test item carrying the given markers."""

    nodeid = "tests/test_x.py::test_x"

    def __init__(self, *names):
        self.names = names

    def iter_markers(self):
        return [getattr(pytest.mark, n).mark for n in self.names]


def module_pytestmark(path):
    """The module-level `pytestmark = ...` of a test file, as source text (None without one)."""
    with open(path) as f:
        tree = ast.parse(f.read())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "pytestmark" for t in node.targets):
            return ast.unparse(node.value)
    return None


def test_every_test_module_decides_its_markers():
    paths = sorted(glob.glob(os.path.join(ROOT, "tests", "test_*.py")))
    assert len(paths) > 30
    undecided = [os.path.basename(p) for p in paths if module_pytestmark(p) is None]
    assert not undecided, f"no module-level pytestmark (an empty list where no test needs a marker): {undecided}"


def test_markers_used_are_the_registered_ones(pytestconfig):
    registered = {line.split(":")[0].strip() for line in pytestconfig.getini("markers")}
    assert set(NEEDS) | {"study_size"} <= registered


@pytest.mark.parametrize("argv, markers, lacking", [
    (["/usr/bin/yade", "-n", "-j1", "-x", "scene.py"], (), "engine"),
    (["/usr/bin/yade", "-n", "-x", "scene.py"], ("engine",), None),
    (["/usr/bin/python3", "packing/gengeo_packing.py", "--shape", "box"], (), "engine"),
    ([sys.executable, "esys_scripts/launch.py", "--workers", "1", "x.py"], ("workflow",), "engine"),
    (["mpirun", "-np", "2", "esysparticle", "x.py"], (), "engine"),
    ([".venv/bin/snakemake", "-n", "all"], ("engine",), "workflow"),
    ([sys.executable, "-m", "snakemake", "-n"], (), "workflow"),
    (["sbatch", "job.sh"], ("engine", "workflow"), "slurm"),
    ("yade --version", (), "engine"),
    ([sys.executable, "-c", "print(1)"], (), None),
    (["pgrep", "-f", "tests/esys/misbehaves.py hang"], (), None),
])
def test_which_marker_a_command_line_needs(argv, markers, lacking):
    assert missing_marker(argv, set(markers)) == lacking


def test_an_unmarked_test_cannot_start_yade_and_a_marked_one_can():
    RUNNING.append(Item())
    try:
        with pytest.raises(pytest.fail.Exception, match="not marked `engine`"):
            MarkedPopen(["yade", "--version"])  # refused before anything starts
        assert MarkedPopen(["true"]).wait() == 0
    finally:
        RUNNING.pop()
    RUNNING.append(Item("workflow"))
    try:
        with pytest.raises(pytest.fail.Exception, match="not marked `engine`"):
            MarkedPopen(["/usr/bin/python3", os.path.join(ROOT, "packing", "gengeo_packing.py")])
    finally:
        RUNNING.pop()
