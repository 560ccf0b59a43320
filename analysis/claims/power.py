"""What would decide each undecided claim: the smallest design that decides it in TARGET_POWER of draws.

A claim is undecided when the band of the number it reads straddles the claim's threshold. Its `Decision` (record.py)
holds today's values, their bands and the claim's own rule; a design is judged by drawing, many times, what that
design would measure if today's values were the true ones:
- basis 'seeds' (each band is SEED_SD_FACTOR x the seed sd of one run): m seeds per case. A draw takes the mean of
  m seeds (normal, sd / sqrt(m)) and its band t(0.975, m - 1) x s / sqrt(m), s drawn from the chi distribution of
  m - 1 degrees of freedom (the band shrinks with the standard error and the t quantile of the seeds' dof);
- basis 'points' (the band is a fit's interval over n points, n - dof parameters): n points spread evenly over the
  range judged today. A draw takes the estimate with the standard error the fit's design matrix gives those points
  (se_ratio) and its interval from the t quantile of the new dof (with the residuals' chi-square scatter) or, for
  seed-weighted fits, the normal quantile;
- the part of a band that no sample shrinks (`floors`: a resolution error) stays as it is.
The design is the smallest m (or n) on DESIGN_GRID whose draws decide the claim (any verdict but 'undecided') in at
least TARGET_POWER of them, beyond the draws' own noise; none up to the grid's end: 'not decidable by more samples',
with the power reached there (a value on its threshold is decided in about 5 % of draws, whatever the design; below
ON_THRESHOLD the table says so).

    python -m analysis.claims.power --designs results/tables/*_claims_designs.csv \
        --scatter results/tables/seed_scatter.csv --config config/config.yaml \
        --study-config config/config.yaml config/paper.yaml --table results/tables/claims_power.csv \
        --provenance '{"engine_model": "esys", "tier": "laptop"}'

The scene table scripts write each scene's designs (`write_designs`, the numbers alone: the rule is code); the
command prices them with the cost model (analysis/claims/cost.py) and writes claims_power.csv|md.
"""
import argparse
import math
import os

import numpy as np
import pandas as pd
from scipy import stats

from analysis.claim_stats import LEVEL, SEED_SD_FACTOR
from analysis.claims.record import is_undecided
from analysis.tables import add_provenance_argument, check_tables, write_table

TARGET_POWER = 0.9
DRAWS = 2000
DESIGN_GRID = (2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 40, 48, 64)
RNG_SEED = 20201  # the draws are reproducible: the same table from the same claims
ON_THRESHOLD = 0.25  # below this power at the largest design the value is read as sitting on its threshold
DESIGN_COLUMNS = ["scene", "id", "claim", "verdict", "decided_by", "threshold", "value", "band", "basis", "today",
                  "design", "power", "expected_verdict", "decidable", "cases", "note"]
Q = stats.norm.ppf(0.5 + LEVEL / 2)


def _t(dof):
    return stats.t.ppf(0.5 + LEVEL / 2, dof)


def today(decision):
    """Today's design: 1 run per case (the default run, band SEED_SD_FACTOR sd) or the fit's points."""
    return 1 if decision.basis == "seeds" else int(decision.points)


def grid(decision):
    start = today(decision)
    return [n for n in DESIGN_GRID if n > start and (decision.basis != "points" or n - _params(decision) >= 1)]


def _params(decision):
    return int(decision.points - decision.dof)


def se_ratio(decision, n):
    """Standard error of the judged coefficient with n points spread evenly over today's range, over today's: from
    the fit's design matrix [1, u, ..., u^degree] (u: the abscissa mapped onto [-1, 1]), or sqrt(points / n) when
    the decision gives no abscissae."""
    x = decision.x[np.isfinite(decision.x)] if len(decision.x) else decision.x
    if len(x) < decision.degree + 1 or np.ptp(x) == 0:
        return math.sqrt(decision.points / n)

    def variance(u):
        design = np.vander(u, decision.degree + 1, increasing=True)
        return np.linalg.inv(design.T @ design)[decision.degree, decision.degree]
    u0 = 2.0 * (x - x.min()) / np.ptp(x) - 1.0
    return math.sqrt(variance(np.linspace(-1.0, 1.0, n)) / variance(u0))


