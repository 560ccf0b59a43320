"""Writing the report tables: every table goes out as CSV and, where asked, as Markdown, through temporary files.

The claims tables have a record type of their own (analysis/claims/record.py), written through write_table too.
"""
import argparse
import os


def write_table(frame, csv_path, md_path=None, float_format="%.4g", markdown=None):
    """Write `frame` as CSV (and Markdown: `markdown`, or the frame's own) through temporary files, so a failure
    leaves no half table."""
    os.makedirs(os.path.dirname(os.path.abspath(csv_path)), exist_ok=True)
    tmp = csv_path + ".tmp"
    frame.to_csv(tmp, index=False, float_format=float_format)
    os.replace(tmp, csv_path)
    if md_path:
        tmp = md_path + ".tmp"
        with open(tmp, "w") as f:
            f.write(markdown if markdown is not None else frame.to_markdown(index=False, floatfmt=".4g") + "\n")
        os.replace(tmp, md_path)


def save_figure(fig, path):
    """Save a matplotlib figure atomically, then close it."""
    import matplotlib.pyplot as plt

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def table_parser(doc, reference=True):
    """Command line shared by the table scripts: --records, [--reference], --tables, --figures."""
    parser = argparse.ArgumentParser(description=doc.strip().split("\n")[0])
    parser.add_argument("--records", nargs="+", required=True, help="HDF5 records of finished runs")
    if reference:
        parser.add_argument("--reference", required=True, help="folder of the study's tables (CSV)")
    parser.add_argument("--tables", required=True, help="folder for the CSV and Markdown tables")
    parser.add_argument("--figures", required=True, help="folder for the PNG figures")
    parser.add_argument("--tier", action="append", default=[], metavar="NAME=CSV",
                        help="a further tier's claims table of this scene: its verdicts beside ours (config claims.tiers)")
    return parser


def tiers(pairs):
    """{name: path} of the --tier NAME=CSV arguments."""
    out = {}
    for pair in pairs:
        name, sep, path = pair.partition("=")
        if not sep or not name or not path:
            raise SystemExit(f"--tier {pair!r}: expected NAME=path/to/<scene>_claims.csv")
        out[name] = path
    return out
