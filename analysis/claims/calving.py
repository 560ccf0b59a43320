"""Glacier calving: the study's claims (Section 5.3), one function per claim, judged on our runs.

`claims(metrics, summaries, table14, figures_dir, scatter, ladder)` lists them in the table's order. Every verdict
that reads peaks carries the ladder's resolution error of R1's peak (default rung against the finest) beside the
seed scatter, every one that reads receiver times one sampling interval beside it (both are the `floors` of the
bands: more seeds do not shrink them), and says 'undecided' where the bands overlap. The claims that count
scenarios or series judge per-scenario values and bands: their Decisions hold every value and band, and their
rule recounts.

Imports: this module imports analysis.calving_tables (the receivers, the study's contact times, study_key,
study_peaks, impact_table: its tables and figures use them too); calving_tables imports this module only inside
its main(), never at import time.
"""
import math
import os
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from analysis import calving, claim_stats
from analysis.calving_tables import DEEP, STUDY_CONTACT_S, SURFACE, impact_table, study_key, study_peaks
from analysis.claims.record import Claim, Decision
from analysis.uncertainty import SeedScatter

SCENE = "calving"
ICE = ("R1", "R2", "R3", "R4")
STUDY_ICE_ONSET_SPREAD_S = 25.0  # Section 5.3.2: R4 starts ~20-30 s after R1 (200 and 220 m3, h = 5 m)

# thresholds of the claims, fixed before any comparison
ALPHA = 0.05                 # a random order must be rejected at this level
ORDER_SHARE = 2 / 3          # an order claim needs this share of the scenarios ordered beyond the bands
ORDER_CHANCE_3 = 1 / 6       # chance of one given order of three values
DEEP_RATIO = 0.5             # deep receivers 'at about R1's time': delay <= 0.5 x the R1-R3 delay
ICE_SPREAD_TOLERANCE = 0.5   # R4 - R1 onset within 50 % of the study's 25 s
DELAY_TOLERANCE = 0.5        # break-off delay within 50 % of the study's
KEPT_FRACTION = 0.95         # 'main body does not collapse': >= 95 % still bonded
PIECE_SHARE = 0.8            # 'breaks into pieces': largest fragment < 80 % of the fallen particles ...
MIN_PIECES = 2               # ... or at least two fragments of >= 3 particles

STUDY_RANGE = "heights 3, 5, 10 m x volumes 180, 200, 220 m3 (overhangs 9-11 m; Tables 14, 15)"
LADDER_PEAK, LADDER_IMPACT = "R1_peak_acceleration_m_s2", "impact_time_s"
NO_LADDER = "no ladder run (snakemake ladder)"
NO_STUDY_HEIGHT = "not applicable (no fall height of the study's: 3, 5, 10 m)"
GOAL_STUDY = "design goal of the model (Section 5.2, Fig. 52)"
GOAL_TEST = ("reproduced if the goal holds in every scenario, partly in at least half, else not reproduced; a "
             "scenario within the seed band of the threshold (kept fraction 0.95, largest fragment 0.8) is "
             "undecided, and so is the verdict when the undecided scenarios could change it")
NO_TREND_TEST = ("a step counts when two peaks differ by more than the sum of their bands; reproduced if neither trend "
                 "holds in more than half of the series and >= 1/3 go provably up and down (a monotonic dependence "
                 "gives none); not reproduced if one trend holds in more than 2/3; else undecided")
ORDER_THRESHOLD = (f">= 2/3 of the scenarios ordered, binomial p <= {ALPHA:g} (chance 1/6); > 1/3 against: "
                   "not reproduced")
NO_TREND_THRESHOLD = "one trend in <= 1/2 and up and down in >= 1/3 of the series; one trend in > 2/3: not reproduced"
GOAL_THRESHOLD = "beyond the band in every scenario (partly: half)"


# ---------------------------------------------------------------------------------------------------
# Bands


def ladder_error(ladder, output, runs_model=None):
    """(relative error of `output` between the ladder's default rung and its finest, text, short text); NaN
    without it."""
    if ladder is None or not len(ladder):
        return float("nan"), NO_LADDER, NO_LADDER
    f = ladder[ladder.scene == "calving"] if "scene" in ladder else ladder
    f = f[f.output == output]
    base = f[f.role.astype(str).str.startswith("default")]
    ref = f[f.role.astype(str).str.startswith("reference")]
    if not len(base) or not len(ref):
        return float("nan"), f"the ladder has no default and finest rung of {output}", "no default and finest rung"
    b, r = float(base.value.iloc[0]), float(ref.value.iloc[0])
    rel = abs(b - r) / abs(r) if r else float("nan")
    model = f.engine_model.iloc[0] if "engine_model" in f else "yade"  # tables before the column: YADE's model
    same = f"engine_model {model}, " + ("as these runs" if model == runs_model else "not these runs' model")
    return rel, (f"ladder {output}: default rung {base.rung.iloc[0]} vs finest {ref.rung.iloc[0]} "
                 f"{100 * rel:.0f} % ({same})"), f"ladder error {100 * rel:.0f} % ({same})"


