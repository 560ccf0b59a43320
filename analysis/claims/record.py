"""The claim record every scene's claims are built as, and the claims table it is written to.

A `Claim` is one finding of the study judged on our runs: what the study says, what we measured, the verdict and
the test that gave it. Its `Decision` holds the numbers that decided the verdict (the value, its uncertainty band,
the threshold) and the claim's own rule as a function of them, so that the verdict can be judged again under
another design (more seeds per case, more points over the range judged: analysis/claims/power.py) without a
second copy of the rule. `Claim.row()` is one row of a claims table (COLUMNS); `write` writes a scene's table as
CSV and Markdown, with a verdict column per further tier (config `claims.tiers`).
"""
import math
import os
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
import pandas as pd

from analysis.tables import write_table

COLUMNS = ["scene", "id", "claim", "study", "study_value", "ours", "uncertainty", "band", "range_study", "range_ours",
           "verdict", "test", "decided_by", "value", "threshold", "basis", "note"]
BASES = ("seeds", "points", "none")
# The verdict words (analysis/claim_stats.py); the summary counts a verdict by its first word group.
VERDICT_KINDS = ("reproduced", "partly reproduced", "not reproduced", "undecided", "not testable here",
                 "not applicable")


def verdict_kind(verdict):
    """'undecided (why)' -> 'undecided', 'not applicable (why)' -> 'not applicable', else the verdict itself."""
    for kind in ("undecided", "not applicable"):
        if verdict.startswith(kind):
            return kind
    if verdict not in VERDICT_KINDS:
        raise ValueError(f"not a verdict: {verdict!r} (one of {', '.join(VERDICT_KINDS)})")
    return verdict


def is_verdict(text):
    """One of the verdict words, with its '(why)' where it takes one."""
    return text in VERDICT_KINDS and text not in ("undecided", "not applicable") or text.startswith(
        ("undecided (", "not applicable ("))


def is_undecided(verdict):
    return verdict.startswith("undecided")


@dataclass
class Decision:
    """The numbers a verdict was decided on, and the claim's rule as a function of them.

    `values` and `bands` hold one entry per case judged (one for a claim on one number: a slope, a ratio); a band
    is the half-width of the value's uncertainty as the verdict read it (0: none). `judge(values, bands)` is the
    claim's own rule and must give the claim's verdict on today's numbers (Claim checks it).

    `basis` says what a band shrinks with: 'seeds' (each band is claim_stats.SEED_SD_FACTOR x the seed sd of one
    run of its case: more seeds per case average it down), 'points' (the band is a fit's interval over `points`
    points, `dof` degrees of freedom: more points over the range judged narrow it), 'none' (no band: more samples
    do not move the verdict). `cases` are the seed-scatter cases (or, for 'points', the runs of the fit) a design
    repeats; `shown` is the index of the value the table shows (the one nearest its threshold, in band units).
    `floors` is the part of each band that more samples do not shrink (the ladder's resolution error added to a
    seed band; 0 by default). For 'points', `x` are today's abscissae of the fit (in the fitted variable, e.g.
    log v) and `degree` the power of the coefficient judged (1: a slope, 2: a curvature): a design of more points
    spreads them evenly over the same range, and its interval follows from the fit's design matrix; without `x`
    the interval is taken to shrink as sqrt(points / n).
    """
    quantity: str
    values: tuple
    bands: tuple
    threshold: str
    judge: Callable
    basis: str = "seeds"
    cases: tuple = ()
    points: int = 0
    dof: int = 0
    t_based: bool = True
    shown: Optional[int] = None
    floors: tuple = ()
    x: tuple = ()
    degree: int = 1

    def __post_init__(self):
        self.values = np.atleast_1d(np.asarray(self.values, float))
        self.bands = np.atleast_1d(np.asarray(self.bands, float))
        self.bands = np.where(np.isfinite(self.bands), np.abs(self.bands), 0.0)
        if self.bands.shape != self.values.shape:
            raise ValueError(f"{self.quantity}: {len(self.values)} values but {len(self.bands)} bands")
        if self.basis not in BASES:
            raise ValueError(f"{self.quantity}: basis {self.basis!r} is not one of {BASES}")
        self.cases = tuple(str(c) for c in self.cases)
        floors = np.zeros_like(self.values) if not len(self.floors) else np.asarray(self.floors, float)
        self.floors = np.minimum(np.where(np.isfinite(floors), np.abs(floors), 0.0), self.bands)
        self.x = np.asarray(self.x, float)

    def verdict(self, values=None, bands=None):
        return self.judge(self.values if values is None else values, self.bands if bands is None else bands)

    @property
    def index(self):
        """The case whose value and band the table shows: `shown` (the scene picks the decisive one), else the first."""
        return 0 if self.shown is None else int(self.shown)

    @property
    def value(self):
        return float(self.values[self.index]) if len(self.values) else math.nan

    @property
    def band(self):
        return float(self.bands[self.index]) if len(self.bands) else math.nan


