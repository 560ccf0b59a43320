"""Writing the report tables: every table goes out as CSV and, where asked, as Markdown, through temporary files.

The claims tables have a record type of their own (analysis/claims/record.py), written through write_table too.

Provenance: every table under results/tables says what made it, in its first columns `engine_model` (the DEM model
of the YADE runs it reads, plan.config.NO_ENGINE for a table made from no engine run) and `tier` (the config's
packing scale). A table rule passes plan.config.table_provenance as `--provenance JSON`; `provenance(args)` reads it
and refuses any record (--records) made with another model, so a stale record cannot make a table that names the
new one (tests/test_table_provenance.py checks every committed table against config/config.yaml).
"""
import argparse
import json
import os

PROVENANCE_COLUMNS = ("engine_model", "tier")


class ProvenanceError(SystemExit):
    """A record or table made with another engine model (or tier) than the table it would go into is stamped with."""


def stamped(frame, provenance):
    """`frame` with the PROVENANCE_COLUMNS first; a column the rows already carry (a per-row engine_model) stays where
    it is and must hold the stamped value in every row."""
    out = frame.copy()
    for key in reversed(PROVENANCE_COLUMNS):
        value = provenance[key]
        if key in out.columns:
            other = sorted(set(out[key].dropna().astype(str)) - {value})
            if other:
                raise ProvenanceError(f"rows with {key} {', '.join(other)} in a table made with {key} {value}")
        else:
            out.insert(0, key, value)
    return out


def provenance_line(provenance):
    return "Made with " + ", ".join(f"{key} `{provenance[key]}`" for key in PROVENANCE_COLUMNS) + "."


def with_provenance_line(markdown, provenance):
    """A Markdown text of its own (not the frame's) with the provenance line under its title (or first)."""
    head, _, rest = markdown.partition("\n")
    if head.startswith("# "):
        body = rest.lstrip("\n")
        return f"{head}\n\n{provenance_line(provenance)}\n\n{body}"
    return f"{provenance_line(provenance)}\n\n{markdown}"


def write_table(frame, csv_path, md_path=None, float_format="%.4g", markdown=None, provenance=None):
    """Write `frame` as CSV (and Markdown: `markdown`, or the frame's own) through temporary files, so a failure
    leaves no half table. With `provenance` ({engine_model, tier}) the table carries it (stamped), a Markdown of its
    own as a line under its title."""
    if provenance is not None:
        frame = stamped(frame, provenance)
        if markdown is not None:
            markdown = with_provenance_line(markdown, provenance)
    os.makedirs(os.path.dirname(os.path.abspath(csv_path)), exist_ok=True)
    tmp = csv_path + ".tmp"
    frame.to_csv(tmp, index=False, float_format=float_format)
    os.replace(tmp, csv_path)
    if md_path:
        tmp = md_path + ".tmp"
        with open(tmp, "w") as f:
            f.write(markdown if markdown is not None else frame.to_markdown(index=False, floatfmt=".4g") + "\n")
        os.replace(tmp, md_path)


def add_provenance_argument(parser):
    parser.add_argument("--provenance", required=True, type=json.loads, metavar="JSON",
                        help="what made the tables, {engine_model, tier} (plan.config.table_provenance)")
    return parser


def check_records(paths, provenance):
    """Stop unless every YADE record of `paths` was made with the stamped engine_model (ESyS-Particle's own records,
    engine 'esys-particle', go by a per-row engine column of their tables)."""
    from analysis.records import ESYS_PARTICLE, engine_model, read_attrs

    stale = {}
    for path in paths:
        model = engine_model(read_attrs(path))
        if model not in (provenance["engine_model"], ESYS_PARTICLE):
            stale.setdefault(model, []).append(path)
    if stale:
        raise ProvenanceError(
            f"records made with another engine_model than the config's {provenance['engine_model']!r} (rerun them, or "
            "move the tables they made under a folder that says so): "
            + "; ".join(f"{model}: {len(p)} records, e.g. {p[0]}" for model, p in sorted(stale.items())))


def check_tables(paths, provenance):
    """Stop unless every table of `paths` that carries the PROVENANCE_COLUMNS holds the stamped values (a table read
    to make another: the claims tables of the summary, the designs of the power table)."""
    import pandas as pd

    for path in paths:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False)
        for key in PROVENANCE_COLUMNS:
            other = sorted(set(frame[key]) - {provenance[key]}) if key in frame.columns else []
            if other:
                raise ProvenanceError(f"{path}: {key} {', '.join(other)}, not {provenance[key]!r} as the table made "
                                      "from it (make it again first)")


def provenance(args):
    """The --provenance of a table script's arguments, after checking against it its --records and its --scatter (the
    seed-scatter table its bands come from), where it has them."""
    check_records(getattr(args, "records", None) or [], args.provenance)
    scatter = getattr(args, "scatter", None)
    check_tables([scatter] if scatter and os.path.exists(scatter) else [], args.provenance)
    return args.provenance


def save_figure(fig, path):
    """Save a matplotlib figure atomically, then close it."""
    import matplotlib.pyplot as plt

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def table_parser(doc, reference=True):
    """Command line shared by the table scripts: --records, [--reference], --tables, --figures, --provenance."""
    parser = argparse.ArgumentParser(description=doc.strip().split("\n")[0])
    parser.add_argument("--records", nargs="+", required=True, help="HDF5 records of finished runs")
    if reference:
        parser.add_argument("--reference", required=True, help="folder of the study's tables (CSV)")
    parser.add_argument("--tables", required=True, help="folder for the CSV and Markdown tables")
    parser.add_argument("--figures", required=True, help="folder for the PNG figures")
    parser.add_argument("--tier", action="append", default=[], metavar="NAME=CSV",
                        help="a further tier's claims table of this scene: its verdicts beside ours (config claims.tiers)")
    return add_provenance_argument(parser)


def tiers(pairs):
    """{name: path} of the --tier NAME=CSV arguments."""
    out = {}
    for pair in pairs:
        name, sep, path = pair.partition("=")
        if not sep or not name or not path:
            raise SystemExit(f"--tier {pair!r}: expected NAME=path/to/<scene>_claims.csv")
        out[name] = path
    return out