class Bands:
    """The uncertainty bands of the claims: SEED_SD_FACTOR x the seed sd, plus a resolution part that more seeds do
    not shrink (`*_floor`): the ladder's resolution error where the ladder measured the quantity, one sampling
    interval for the receiver times."""

    def __init__(self, scatter, ladder, summaries):
        self.scatter = scatter if scatter is not None else SeedScatter()
        model = summaries.engine_model.iloc[0] if len(summaries) and "engine_model" in summaries else None
        self.peak_rel, self.peak_ladder, self.peak_short = ladder_error(ladder, LADDER_PEAK, model)
        self.impact_rel, self.impact_ladder, self.impact_short = ladder_error(ladder, LADDER_IMPACT, model)
        self.sample = float(summaries.sample_interval_s.iloc[0]) if len(summaries) else 0.0
        self.summaries = summaries

    def _seed(self, quantity, case, value):
        sd = self.scatter.band(SCENE, quantity, case, value) if len(self.scatter) else float("nan")
        return sd if math.isfinite(sd) else 0.0

    def peak_floor(self, value):
        return abs(value) * (self.peak_rel if math.isfinite(self.peak_rel) else 0.0)

    def peak(self, medium, receiver, scenario, value):
        return self.peak_floor(value) + self._seed(f"{medium}_{receiver}_peak_abs", scenario, value)

    def time(self, medium, receiver, key, scenario):
        return self.sample + self._seed(f"{medium}_{receiver}_{key}", scenario, None)

    def impact_cases(self, height):
        return list(self.summaries[self.summaries.height_m == height].scenario) if "scenario" in self.summaries else []

    def impact_floor(self, t_impact):
        return abs(t_impact) * (self.impact_rel if math.isfinite(self.impact_rel) else 0.0)

    def impact(self, height, t_impact):
        seed = max([self._seed("t_impact", c, t_impact) for c in self.impact_cases(height)] or [0.0])
        return self.impact_floor(t_impact) + seed

    def summary_band(self, quantity, scenario, value):
        return self._seed(quantity, scenario, value)

    def seed_short(self, quantity):
        """'seed sd 13.1 % (h5_L10, 3 seeds)': the pooled relative sd, its case (or how many) and seeds."""
        f = self.scatter.frame
        f = f[(f.scene == SCENE) & (f.quantity == quantity) & (f.n >= 2)]
        if not len(f):
            return "no seed scatter measured"
        where = f["case"].iloc[0] if len(f) == 1 else f"{len(f)} cases"
        return f"seed sd {100 * self.scatter.rel_sd(SCENE, quantity):.1f} % ({where}, {int(f.n.max())} seeds)"

    def seed_long(self, quantity):
        return self.scatter.text(SCENE, quantity) if len(self.scatter) else \
            "no seed scatter measured (snakemake uncertainty)"

    def peak_text(self, medium):
        return f"peak |a| (R1's): 2 x seed sd ({self.seed_short(f'{medium}_R1_peak_abs')}) + {self.peak_short}"

    def peak_detail(self, medium):
        return f"{self.peak_ladder}; seed scatter of R1's peak: {self.seed_long(f'{medium}_R1_peak_abs')}"

    def time_text(self, medium, key):
        return (f"{medium} {key} (R1's): 1 sampling interval ({1e3 * self.sample:.1f} ms) + 2 x seed sd "
                f"({self.seed_short(f'{medium}_R1_{key}')}); no ladder output")

    def time_detail(self, medium, key):
        return (f"no ladder output for receiver times; seed scatter of R1's {key}: "
                f"{self.seed_long(f'{medium}_R1_{key}')}")

    def impact_text(self):
        return f"t_impact: 2 x seed sd ({self.seed_short('t_impact')}) + {self.impact_short}"

    def impact_detail(self):
        return f"{self.impact_ladder}; seed scatter of t_impact: {self.seed_long('t_impact')}"

    def summary_text(self, quantity):
        return f"{quantity}: 2 x seed sd ({self.seed_short(quantity)})"

    def summary_detail(self, quantity):
        return f"seed scatter of {quantity}: {self.seed_long(quantity)}"


# ---------------------------------------------------------------------------------------------------
# Shared helpers


def fraction_text(n, total):
    return f"{n}/{total}"


def verdict_share(share, full=2 / 3, part=1 / 3):
    if not math.isfinite(share):
        return "not testable here"
    return "reproduced" if share >= full else ("partly reproduced" if share >= part else "not reproduced")


def trend_counts(frame, value, over, groups):
    """Counts of strictly increasing / decreasing / neither series of `value` along `over` within `groups`."""
    counts = {"increasing": 0, "decreasing": 0, "neither": 0}
    for _, g in frame.groupby(list(groups)):
        g = g.sort_values(over)
        if len(g) >= 3:
            counts[calving.monotonic(g[value].to_numpy())] += 1
    return counts


def breaks_into_pieces(fragments_ge3, largest_share, band=0.0):
    """Design goal 3: True, False, or None (the largest fragment's share within `band` of PIECE_SHARE)."""
    if fragments_ge3 >= MIN_PIECES:
        return True
    return decide(PIECE_SHARE - largest_share, band)


def ranges_text(summaries):
    if not len(summaries):
        return "no scenario"
    return (f"heights {', '.join(f'{h:g}' for h in sorted(set(summaries.height_m)))} m x overhangs "
            f"{', '.join(f'{o:g}' for o in sorted(set(summaries.overhang_m)))} m (volumes "
            f"{summaries.volume_m3.min():g}-{summaries.volume_m3.max():g} m3), {len(summaries)} scenarios")


def decide(margin, band):
    """True if margin > band, False if margin < -band, None (undecided) in between."""
    return True if margin > band else False if margin < -band else None


def series_kind(values, bands):
    """'increasing' / 'decreasing' when every step is beyond the two values' bands in one direction, 'neither' when
    steps go provably up and down, else 'undecided'."""
    steps = [decide(b - a, ba + bb) for a, b, ba, bb in zip(values, values[1:], bands, bands[1:])]
    if steps and all(s is True for s in steps):
        return "increasing"
    if steps and all(s is False for s in steps):
        return "decreasing"
    if True in steps and False in steps:
        return "neither"
    return "undecided"


