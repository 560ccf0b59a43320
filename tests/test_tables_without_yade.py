"""`snakemake tables` rebuilds every table and figure from finished records, with YADE unavailable;
`snakemake --report` then builds the HTML report from them.

After the finished smoke run (`smoke_results`), its tables and figures are deleted and rebuilt with
yade.executable pointing at a program that does not exist and with no `yade` on PATH: no simulation
or packing job may run, the records and packings stay untouched, and the rebuilt tables are the same
in content as the ones the full run made.
"""
import os
import shutil

import pytest

from conftest import snakemake
from test_slurm_profile import _files, _table

pytestmark = [pytest.mark.engine, pytest.mark.workflow]


def _path_without_yade(tmp_path):
    """A PATH with the venv and symlinks to every program on the current PATH except yade*."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for directory in os.environ.get("PATH", "").split(os.pathsep):
        if not os.path.isdir(directory):
            continue
        for name in os.listdir(directory):
            target = os.path.join(directory, name)
            if name.startswith("yade") or (bin_dir / name).exists() or not os.access(target, os.X_OK):
                continue
            (bin_dir / name).symlink_to(target)
    return str(bin_dir)


def test_tables_and_report_without_yade(smoke_results, tmp_path, monkeypatch):
    outputs = {d: _files(smoke_results / d) for d in ("tables", "figures")}
    assert outputs["tables"] and outputs["figures"]
    before = {d: {name: _table(smoke_results / d / name) for name in outputs[d]} for d in ("tables",)}
    sources = {p: os.stat(smoke_results / p).st_mtime_ns for d in ("runs", "packings")
               for p in (os.path.join(d, f) for f in _files(smoke_results / d))}
    assert any(p.startswith("runs") for p in sources)
    for d in ("tables", "figures"):
        shutil.rmtree(smoke_results / d)

    no_yade = tmp_path / "no_yade.yaml"
    no_yade.write_text("yade:\n  executable: /nonexistent/yade\n")
    monkeypatch.setenv("PATH", _path_without_yade(tmp_path))
    assert shutil.which("yade") is None
    args = ("--configfile", "config/smoke.yaml", str(no_yade), "--config", f"results_dir={smoke_results}", "tables_only=True")
    proc = snakemake("tables", "--profile", "profiles/default", "--cores", "2", *args)
    ran = [line.split()[-1].rstrip(":") for line in proc.stdout.splitlines()
           if line.startswith(("rule ", "localrule "))]
    assert ran, proc.stdout[-3000:]
    simulations = [r for r in ran if r in ("packing", "packing_gengeo") or r.endswith(("_run", "_settle"))]
    assert not simulations, f"`snakemake tables` ran simulations: {simulations}\n{proc.stdout[-3000:]}"
    assert "Nothing to be done" not in proc.stdout

    for d in ("tables", "figures"):
        assert _files(smoke_results / d) == outputs[d], d
    for name in outputs["tables"]:
        assert _table(smoke_results / "tables" / name) == before["tables"][name], name
    for p, mtime in sources.items():
        assert os.stat(smoke_results / p).st_mtime_ns == mtime, f"{p} was rewritten"

    report = tmp_path / "report.html"
    proc = snakemake("--report", str(report), "--profile", "profiles/default", *args)
    assert report.exists(), proc.stdout[-3000:]
    html = report.read_text(errors="replace")
    assert len(html) > 50_000
    for name in outputs["figures"]:
        assert os.path.basename(name) in html, f"{name} missing from the report"
    assert "uniaxial_micro_macro.csv" in html
