"""Writing the report tables: every table goes out as CSV and, where asked, as Markdown.

Claims tables (one row per finding of the study) share the columns of CLAIM_COLUMNS:
claim, study (what the study says, with its number where it gives one), ours (our measured figure),
uncertainty (how far ours could move: the seed scatter of analysis/uncertainty.py, the ladder's resolution error
where one exists, and what the test read), range_study and range_ours (the range a claim across a parameter was
judged over, the study's and ours), verdict ('reproduced', 'partly reproduced', 'not reproduced', 'undecided
(why)' when the data cannot tell the claim from its alternative, 'not testable here', or 'not applicable (why)'
when the runs have no data the claim needs, e.g. one's own sets of which none broke: README "Your own
material"), test (the decision rule, fixed before any comparison; analysis/claim_stats.py), note.
"""
import argparse
import os

import pandas as pd

CLAIM_COLUMNS = ["claim", "study", "ours", "uncertainty", "range_study", "range_ours", "verdict", "test", "note"]
VERDICTS = ("reproduced", "partly reproduced", "not reproduced", "not testable here")


def is_verdict(text):
    """One of the verdict words above, or 'undecided (why)' / 'not applicable (why)'."""
    return text in VERDICTS or text.startswith(("undecided (", "not applicable ("))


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


def claims_frame(rows):
    """Claims table from a list of dicts with the keys of CLAIM_COLUMNS."""
    frame = pd.DataFrame(rows)
    for column in CLAIM_COLUMNS:
        if column not in frame:
            frame[column] = ""
    return frame[CLAIM_COLUMNS]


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
    return parser