def order_verdict(kinds, want, chance):
    if not kinds:
        return "not testable here"
    n, good = len(kinds), kinds.count(want)
    against = sum(k not in (want, "undecided") for k in kinds)
    p = float(stats.binom.sf(good - 1, n, chance))
    if good / n >= ORDER_SHARE and p <= ALPHA:
        return "reproduced"
    if against / n > 1 / 3:
        return "not reproduced"
    if good / n >= ORDER_SHARE:
        return claim_stats.undecided(f"{good}/{n} ordered cannot reject a random order (p = {p:.2f})")
    return claim_stats.undecided(f"the bands overlap in {kinds.count('undecided')} of {n} scenarios")


def no_trend_verdict(kinds):
    if not kinds:
        return "not testable here"
    n = len(kinds)
    top = max(kinds.count("increasing"), kinds.count("decreasing")) / n
    if top > 2 / 3:
        return "not reproduced"
    if top <= 0.5 and kinds.count("neither") / n >= 1 / 3:
        return "reproduced"
    return claim_stats.undecided(f"the bands overlap in {kinds.count('undecided')} of {n} series")


def both_verdict(a, b):
    """A claim of two parts: reproduced if both are, not reproduced if either is not, else the open part."""
    if "not reproduced" in (a, b):
        return "not reproduced"
    if a == b == "reproduced":
        return "reproduced"
    return a if a != "reproduced" else b


def share_verdict(good, bad, total):
    if not total:
        return "not testable here"
    if good / total >= ORDER_SHARE:
        return "reproduced"
    if bad / total > 1 / 3:
        return "not reproduced"
    return claim_stats.undecided(f"the bands overlap in {total - good - bad} of {total} scenarios")


def goal_verdict(outcomes):
    n = len(outcomes)
    if not n:
        return "not testable here"
    yes, open_ = sum(o is True for o in outcomes), sum(o is None for o in outcomes)
    low, high = verdict_share(yes / n, 1.0, 0.5), verdict_share((yes + open_) / n, 1.0, 0.5)
    return low if low == high else claim_stats.undecided(f"{open_} scenarios within the seed band of the threshold")


def delay_verdict(ours, study, band):
    if claim_stats.within_verdict(ours, study, DELAY_TOLERANCE, band) != "reproduced":
        return "not reproduced"
    if abs(ours) <= band:
        return claim_stats.undecided(f"the band +-{band:.1f} study-s holds zero delay too")
    return "reproduced"


def combine_heights(verdicts):
    good = verdicts.count("reproduced")
    bad = verdicts.count("not reproduced")
    if good >= min(2, len(verdicts)):
        return "reproduced"
    if bad > len(verdicts) / 2:
        return "not reproduced"
    why = [v for v in verdicts if v.startswith("undecided")]
    return why[0] if why else claim_stats.undecided("the heights disagree")


def surface_order(frame):
    """Study's Table 14: scenarios with R1 > R2 > R3 strictly, with R1 largest, of those with all three."""
    strict = nearest_max = total = 0
    for _, g in frame.groupby(["height_m", "volume_m3"]):
        g = g.set_index("receiver")
        if not all(r in g.index for r in SURFACE):
            continue
        v = [g.loc[r, "peak"] for r in SURFACE]
        total += 1
        strict += v[0] > v[1] > v[2]
        nearest_max += v[0] >= max(v[1], v[2])
    return strict, nearest_max, total


def arrival_order(frame, col, key):
    good = total = 0
    for _, g in frame.groupby(key):
        g = g.set_index("receiver")
        if not all(r in g.index for r in SURFACE):
            continue
        v = [g.loc[r, col] for r in SURFACE]
        if not all(math.isfinite(x) for x in v):
            continue
        total += 1
        good += v[0] < v[1] < v[2]
    return good, total


def deep_close(frame, col, key):
    close = total = 0
    ratios = []
    for _, g in frame.groupby(key):
        g = g.set_index("receiver")
        need = SURFACE + DEEP
        if not all(r in g.index for r in need) or not all(math.isfinite(g.loc[r, col]) for r in need):
            continue
        spread = g.loc["R3", col] - g.loc["R1", col]
        if not spread > 0:
            continue
        r = max(abs(g.loc[d, col] - g.loc["R1", col]) for d in DEEP) / spread
        ratios.append(r)
        total += 1
        close += r <= 0.5
    return close, total, ratios


# ---------------------------------------------------------------------------------------------------
# Per-scenario series and their Decisions


@dataclass
class Series:
    """One series of a quantity judged entry by entry: its values, bands (floors: their resolution part) and the
    scenario of each entry."""
    values: list
    bands: list
    floors: list
    cases: list


def unique(items):
    return list(dict.fromkeys(items))


def flat(series):
    """(values, bands, floors, the distinct scenarios) of a list of Series, entry after entry."""
    return ([v for s in series for v in s.values], [b for s in series for b in s.bands],
            [f for s in series for f in s.floors], unique(c for s in series for c in s.cases))


def split(x, lengths):
    """The flat array `x` cut into consecutive pieces of `lengths`."""
    edges = np.cumsum([0] + list(lengths))
    return [x[a:b] for a, b in zip(edges[:-1], edges[1:])]


def nearest(margins, scales):
    """Index of the entry nearest its threshold in band units (|margin| / scale smallest); None without entries."""
    if not len(margins):
        return None
    m, s = np.abs(np.asarray(margins, float)), np.asarray(scales, float)
    units = np.where(s > 0, m / np.where(s > 0, s, 1.0), np.where(m > 0, np.inf, 0.0))
    return int(np.argmin(units))


