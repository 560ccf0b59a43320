"""plan/ sits below analysis/ and the workflow: no module of plan/ imports analysis/ or Snakemake (an AST scan, so
an import inside a function counts too)."""
import ast
import glob
import os

import pytest

from conftest import ROOT

pytestmark = []  # needs neither an engine nor Snakemake

PLAN = os.path.join(ROOT, "plan")
FORBIDDEN = ("analysis", "snakemake")


def imported_modules(path):
    """Every module an `import` or `from ... import` of the file names, at any depth (relative imports as '.x')."""
    with open(path) as f:
        tree = ast.parse(f.read(), filename=path)
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            names.append("." * node.level + (node.module or ""))
    return names


def upward_imports(folder):
    """{file: [forbidden modules it imports]} of the package's files that import one."""
    found = {}
    for path in sorted(glob.glob(os.path.join(folder, "*.py"))):
        bad = [m for m in imported_modules(path) if m.split(".")[0] in FORBIDDEN]
        if bad:
            found[os.path.relpath(path, ROOT)] = bad
    return found


def test_the_scan_sees_imports_inside_functions(tmp_path):
    (tmp_path / "lazy.py").write_text("import os\n\ndef f():\n    from analysis.tables import write_table\n")
    (tmp_path / "clean.py").write_text("from plan.config import results\n")
    assert upward_imports(str(tmp_path)) == {os.path.relpath(str(tmp_path / "lazy.py"), ROOT): ["analysis.tables"]}


@pytest.mark.parametrize("forbidden", FORBIDDEN)
def test_plan_imports_neither_analysis_nor_snakemake(forbidden):
    assert glob.glob(os.path.join(PLAN, "*.py"))
    found = {path: bad for path, bad in upward_imports(PLAN).items() if any(m.split(".")[0] == forbidden for m in bad)}
    assert not found, f"plan/ imports {forbidden}: {found} (move what plan/ needs into plan/)"