def standard_errors(decision, n):
    """(standard error of each value, the band's quantile, the dof of its scatter or None) under design `n`: for
    seeds the mean of n seeds (sd / sqrt(n), t with n - 1 dof); for points the fit's (se_ratio) with its own t or,
    seed-weighted, normal quantile."""
    shrinking = decision.bands - decision.floors
    if decision.basis == "seeds":
        return shrinking / SEED_SD_FACTOR / math.sqrt(n), _t(n - 1), n - 1
    if not decision.t_based:
        return shrinking / Q * se_ratio(decision, n), Q, None
    dof = n - _params(decision)
    return shrinking / _t(decision.dof) * se_ratio(decision, n), _t(dof), dof


def draw(decision, n, draws, rng):
    """`draws` (values, bands) pairs that design `n` would measure if today's values were true."""
    se, q, dof = standard_errors(decision, n)
    z = rng.standard_normal((draws, len(decision.values)))
    scatter = np.ones(z.shape) if dof is None else np.sqrt(rng.chisquare(dof, z.shape) / dof)
    return decision.values + se * z, q * se * scatter + decision.floors


def expected_bands(decision, n):
    """The bands design `n` gives at today's values and scatter (no draw)."""
    se, q, _ = standard_errors(decision, n)
    return q * se + decision.floors


def power(decision, n, draws=DRAWS, rng=None):
    """Share of draws of design `n` in which the claim's rule gives a verdict other than 'undecided'."""
    rng = np.random.default_rng(RNG_SEED) if rng is None else rng
    values, bands = draw(decision, n, draws, rng)
    decided = sum(not is_undecided(decision.judge(v, b)) for v, b in zip(values, bands))
    return decided / draws


def enough(p, draws):
    """The power reaches TARGET_POWER beyond the draws' own noise (its one-sided 95 % lower bound)."""
    return p - stats.norm.ppf(0.95) * math.sqrt(max(p * (1 - p), 1e-12) / draws) >= TARGET_POWER


def design(decision, draws=DRAWS, seed=RNG_SEED):
    """{design, power, decidable, expected_verdict} of the smallest design on the grid that decides the claim in
    TARGET_POWER of draws; decidable False (design = the grid's end) when none does."""
    if decision.basis == "none":
        return {"design": None, "power": math.nan, "decidable": False,
                "expected_verdict": decision.verdict(), "why": "its verdict reads no band: more samples do not move it"}
    candidates = grid(decision)
    if not candidates:
        return {"design": None, "power": math.nan, "decidable": False, "expected_verdict": decision.verdict(),
                "why": "no larger design on the grid"}
    rng = np.random.default_rng(seed)
    last = None
    for n in candidates:
        p = power(decision, n, draws, rng)
        last = (n, p)
        if enough(p, draws):
            return {"design": n, "power": p, "decidable": True,
                    "expected_verdict": decision.judge(decision.values, expected_bands(decision, n)), "why": ""}
    n, p = last
    unit = "seeds per case" if decision.basis == "seeds" else "points"
    if np.any(decision.floors > 0) and is_undecided(decision.judge(decision.values, decision.floors)):
        why = "the resolution error alone straddles the threshold"
    elif p < ON_THRESHOLD:
        why = f"the value sits on its threshold ({100 * p:.0f} % of draws decide at {n} {unit})"
    else:
        why = f"{100 * p:.0f} % of draws decide at {n} {unit}, the largest design tried"
    return {"design": None, "power": p, "decidable": False, "expected_verdict": decision.judge(
        decision.values, expected_bands(decision, n)), "why": why}


def design_rows(claims, draws=DRAWS):
    """One row per undecided claim (DESIGN_COLUMNS)."""
    rows = []
    for c in claims:
        if not is_undecided(c.verdict):
            continue
        d = c.decision
        if d is None:
            rows.append({"scene": c.scene, "id": c.id, "claim": c.claim, "verdict": c.verdict, "basis": "none",
                         "decidable": False, "note": "no decision recorded"})
            continue
        out = design(d, draws)
        unit = "seeds per case" if d.basis == "seeds" else "points"
        rows.append({"scene": c.scene, "id": c.id, "claim": c.claim, "verdict": c.verdict, "decided_by": d.quantity,
                     "threshold": d.threshold, "value": d.value, "band": d.band, "basis": d.basis,
                     "today": today(d), "design": out["design"], "power": out["power"],
                     "expected_verdict": out["expected_verdict"], "decidable": out["decidable"],
                     "cases": " ".join(d.cases),
                     "note": (f"{out['design']} {unit}" if out["decidable"] else "not decidable by more samples: "
                              + out["why"])})
    return pd.DataFrame(rows, columns=DESIGN_COLUMNS)