def series_decision(quantity, series, threshold, rule):
    """A Decision over every entry of `series`; `rule(kinds)` turns the series' kinds (series_kind, recounted from
    the values and bands it is given) into the verdict. Shown: the first entry of the step nearest to being
    told apart (difference against the sum of the two bands)."""
    lengths = [len(s.values) for s in series]
    values, bands, floors, cases = flat(series)

    def judge(v, b):
        v, b = np.asarray(v, float).tolist(), np.asarray(b, float).tolist()  # floats: the same numbers, faster
        return rule([series_kind(sv, sb) for sv, sb in zip(split(v, lengths), split(b, lengths))])

    starts, margins, scales = [], [], []
    for s0, n in zip(np.cumsum([0] + lengths[:-1]), lengths):
        for i in range(int(s0), int(s0) + n - 1):
            starts.append(i)
            margins.append(abs(values[i + 1] - values[i]) - (bands[i] + bands[i + 1]))
            scales.append(bands[i] + bands[i + 1])
    at = nearest(margins, scales)
    return Decision(quantity, values, bands, threshold, judge, basis="seeds", cases=cases, floors=floors,
                    shown=None if at is None else starts[at])


# ---------------------------------------------------------------------------------------------------
# The claims


@dataclass
class Runs:
    """What every claim reads: the stable runs' receiver metrics and scenario summaries, the study's peaks, the
    bands."""
    metrics: pd.DataFrame
    summaries: pd.DataFrame
    table14: pd.DataFrame
    figures_dir: str
    unc: Bands

    def __post_init__(self):
        self.ok = self.metrics[self.metrics.status == "ok"]
        self.water = self.ok[self.ok.medium == "water"]
        self.ice = self.ok[self.ok.medium == "ice"]
        self.study = study_peaks(self.table14)
        self.okc = self.summaries[self.summaries.status == "ok"]
        self.n_scen = self.okc.shape[0]
        self.range_ours = ranges_text(self.okc)
        self.tf = calving.time_factor(self.summaries.gravity.iloc[0]) if len(self.summaries) else float("nan")

    def fig(self, name):
        return os.path.join(os.path.basename(self.figures_dir.rstrip("/")), f"calving_{name}.png")

    def claim(self, id_, claim, study, ours, uncertainty, test, note, summary_study, decision=None, verdict=None,
              range_study=STUDY_RANGE):
        return Claim(SCENE, id_, claim, study, ours, decision.verdict() if verdict is None else verdict, test,
                     uncertainty=uncertainty, range_study=range_study, range_ours=self.range_ours, note=note,
                     decision=decision, summary_study=summary_study)

    def peak_series(self, frame, medium, receivers):
        """One Series of peak |a| along `receivers` per scenario that has them all."""
        out = []
        for scen, g in frame.groupby("scenario"):
            g = g.set_index("receiver")
            if all(r in g.index for r in receivers):
                v = [float(g.loc[r, "peak_abs"]) for r in receivers]
                out.append(Series(v, [self.unc.peak(medium, r, scen, x) for r, x in zip(receivers, v)],
                                  [self.unc.peak_floor(x) for x in v], [scen] * len(v)))
        return out

    def trend_series(self, frame, medium, over, groups):
        """One Series of peak |a| along `over` per group of `groups` with at least three values."""
        out = []
        for _, g in frame.groupby(list(groups)):
            g = g.sort_values(over)
            if len(g) >= 3:
                v = g.peak_abs.to_numpy(float)
                bands = [self.unc.peak(medium, r, s, x) for r, s, x in zip(g.receiver, g.scenario, v)]
                out.append(Series(list(v), bands, [self.unc.peak_floor(x) for x in v], list(g.scenario)))
        return out

    def time_series(self, frame, medium, receivers, column, key):
        """One Series of `column` (band: `key`'s seed scatter + one sampling interval) along `receivers` per
        scenario with all of them finite."""
        out = []
        for scen, g in frame.groupby("scenario"):
            g = g.set_index("receiver")
            if not all(r in g.index for r in receivers):
                continue
            v = [float(g.loc[r, column]) for r in receivers]
            if all(math.isfinite(x) for x in v):
                out.append(Series(v, [self.unc.time(medium, r, key, scen) for r in receivers],
                                  [self.unc.sample] * len(v), [scen] * len(v)))
        return out


def surface_peak_falls_with_distance(x):
    """1. Surface attenuation with distance; alternative: no order (a random order gives R1 > R2 > R3 in 1/6)."""
    s_strict, s_near, s_total = surface_order(x.study)
    series = x.peak_series(x.water, "water", SURFACE)
    d = series_decision("peak |a| R1, R2, R3 per scenario (m/s2)", series, "R1 > R2 > R3: " + ORDER_THRESHOLD,
                        lambda kinds: order_verdict(kinds, "decreasing", ORDER_CHANCE_3))
    kinds = [series_kind(s.values, s.bands) for s in series]
    depths = x.water.groupby("receiver").depth_or_height.mean().reindex(list(SURFACE))
    return x.claim(
        "surface_peak_falls_with_distance",
        "Along the surface the acceleration decreases with distance from the impact (R1 > R2 > R3)",
        f"Table 14 peak |a|: R1 > R2 > R3 in {fraction_text(s_strict, s_total)} scenarios, "
        f"R1 largest in {fraction_text(s_near, s_total)}",
        f"peak |a| R1 > R2 > R3 beyond the bands in {kinds.count('decreasing')}/{len(kinds)} scenarios, against it "
        f"in {kinds.count('increasing') + kinds.count('neither')}, undecided {kinds.count('undecided')} "
        f"({x.fig('surface_attenuation')})",
        x.unc.peak_text("water"),
        f"a step counts when the two peaks differ by more than the sum of their bands; reproduced if >= "
        f"{ORDER_SHARE:.2g} of the scenarios are ordered and a random order (chance 1/6 each) is rejected "
        f"(binomial p <= {ALPHA:g}); not reproduced if > 1/3 contradict it; else undecided",
        "R1-R3 at " + ", ".join(f"{v:.2f}" for v in depths) + " m below the settled surface; distance from the first "
        "ice-water contact; the ladder measured R1's peak only: its error is applied to every receiver; "
        + x.unc.peak_detail("water"),
        f"R1 > R2 > R3 in {s_strict}/{s_total}, R1 largest in {s_near}/{s_total}", d)