@dataclass
class Claim:
    """One claim of the study judged on our runs (the columns of COLUMNS; `summary_study` is the study's value in
    a few words for claims_summary)."""
    scene: str
    id: str
    claim: str
    study: str
    ours: str
    verdict: str
    test: str
    uncertainty: str = ""
    range_study: str = ""
    range_ours: str = ""
    note: str = ""
    decision: Optional[Decision] = None
    summary_study: str = ""

    def __post_init__(self):
        verdict_kind(self.verdict)
        if self.decision is not None and not self.verdict.startswith(("not applicable", "not testable")):
            again = self.decision.verdict()
            if again != self.verdict:
                raise AssertionError(f"{self.scene}/{self.id}: the decision's rule gives {again!r} on today's numbers, "
                                     f"the claim says {self.verdict!r}")

    def row(self):
        d = self.decision
        return {"scene": self.scene, "id": self.id, "claim": self.claim, "study": self.study,
                "study_value": self.summary_study, "ours": self.ours,
                "uncertainty": self.uncertainty, "band": d.band if d is not None else math.nan,
                "range_study": self.range_study, "range_ours": self.range_ours, "verdict": self.verdict,
                "test": self.test, "decided_by": d.quantity if d is not None else "",
                "value": d.value if d is not None else math.nan, "threshold": d.threshold if d is not None else "",
                "basis": d.basis if d is not None else "none", "note": self.note}


def frame(claims):
    """The claims table of a list of Claims (COLUMNS, in the given order); ids must be unique."""
    ids = [c.id for c in claims]
    repeated = sorted({i for i in ids if ids.count(i) > 1})
    if repeated:
        raise ValueError(f"claim ids used twice: {', '.join(repeated)}")
    return pd.DataFrame([c.row() for c in claims], columns=COLUMNS)


def tier_label(name):
    return f"verdict_{name}"


def add_tiers(table, tiers):
    """Beside the table's own verdict, one column `verdict_<tier>` per further tier {name: claims CSV path}: that
    tier's verdict of the same claim id ('' where the tier has no such claim, 'no table <path>' where its table is
    missing)."""
    out = table.copy()
    for name, path in tiers.items():
        if not os.path.exists(path):
            out[tier_label(name)] = f"no table {path}"
            continue
        other = pd.read_csv(path, keep_default_na=False, usecols=["id", "verdict"]).set_index("id").verdict
        out[tier_label(name)] = [other.get(i, "") for i in out.id]
    return out


def markdown(table, title):
    """A claims table as Markdown: one section per claim (the table's prose columns do not fit a grid)."""
    lines = [f"# {title}", "", f"{len(table)} claims; verdict counts: "
             + ", ".join(f"{k} {n}" for k, n in table.verdict.map(verdict_kind).value_counts().items()), ""]
    tier_columns = [c for c in table.columns if c.startswith("verdict_")]
    for _, r in table.iterrows():
        lines += [f"## {r['id']}: {r['claim']}", "", f"**Verdict: {r['verdict']}**"
                  + "".join(f"; {c[len('verdict_'):]}: {r[c]}" for c in tier_columns), ""]
        for column, label in (("study", "Study"), ("ours", "Ours"), ("uncertainty", "Uncertainty"),
                              ("range_study", "Range (study)"), ("range_ours", "Range (ours)"), ("test", "Test"),
                              ("note", "Note")):
            if str(r[column]):
                lines.append(f"- {label}: {r[column]}")
        if r["decided_by"]:
            band = r["band"]
            lines.append(f"- Decided by: {r['decided_by']} = {_number(r['value'])}"
                         + (f" +- {_number(band)}" if isinstance(band, float) and band > 0 else "")
                         + f" against {r['threshold']} (band from: {r['basis']})")
        lines.append("")
    return "\n".join(lines)


def _number(x):
    return "nan" if not np.isfinite(x) else f"{x:.4g}"


def designs_path(csv_path):
    """<scene>_claims.csv -> <scene>_claims_designs.csv: what would decide its undecided claims (power.py)."""
    return os.path.splitext(csv_path)[0] + "_designs.csv"


def write(claims, csv_path, title, tiers=None, provenance=None):
    """Write a scene's claims as CSV and its Markdown twin (same name, .md), with the further tiers' verdicts, and
    the designs that would decide its undecided claims (designs_path); both carry `provenance` (analysis/tables.py)."""
    from analysis.claims import power  # power judges claims again: it imports this module

    table = add_tiers(frame(claims), tiers or {})
    write_table(table, csv_path, os.path.splitext(csv_path)[0] + ".md", markdown=markdown(table, title),
                provenance=provenance)
    power.write_designs(claims, designs_path(csv_path), provenance=provenance)
    return table


def read(path):
    return pd.read_csv(path, keep_default_na=False, dtype=str)