def write_designs(claims, path, draws=DRAWS, provenance=None):
    """A scene's designs table (read by the claims_power rule)."""
    write_table(design_rows(claims, draws), path, float_format="%.6g", provenance=provenance)


# ------------------------------------------------------------------------------------------------
# Pricing the designs (rule claims_power)

POWER_COLUMNS = ["scene", "id", "claim", "decided_by", "threshold", "value", "band", "basis", "today", "design",
                 "power", "extra_runs", "core_h_default", "core_h_study", "expected_verdict", "note"]


def seeds_measured(scatter, case):
    """Seeds of `case` in the seed-scatter table (1: the default run alone)."""
    if scatter is None or not len(scatter):
        return 1
    f = scatter[scatter["case"].astype(str) == str(case)]
    return int(f.n.max()) if len(f) else 1


def extra_runs(row, scatter):
    """{case: runs to add} of a design row: m - the seeds measured per case, or the points to add (spread over
    the cases' runs for pricing)."""
    cases = str(row["cases"]).split() if isinstance(row["cases"], str) else []
    if not row["decidable"] or not cases:
        return {}
    n = int(row["design"])
    if row["basis"] == "seeds":
        return {c: max(0, n - seeds_measured(scatter, c)) for c in cases}
    add = n - int(row["today"])
    return {c: add / len(cases) for c in cases}


def price(designs, scatter, cost_default, cost_study):
    """The power table: the designs with their extra runs and core-hours at both scales ({case: core-h per run})."""
    rows = []
    for _, r in designs.iterrows():
        runs = extra_runs(r, scatter)
        missing = [c for c in runs if c not in cost_default]

        def total(costs):
            known = [k * costs[c] for c, k in runs.items() if c in costs]
            return sum(known) if runs and len(known) == len(runs) else math.nan
        note = r["note"]
        if r["basis"] == "points" and runs:
            note += " spread evenly over the range judged today, each priced as the mean run of today's points"
        if missing:
            note += f"; no cost model for {', '.join(missing)}"
        rows.append({**{k: r[k] for k in r.index if k in POWER_COLUMNS},
                     "extra_runs": sum(runs.values()) if runs else math.nan,
                     "core_h_default": total(cost_default), "core_h_study": total(cost_study), "note": note})
    return pd.DataFrame(rows, columns=POWER_COLUMNS)


def power_markdown(table):
    decidable = table[table.design.notna()]
    lines = ["# What would decide each undecided claim", "",
             f"{len(table)} undecided claims; {len(decidable)} decidable by more samples within "
             f"{DESIGN_GRID[-1]} seeds per case or points, in {100 * TARGET_POWER:.0f} % of {DRAWS} draws from the "
             "measured scatter if today's values held (analysis/claims/power.py). Core-hours from the cost model "
             "(analysis/cost/) at the default scale (config/config.yaml) and at the study's (config/paper.yaml).",
             "", table.to_markdown(index=False, floatfmt=".3g"), ""]
    return "\n".join(lines)


def main(argv=None):
    from analysis.claims.cost import run_costs

    parser = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    parser.add_argument("--designs", nargs="+", required=True, help="<scene>_claims_designs.csv of every scene")
    parser.add_argument("--scatter", help="seed_scatter.csv (the seeds measured per case)")
    parser.add_argument("--config", nargs="+", default=["config/config.yaml"], help="the default scale's config")
    parser.add_argument("--study-config", nargs="+", default=["config/config.yaml", "config/paper.yaml"],
                        help="the study scale's config files")
    parser.add_argument("--table", required=True)
    add_provenance_argument(parser)
    a = parser.parse_args(argv)
    check_tables(a.designs + ([a.scatter] if a.scatter and os.path.exists(a.scatter) else []), a.provenance)
    designs = pd.concat([pd.read_csv(p, keep_default_na=False, na_values=[""]) for p in a.designs], ignore_index=True)
    designs["decidable"] = designs.decidable.astype(str) == "True"
    scatter = pd.read_csv(a.scatter, dtype={"case": str}) if a.scatter and os.path.exists(a.scatter) else None
    table = price(designs, scatter, run_costs(a.config), run_costs(a.study_config))
    write_table(table, a.table, os.path.splitext(a.table)[0] + ".md", markdown=power_markdown(table),
                provenance=a.provenance)
    print(table[["scene", "id", "design", "power", "core_h_default", "core_h_study"]].to_string(index=False))


if __name__ == "__main__":
    main()