def no_water_trend(x, over, others, label):
    """2. No monotonic dependence on volume or height; alternative: a monotonic one."""
    sc = trend_counts(x.study, "peak", over, others)
    series = x.trend_series(x.water, "water", over, others)
    d = series_decision(f"water peak |a| per {' and '.join(o.split('_')[0] for o in others)} over the {label} (m/s2)",
                        series, NO_TREND_THRESHOLD, no_trend_verdict)
    kinds = [series_kind(s.values, s.bands) for s in series]
    return x.claim(
        f"no_water_trend_on_{label}",
        f"No monotonic dependence of the water receivers' acceleration on the {label}",
        (f"Table 14 peak |a| (R1-R6) vs {label}: {sc['increasing']} increasing, {sc['decreasing']} "
         f"decreasing, {sc['neither']} neither of {sum(sc.values())} series (text: no clear relation"
         + ("; larger volume gives smaller or equal surface acceleration)" if label == "volume" else ")")),
        (f"beyond the bands: {kinds.count('increasing')} increasing, {kinds.count('decreasing')} decreasing, "
         f"{kinds.count('neither')} up and down, {kinds.count('undecided')} undecided of {len(kinds)} series "
         f"({x.fig('peaks_vs_volume_height')})"),
        x.unc.peak_text("water"), NO_TREND_TEST,
        "three values per series: a random order is monotonic in 1/3 of series; " + x.unc.peak_detail("water"),
        f"no clear relation to the {label} ({sc['neither']}/{sum(sc.values())} neither)", d)


def arrival_later_with_distance(x):
    """3. Arrival time grows with distance along the surface; alternative: no order."""
    s_good, s_tot = arrival_order(x.study, "start", ["height_m", "volume_m3"])
    series = x.time_series(x.water, "water", SURFACE, "peak_time", "peak_after_trigger")
    d = series_decision("time of peak |a| R1, R2, R3 per scenario (s)", series, "R1 < R2 < R3: " + ORDER_THRESHOLD,
                        lambda kinds: order_verdict(kinds, "increasing", ORDER_CHANCE_3))
    kinds = [series_kind(s.values, s.bands) for s in series]
    return x.claim(
        "arrival_later_with_distance",
        "Along the surface the main shock arrives later with distance (R1 < R2 < R3)",
        f"Table 14 main-event starts R1 < R2 < R3 in {fraction_text(s_good, s_tot)} scenarios with all three given",
        f"time of peak |a| R1 < R2 < R3 beyond the bands in {kinds.count('increasing')}/{len(kinds)} scenarios, "
        f"against it in {kinds.count('decreasing') + kinds.count('neither')}, undecided "
        f"{kinds.count('undecided')} ({x.fig('onset_times')})",
        x.unc.time_text("water", "peak_after_trigger"),
        "as the attenuation claim, on the times of peak |a| with bands of one sampling interval + the seed band",
        "ours: time of the largest |a| after first contact (the main shock; which collision is largest is "
        "resolution-sensitive and the ladder has no peak-time output); the study gives only windows; "
        + x.unc.time_detail("water", "peak_after_trigger"),
        f"main-event starts R1 < R2 < R3 in {s_good}/{s_tot}", d)


def deep_counts(values, bands):
    """(close, far, scenarios, ratios, worst-receiver index and bound margin per scenario) of the deep receivers'
    lag from R1 against the R1-R3 delay, on peak times R1..R6 per scenario (consecutive sixes)."""
    need = SURFACE + DEEP
    close = far = 0
    ratios, worst_at, margins = [], [], []
    n = len(values) // len(need)
    for k in range(n):
        t = dict(zip(need, values[k * len(need):(k + 1) * len(need)]))
        b = dict(zip(need, bands[k * len(need):(k + 1) * len(need)]))
        spread = t["R3"] - t["R1"]
        lag = {d: abs(t[d] - t["R1"]) for d in DEEP}
        worst = max(DEEP, key=lambda d: lag[d])
        den_lo, den_hi = spread - b["R3"] - b["R1"], spread + b["R3"] + b["R1"]
        num_lo, num_hi = max(0.0, lag[worst] - b[worst] - b["R1"]), lag[worst] + b[worst] + b["R1"]
        if spread > 0:
            ratios.append(lag[worst] / spread)
        if den_lo > 0 and num_hi / den_lo <= DEEP_RATIO:
            close += 1
        elif den_hi > 0 and num_lo / den_hi > DEEP_RATIO:
            far += 1
        worst_at.append(k * len(need) + need.index(worst))
        margins.append(lag[worst] / spread - DEEP_RATIO if spread > 0 else math.inf)
    return close, far, n, ratios, worst_at, margins


def deep_receivers_at_r1_time(x):
    """4. Deep receivers see the event at about R1's time; alternative: they lag as the surface does."""
    s_close, s_tot, _ = deep_close(x.study, "start", ["height_m", "volume_m3"])
    values, bands, floors, cases = flat(x.time_series(x.water, "water", SURFACE + DEEP, "peak_time",
                                                      "peak_after_trigger"))
    close, far, total, ratios, worst_at, margins = deep_counts(values, bands)
    at = nearest(margins, [1.0] * len(margins))
    d = Decision("time of peak |a| R1-R6 per scenario (s)", values, bands,
                 f"deep lag / (R1-R3 delay) <= {DEEP_RATIO:g} beyond the bands in >= 2/3 of the scenarios; "
                 f"> {DEEP_RATIO:g} in > 1/3: not",
                 lambda v, b: share_verdict(*deep_counts(v, b)[:3]), basis="seeds", cases=cases, floors=floors,
                 shown=None if at is None else worst_at[at])
    return x.claim(
        "deep_receivers_at_r1_time", "Deep receivers (R4-R6) see the event at about R1's time",
        (f"Table 14 starts: max |t(R4..R6) - t(R1)| <= 0.5 (t(R3) - t(R1)) in {fraction_text(s_close, s_tot)} "
         f"scenarios (deep windows mostly open at 20 s, before R1's)"),
        (f"same test on peak times, beyond the bands: close in {fraction_text(close, total)} scenarios, far in "
         f"{far}; median ratio {np.median(ratios) if ratios else float('nan'):.2f} ({x.fig('onset_times')})"),
        x.unc.time_text("water", "peak_after_trigger"),
        f"ratio = largest deep-receiver delay from R1 over the R1-R3 surface delay; close if its upper bound "
        f"(times moved by their bands) <= {DEEP_RATIO:g}, far if its lower bound > {DEEP_RATIO:g}; reproduced if "
        f">= {ORDER_SHARE:.2g} of the scenarios are close, not reproduced if > 1/3 are far, else undecided",
        "times of peak |a|: resolution-sensitive, the ladder has no peak-time output; "
        + x.unc.time_detail("water", "peak_after_trigger"),
        f"deep within 0.5 x the R1-R3 delay in {s_close}/{s_tot}", d)


def ice_onsets(values, bands, tf):
    """(ordered, scenarios, mean onsets, R4 - R1 in study-s, its band) of the ice onsets R1..R4 per scenario."""
    n = len(values) // len(ICE)
    ordered, spans = 0, []
    for k in range(n):
        v, b = values[k * len(ICE):(k + 1) * len(ICE)], bands[k * len(ICE):(k + 1) * len(ICE)]
        ordered += all(y >= x for x, y in zip(v, v[1:])) and v[-1] - v[0] > b[0] + b[-1]
        spans.append(b[0] + b[-1])
    mean = np.mean(np.reshape(values, (n, len(ICE))), axis=0) if n else np.full(len(ICE), np.nan)
    spread_band = float(np.max(spans)) * tf if spans else float("nan")
    return ordered, n, mean, (mean[-1] - mean[0]) * tf, spread_band


def ice_onset_verdict(values, bands, tf):
    ordered, total, _, spread, spread_band = ice_onsets(values, bands, tf)
    spread_verdict = claim_stats.within_verdict(spread, STUDY_ICE_ONSET_SPREAD_S, ICE_SPREAD_TOLERANCE, spread_band)
    order_ok = total and ordered / total >= ORDER_SHARE
    return ("not testable here" if not total else "reproduced" if order_ok and spread_verdict == "reproduced"
            else "partly reproduced" if order_ok or spread_verdict == "reproduced" else "not reproduced")


def ice_onset_delay_grows(x):
    """5. Ice receivers: onset delayed with distance from the fracture; alternative: no delay."""
    series = x.time_series(x.ice, "ice", ICE, "onset_after_trigger", "onset_after_trigger")
    values, bands, floors, cases = flat(series)
    ordered, total, mean, spread, spread_band = ice_onsets(values, bands, x.tf)
    n = len(ICE)
    at = nearest([s.values[-1] - s.values[0] - s.bands[0] - s.bands[-1] for s in series],
                 [s.bands[0] + s.bands[-1] for s in series])
    d = Decision("ice onset R1-R4 after the first bond break per scenario (s)", values, bands,
                 f"R1 <= .. <= R4 with R4 - R1 beyond the bands in >= 2/3 of the scenarios and the study's "
                 f"{STUDY_ICE_ONSET_SPREAD_S:g} s inside ours +- ({ICE_SPREAD_TOLERANCE:g} x 25 s + band); partly: one",
                 lambda v, b: ice_onset_verdict(v, b, x.tf), basis="seeds", cases=cases, floors=floors,
                 shown=None if at is None else at * n + n - 1)
    s = x.summaries
    return x.claim(
        "ice_onset_delay_grows",
        "Ice receivers start to oscillate with a delay growing with distance from the fracture",
        ("Figs. 64-66 (h = 5 m): R1 from ~5-10 s, R2 from 20-30 s, R3 from ~40 s, R4 from 30-60 s "
         f"(R4 about {STUDY_ICE_ONSET_SPREAD_S:g} s after R1)"),
        (f"onset after the first bond break non-decreasing R1..R4 with R4 - R1 beyond the bands in "
         f"{fraction_text(ordered, total)} scenarios; mean onsets " + ", ".join(f"{v:.3f}" for v in mean)
         + " s; R4 - R1 = " + claim_stats.band_text(spread, spread_band, "{:.2f}") + " study-s") if total
        else "no ice onsets",
        x.unc.time_text("ice", "onset_after_trigger") + " (x 31.6 into study-s)",
        f"reproduced if >= {ORDER_SHARE:.2g} of the scenarios are ordered and the study's R4 - R1 "
        f"({STUDY_ICE_ONSET_SPREAD_S:g} s) is inside ours +- ({ICE_SPREAD_TOLERANCE:g} x the study's + the band); "
        "partly: one of the two",
        (f"onset: first sample after the first bond break with |a| >= calving.analysis.onset_fraction x the "
         f"receiver's own peak after it (the start of shaking on a seismogram drawn to its own scale), resolution one "
         f"sampling interval ({s.sample_interval_s.iloc[0] * 1e3:.1f} ms); ice receivers (mass centres) "
         + ", ".join(f"{v:.1f}" for v in x.ice.groupby("receiver").distance_m.mean().reindex(list(ICE)))
         + f" m behind the cliff edge ({x.fig('onset_times')}); " + x.unc.time_detail("ice", "onset_after_trigger"))
        if len(s) else "",
        f"R4 about {STUDY_ICE_ONSET_SPREAD_S:g} s after R1 (h = 5 m, Figs. 64-66)", d)


def ice_peaks_independent(x):
    """6. Ice amplitudes independent of distance and volume (Table 15 text); alternative: they fall off."""
    along = x.peak_series(x.ice, "ice", ICE)
    over = x.trend_series(x.ice, "ice", "volume_m3", ("height_m", "receiver"))
    k = len(along)
    d = series_decision("ice peak |a| along R1-R4 per scenario, then over the volumes (m/s2)", along + over,
                        "both parts: " + NO_TREND_THRESHOLD,
                        lambda kinds: both_verdict(no_trend_verdict(kinds[:k]), no_trend_verdict(kinds[k:])))
    kinds = [series_kind(s.values, s.bands) for s in along]
    kinds_v = [series_kind(s.values, s.bands) for s in over]
    return x.claim(
        "ice_peaks_independent",
        "Ice signals depend neither on the falling volume nor on the distance from the fracture",
        "Section 5.3.2 below Table 15 (Table 15 ranges do not fall off from R1 to R4)",
        (f"peak |a| beyond the bands along R1..R4: {kinds.count('decreasing')} decreasing, "
         f"{kinds.count('increasing')} increasing, {kinds.count('neither')} up and down, {kinds.count('undecided')} "
         f"undecided of {len(kinds)} scenarios; over the volumes: {kinds_v.count('decreasing')} decreasing, "
         f"{kinds_v.count('increasing')} increasing, {kinds_v.count('neither')} up and down, "
         f"{kinds_v.count('undecided')} undecided of {len(kinds_v)} series"),
        x.unc.peak_text("ice"),
        "as the water receivers' 'no monotonic dependence', once over the series along R1..R4 (per scenario) and "
        "once over the volumes (per height and receiver): reproduced if both are, not reproduced if either is not",
        "a fall-off from R1 to R4 in most scenarios would contradict the study's 'no dependence on distance'; "
        + x.unc.peak_detail("ice"),
        "no dependence on volume or distance (Table 15 text)", d)


def goal_claim(x, id_, claim, ours, uncertainty, decision, summary_study, detail=""):
    """7. A design goal (Section 5.2); alternative: the goal fails in some scenario."""
    return x.claim(id_, claim, GOAL_STUDY, ours, uncertainty, GOAL_TEST,
                   f"snapshots: {x.fig('snapshots_<scenario>')}" + (f"; {detail}" if detail else ""),
                   summary_study, decision)


def overhang_breaks_off(x):
    okc = x.okc
    detached = [bool(v) for v in okc.detached]
    d = Decision("detached per scenario (1 yes, 0 no)", [float(v) for v in detached], [0.0] * len(detached),
                 "detached in every scenario (partly: half)", lambda v, b: goal_verdict([bool(u > 0.5) for u in v]),
                 basis="none", cases=list(okc.scenario))
    return goal_claim(x, "overhang_breaks_off", "The overhang breaks off under its own weight",
                      f"detached in {fraction_text(sum(detached), x.n_scen)} scenarios; first bond break "
                      f"{okc.t_crack.min():.3f}-{okc.t_crack.max():.3f} s after release",
                      "detached (yes/no: no band)", d, "design goal: breaks off under its own weight")


def main_body_kept(x):
    okc = x.okc
    margin = x.summaries.main_body_margin_m.iloc[0] if len(x.summaries) else float("nan")
    values = list(okc.main_body_kept_fraction)
    bands = [x.unc.summary_band("main_body_kept_fraction", r.scenario, r.main_body_kept_fraction)
             for r in okc.itertuples()]
    kept = [decide(k - KEPT_FRACTION, b) for k, b in zip(values, bands)]
    d = Decision("main-body kept fraction per scenario", values, bands, f"> {KEPT_FRACTION:g} " + GOAL_THRESHOLD,
                 lambda v, b: goal_verdict([decide(k - KEPT_FRACTION, e) for k, e in zip(v, b)]),
                 basis="seeds", cases=list(okc.scenario), shown=nearest([v - KEPT_FRACTION for v in values], bands))
    return goal_claim(
        x, "main_body_kept", "The main body does not collapse",
        f">= {KEPT_FRACTION:.0%} of the main body (>= {margin:g} m behind the edge) still bonded together in "
        f"{fraction_text(sum(k is True for k in kept), x.n_scen)}, undecided in {sum(k is None for k in kept)}; "
        f"kept {okc.main_body_kept_fraction.min():.3f}-{okc.main_body_kept_fraction.max():.3f}",
        x.unc.summary_text("main_body_kept_fraction"), d, "design goal: main body does not collapse",
        x.unc.summary_detail("main_body_kept_fraction"))


def block_breaks_into_pieces(x):
    okc = x.okc
    fragments = list(okc.falling_fragments_ge3)
    values = list(okc.largest_fragment_share)
    bands = [x.unc.summary_band("largest_fragment_share", r.scenario, r.largest_fragment_share)
             for r in okc.itertuples()]
    pieces = [breaks_into_pieces(f, s, b) for f, s, b in zip(fragments, values, bands)]
    single = [k for k, f in enumerate(fragments) if f < MIN_PIECES]
    at = nearest([PIECE_SHARE - values[k] for k in single], [bands[k] for k in single])
    d = Decision("largest fragment share of the fallen particles per scenario", values, bands,
                 f">= {MIN_PIECES} fragments of >= 3 particles or < {PIECE_SHARE:g} " + GOAL_THRESHOLD,
                 lambda v, b: goal_verdict([breaks_into_pieces(f, s, e) for f, s, e in zip(fragments, v, b)]),
                 basis="seeds", cases=list(okc.scenario), shown=None if at is None else single[at])
    return goal_claim(
        x, "block_breaks_into_pieces", "The block breaks into pieces on hitting the water",
        f"in {fraction_text(sum(p is True for p in pieces), x.n_scen)} scenarios, undecided in "
        f"{sum(p is None for p in pieces)}; largest fragment {okc.largest_fragment_share.min():.2f}-"
        f"{okc.largest_fragment_share.max():.2f} of the fallen particles",
        x.unc.summary_text("largest_fragment_share"), d, "design goal: breaks into pieces on impact",
        x.unc.summary_detail("largest_fragment_share"))


def contact_is_free_fall_plus_delay(x):
    """8. Contact time = free fall + break-off; alternative: contact at the free-fall time (no break-off time).
    None without a stable scenario (no row)."""
    imp = impact_table(x.okc)
    if not len(imp):
        return None
    per_h = imp.groupby("height_m").mean(numeric_only=True)
    band = {h: x.unc.impact(h, r.t_impact_s) * x.tf for h, r in per_h.iterrows()}
    ours = "; ".join(f"h={h:g}: {r.t_impact_s:.2f} s (free fall {r.t_free_fall_s:.2f}, delay "
                     f"{r.impact_minus_free_fall_s:.2f} s = " + claim_stats.band_text(
                         r.impact_minus_free_fall_in_study_units_s, band[h], "{:.1f}")
                     + " study-s)" for h, r in per_h.iterrows())
    study_delay = {h: STUDY_CONTACT_S[h] - calving.study_free_fall(h) for h in (3, 5, 10)}
    judged = [(study_key(h), h, r) for h, r in per_h.iterrows() if study_key(h) in study_delay]
    keys = [k for k, _, _ in judged]
    values = [r.impact_minus_free_fall_in_study_units_s for _, _, r in judged]
    bands = [band[h] for _, h, _ in judged]
    target = [study_delay[k] for k in keys]

    def judge(v, b):
        return combine_heights([delay_verdict(u, s, e) for u, s, e in zip(v, target, b)]) if len(v) \
            else NO_STUDY_HEIGHT

    verdicts = {k: delay_verdict(v, s, b) for k, v, s, b in zip(keys, values, target, bands)}
    d = None if not judged else Decision(
        "break-off delay per height (study-s)", values, bands,
        f"study's delay inside ours +- ({DELAY_TOLERANCE:g} x the study's + band) and 0 outside ours +- band, "
        "at >= 2 heights", judge, basis="seeds",
        cases=unique(c for _, h, _ in judged for c in x.unc.impact_cases(h)),
        floors=[x.unc.impact_floor(r.t_impact_s) * x.tf for _, _, r in judged],
        shown=nearest([abs(v) - b for v, b in zip(values, bands)], bands))
    return x.claim(
        "contact_is_free_fall_plus_delay", "Contact time = free fall from the fall height + the time to break off",
        ("contact at 36, 41, 55 s (3, 5, 10 m); free fall under the scripts' 9.81 mm/s2 takes "
         + ", ".join(f"{calving.study_free_fall(h):.1f}" for h in (3, 5, 10)) + " s, leaving "
         + ", ".join(f"{v:.1f}" for v in study_delay.values()) + " s to break off"),
        ours + f" ({x.fig('impact_times')})",
        x.unc.impact_text(),
        f"per height: the study's delay inside ours +- ({DELAY_TOLERANCE:g} x the study's + the band), and zero "
        "delay (contact at the free-fall time) outside ours +- the band, else undecided; reproduced at >= 2 of "
        "the heights run, not reproduced if most are not",
        "per height: " + ", ".join(f"{h} m {v}" for h, v in verdicts.items()) + "; means over the volumes per "
        "height; study-s = our s x sqrt(g / g_study) = 31.6; " + x.unc.impact_detail(),
        "contact at 36, 41, 55 s (3, 5, 10 m)", d,
        verdict=None if d is not None else NO_STUDY_HEIGHT, range_study="heights 3, 5, 10 m (Section 5.2)")


def claims(metrics, summaries, table14, figures_dir, scatter=None, ladder=None):
    """The Section 5.3 claims (list of Claim). `scatter`: an analysis.uncertainty.SeedScatter (None or empty: no
    seed scatter); `ladder`: the error_vs_runtime.csv rows of the calving scene (None: no ladder run)."""
    okc = summaries[summaries.status == "ok"]
    x = Runs(metrics, summaries, table14, figures_dir, Bands(scatter, ladder, okc))
    out = [surface_peak_falls_with_distance(x),
           no_water_trend(x, "volume_m3", ("height_m", "receiver"), "volume"),
           no_water_trend(x, "height_m", ("volume_m3", "receiver"), "height"),
           arrival_later_with_distance(x),
           deep_receivers_at_r1_time(x),
           ice_onset_delay_grows(x),
           ice_peaks_independent(x),
           overhang_breaks_off(x),
           main_body_kept(x),
           block_breaks_into_pieces(x),
           contact_is_free_fall_plus_delay(x)]
    return [c for c in out if c is not None]
