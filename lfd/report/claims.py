"""The paper's claims that the report checks, one small function each: metrics values in, a :class:`Verdict` out.

Every function reads the long table of values (:func:`lfd.report.tables.demo_values`: one row per (run, group, demo,
metric), columns ``label``, ``method``, ``domain``, ``group``, ``demo``, ``metric``, ``value`` and the run's settings)
and decides from the numbers alone. A verdict is ``kept`` (every part of the claim holds), ``not kept`` (no part
does), ``mixed`` (some parts hold and some do not: the parts are named) or ``not testable here`` (a pipeline, a domain,
a swept value or a group it needs is missing: a claim is never judged on part of its data). The Markdown writer only
renders verdicts (:mod:`lfd.report.markdown`).

The claims are those of Braglia et al., IROS 2025, tested as the paper states them (:data:`QUOTES`): Table II (arc
length better than time, cell by cell), Table III (the order TIME/GMR > DTW/GMR > SS/GMR > SS/DTAN, on d_H and on
d_DTW separately), Fig. 7b (a per-demo optimal delta: its premise, the lower d_H and the higher d_DTW, each on its
own), Fig. 6b (a larger G brings minimal improvements) and Fig. 1b (more demonstrations, a better barycenter).
Thresholds that the paper does not give are parameters of lfd's (:data:`F6B_SMALL_GAIN`, :data:`ALPHA`), not facts.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from lfd.report.tables import T2_BETTER, with_values

__all__ = [
    "ALPHA",
    "F6B_SMALL_GAIN",
    "KEPT",
    "MIXED",
    "NOT_KEPT",
    "NOT_TESTABLE",
    "QUOTES",
    "T2_PAPER_METHODS",
    "T3_ORDER",
    "Verdict",
    "f1b_more_demos",
    "f6b_components",
    "f7b_dtw_direction",
    "f7b_finer",
    "f7b_premise",
    "paper_claims",
    "t2_all_cells",
    "t2_cell",
    "t3_order",
]

KEPT, NOT_KEPT, MIXED, NOT_TESTABLE = "kept", "not kept", "mixed", "not testable here"

#: The paper's sentences that F1b, F6b and F7b test (Braglia et al., IROS 2025), as printed.
QUOTES = {
    "f1b": "increasing the number of demonstrations improves accuracy, as illustrated in Fig. 1b",
    "f6b": "increasing G yields minimal improvements in the metrics",
    "f7b_premise": "smaller Delta values increased the number of elements in the spatially-sampled trajectories",
    "f7b_finer": "This approach achieved a finer approximation of the dataset's trajectories, resulting in lower "
                 "d_H values.",
    "f7b_dtw": "Although smaller Delta values increased the number of elements in the spatially-sampled "
               "trajectories, leading to higher d_DTW values, these remained comparable to those in Table III.",
}

#: Table III's order, worst first: the paper's d_H (2.4, 2.1, 2.0, 0.9 x 1e-2) and d_DTW (1.34, 0.96, 0.09, 0.06).
T3_ORDER = ("TIME/GMR", "DTW/GMR", "SS/GMR", "SS/DTAN")

#: Significance level of the paired tests over demos (F6b, F7b) and over seeds (F1b): lfd's choice.
ALPHA = 0.05

#: F6b: the paper gives no threshold for a "minimal" improvement; lfd's parameter: a gain of the best G above 5 over
#: G = 5 (relative, on the mean over demos) below this is minimal, and so is a larger gain the paired test cannot
#: tell from noise (p >= ALPHA).
F6B_SMALL_GAIN = 0.10
F6B_DEFAULT_G = 5


@dataclass(frozen=True)
class Verdict:
    """A claim's verdict and the numbers it rests on.

    Attributes
    ----------
    claim : str
        The statement as checked here.
    verdict : {"kept", "not kept", "mixed", "not testable here"}
    numbers : str
        The values the verdict was decided from (or why it could not be).
    quote : str
        The paper's sentence the claim tests ("" for the tables' claims).
    """

    claim: str
    verdict: str
    numbers: str
    quote: str = ""

    @property
    def kept(self) -> bool:
        return self.verdict == KEPT


def _select(values, **where):
    """The rows of ``values`` whose columns equal the given values (a missing column selects nothing)."""
    mask = np.ones(len(values), dtype=bool)
    for column, wanted in where.items():
        if column not in values:
            return values.iloc[0:0]
        mask &= (values[column] == wanted).to_numpy()
    return values[mask]


def _finite(series) -> np.ndarray:
    array = np.asarray(series, dtype=float)
    return array[np.isfinite(array)]


def _g(value: float) -> str:
    return f"{value:.4g}"


def _of_parts(holds: Iterable[bool]) -> str:
    """kept when every part holds, not kept when none does, mixed otherwise."""
    holds = list(holds)
    return KEPT if all(holds) else NOT_KEPT if not any(holds) else MIXED


def _paired_p(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sided p of the paired t-test of ``a`` against ``b`` (NaN with fewer than two pairs or no spread)."""
    from scipy.stats import ttest_rel

    differences = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    if len(differences) < 2:
        return float("nan")
    if np.allclose(differences, differences[0]):  # no spread: the t statistic is 0/0 or infinite
        return 1.0 if np.allclose(differences, 0.0) else 0.0
    return float(ttest_rel(a, b).pvalue)


def t2_cell(values, method: str, metric: str, groups: Iterable[str] | None = None) -> Verdict:
    """Table II, one cell: on ``metric``, ``method``'s barycenter is better in arc length than in time.

    Means over all (shape, demo) values. Better: higher rho and snCSD, lower entropy and l2. ``groups``: the shapes
    the cell needs (default: every group of ``values``); a cell short of one of them in either domain is not
    testable (a cut sweep gets no verdict).
    """
    claim = f"T2 {method}/{metric}: arc length better than time"
    needed = set(values["group"]) if groups is None and len(values) else set(groups or ())
    rows = _select(values, method=method, metric=metric)
    have = {domain: with_values(_select(rows, domain=domain)) & needed for domain in ("time", "arc_length")}
    if not needed or any(len(found) < len(needed) for found in have.values()):
        return Verdict(claim, NOT_TESTABLE, f"shapes with values: time {len(have['time'])}, arc length "
                                            f"{len(have['arc_length'])} of {len(needed)}")
    rows = rows[rows["group"].isin(needed)]
    time, arc = (_finite(_select(rows, domain=domain)["value"]).mean() for domain in ("time", "arc_length"))
    better = (arc - time) * T2_BETTER[metric] > 0
    numbers = f"time {_g(time)}, arc length {_g(arc)} ({len(needed)} shapes)"
    return Verdict(claim, KEPT if better else NOT_KEPT, numbers)


def t2_all_cells(values, methods: Sequence[str], metrics: Sequence[str] = tuple(T2_BETTER),
                 groups: Iterable[str] | None = None) -> Verdict:
    """Table II as a whole: arc length is better than time in every method x metric cell (the paper: 24 of 24).

    Not testable when any cell is (short of its shapes, ``groups``: default every group of ``values``); mixed when
    some cells are not kept (named), not kept when none is.
    """
    groups = set(values["group"]) if groups is None and len(values) else set(groups or ())
    cells = {(method, metric): t2_cell(values, method, metric, groups) for method in methods for metric in metrics}
    claim = f"T2: arc length better than time in all {len(cells)} cells"
    losing = [f"{method}/{metric} ({cell.numbers})" for (method, metric), cell in cells.items()
              if cell.verdict == NOT_KEPT]
    untestable = [f"{method}/{metric} ({cell.numbers})" for (method, metric), cell in cells.items()
                  if cell.verdict == NOT_TESTABLE]
    kept = sum(cell.kept for cell in cells.values())
    if untestable:
        return Verdict(claim, NOT_TESTABLE, f"{len(untestable)} of {len(cells)} cells short of their "
                                            f"{len(groups)} shapes: " + "; ".join(untestable))
    numbers = f"arc length better in {kept} of {len(cells)} cells ({len(groups)} shapes)"
    if losing:
        numbers += "; not in " + "; ".join(losing)
    return Verdict(claim, _of_parts(cell.kept for cell in cells.values()), numbers)


def t3_order(values, metric: str, reference: str = "recordings", order: Sequence[str] = T3_ORDER) -> Verdict:
    """Table III: the pipelines' means of ``metric`` (e.g. ``"hausdorff"``, ``"dtw"``) fall in the paper's order.

    The column read is ``<metric>_<reference>`` (every pipeline scored against the same reference set). The order is
    strict, as the paper's numbers are; the means are over all (symbol, demo) values. Not testable when a pipeline
    of ``order`` has no value, or values for fewer groups than another pipeline.
    """
    column = f"{metric}_{reference}"
    claim = f"T3 order on {column}: " + " > ".join(order)
    means, groups = {}, {}
    for label in order:
        rows = _select(values, label=label, metric=column)
        found = _finite(rows["value"])
        if found.size:
            means[label], groups[label] = found.mean(), with_values(rows)
    shown = ", ".join(f"{label} {_g(value)}" for label, value in means.items())
    missing = [label for label in order if label not in means]
    if missing:
        return Verdict(claim, NOT_TESTABLE, f"no values for {', '.join(missing)}" + (f"; {shown}" if shown else ""))
    every = set().union(*groups.values())
    short = [f"{label} ({len(found)} of {len(every)} groups)" for label, found in groups.items() if found != every]
    if short:
        return Verdict(claim, NOT_TESTABLE, "short of groups: " + ", ".join(short))
    chain = [means[label] for label in order]
    broken = [f"{a} ({_g(means[a])}) <= {b} ({_g(means[b])})" for a, b in zip(order, order[1:], strict=False)
              if not means[a] > means[b]]
    numbers = f"{shown} (over {len(every)} group(s))" + (f"; broken: {', '.join(broken)}" if broken else "")
    return Verdict(claim, KEPT if all(a > b for a, b in zip(chain, chain[1:], strict=False)) else NOT_KEPT, numbers)


def _paired(values, first: str, second: str, metric: str):
    """Per-demo values of two pipelines on ``metric``, matched by (group, demo): two arrays, or None if any misses."""
    tables = []
    for label in (first, second):
        rows = _select(values, label=label, metric=metric)
        if not len(rows):
            return None
        key = rows["group"].astype(str) + "/" + rows["demo"].astype(str)
        tables.append(dict(zip(key, np.asarray(rows["value"], dtype=float), strict=True)))
    if set(tables[0]) != set(tables[1]):
        return None
    keys = sorted(tables[0])
    a, b = (np.array([table[key] for key in keys]) for table in tables)
    return (a, b) if np.isfinite(a).all() and np.isfinite(b).all() else None


def f7b_premise(values, fixed: str = "SS/GMR", optimal: str = "SS*/GMR") -> Verdict:
    """Fig. 7b's premise: each recording's optimal delta (d_H* = 4 mm) is smaller than the fixed delta.

    Reads the ``resample_delta`` column (JSON list, one delta per demo) of ``optimal``'s rows and ``resample.delta``
    of ``fixed``'s. Kept when every demo's delta is smaller, not kept when none is, mixed otherwise.
    """
    claim = f"F7b premise: {optimal}'s delta* smaller than {fixed}'s fixed delta"
    fixed_rows, optimal_rows = _select(values, label=fixed), _select(values, label=optimal)
    if "resample.delta" not in fixed_rows or "resample_delta" not in optimal_rows or not len(optimal_rows):
        return Verdict(claim, NOT_TESTABLE, f"no deltas for {fixed} or {optimal}", QUOTES["f7b_premise"])
    fixed_delta = _finite(fixed_rows["resample.delta"])
    per_run = optimal_rows.drop_duplicates(subset=[c for c in ("run", "group") if c in optimal_rows])
    deltas = [delta for raw in per_run["resample_delta"] if isinstance(raw, str) and raw.startswith("[")
              for delta in json.loads(raw)]
    if not fixed_delta.size or not deltas or len(set(fixed_delta)) != 1:
        return Verdict(claim, NOT_TESTABLE, f"no single fixed delta or no delta* ({fixed}, {optimal})",
                       QUOTES["f7b_premise"])
    smaller = [delta < fixed_delta[0] for delta in deltas]
    numbers = (f"delta* {_g(min(deltas))} to {_g(max(deltas))} against the fixed {_g(fixed_delta[0])} (data unit): "
               f"smaller on {sum(smaller)} of {len(deltas)} demos")
    return Verdict(claim, _of_parts(smaller), numbers, QUOTES["f7b_premise"])


def _direction(values, claim: str, quote: str, fixed: str, optimal: str, metric: str, lower: bool) -> Verdict:
    """``optimal``'s per-demo ``metric`` below (``lower``) or above ``fixed``'s: on every demo kept, on none not
    kept, on some mixed; the numbers give the means, the relative change and a paired t-test over the demos."""
    pair = _paired(values, fixed, optimal, metric)
    if pair is None:
        return Verdict(claim, NOT_TESTABLE, f"no per-demo {metric} of both {fixed} and {optimal} on the same demos",
                       quote)
    before, after = pair
    holds = after < before if lower else after > before
    change = after.mean() / before.mean() - 1.0
    numbers = (f"{metric}: {fixed} {_g(before.mean())}, {optimal} {_g(after.mean())} ({change:+.1%}); "
               f"{'lower' if lower else 'higher'} on {int(holds.sum())} of {len(holds)} demos, paired t-test "
               f"p = {_paired_p(before, after):.2g}")
    return Verdict(claim, _of_parts(holds), numbers, quote)


def f7b_finer(values, reference: str = "recordings", fixed: str = "SS/GMR", optimal: str = "SS*/GMR") -> Verdict:
    """Fig. 7b: the optimal delta gives a finer approximation, a lower d_H (``hausdorff_<reference>``), demo by demo."""
    return _direction(values, f"F7b: {optimal} lower d_H than {fixed}", QUOTES["f7b_finer"], fixed, optimal,
                      f"hausdorff_{reference}", lower=True)


def f7b_dtw_direction(values, reference: str = "own", fixed: str = "SS/GMR", optimal: str = "SS*/GMR") -> Verdict:
    """Fig. 7b: the optimal delta gives a higher d_DTW (``dtw_<reference>``), demo by demo.

    The paper ties it to the number of SS samples, so the default reference is each pipeline's own processed set
    (its SS samples: the paper's reading of Table III). "Comparable to Table III" is not judged: the ratio is in
    the numbers.
    """
    return _direction(values, f"F7b: {optimal} higher d_DTW ({reference}) than {fixed}", QUOTES["f7b_dtw"], fixed,
                      optimal, f"dtw_{reference}", lower=False)


def f6b_components(values, parameter: str = "align.n_components",
                   metrics: Sequence[str] = ("hausdorff_recordings", "dtw_recordings"),
                   small_gain: float = F6B_SMALL_GAIN, alpha: float = ALPHA) -> Verdict:
    """Fig. 6b: increasing the number of GMM components G beyond the paper's G = 5 yields minimal improvements.

    For every pipeline and metric: the gain of the best G above 5 over G = 5 (relative, on the mean over demos) and
    a two-sided paired t-test of the per-demo values at those two G. A cell improves more than minimally when the
    gain is at least ``small_gain`` and p < ``alpha``. Kept when no cell does, not kept when every cell does, mixed
    otherwise. Not testable without rows at G = 5 and at a larger G, on the same demos, for every cell.
    """
    claim = f"F6b: G > {F6B_DEFAULT_G} improves d_H and d_DTW minimally (gain < {small_gain:.0%} or p >= {alpha:g})"
    quote = QUOTES["f6b"]
    if parameter not in values or not len(values):
        return Verdict(claim, NOT_TESTABLE, f"no rows with {parameter}", quote)
    cells, missing = [], []
    for label in dict.fromkeys(values["label"]):
        for metric in metrics:
            rows = _select(values, label=label, metric=metric)
            table = rows.pivot_table(index=["group", "demo"], columns=parameter, values="value", aggfunc="mean",
                                     dropna=False) if len(rows) else None
            larger = [g for g in (table.columns if table is not None else []) if g > F6B_DEFAULT_G]
            if table is None or F6B_DEFAULT_G not in table.columns or not larger or table.isna().any().any():
                missing.append(f"{label}/{metric}")
                continue
            base = table[F6B_DEFAULT_G].to_numpy()
            gains = {g: (base.mean() - table[g].mean()) / base.mean() for g in larger}
            best = max(gains, key=gains.get)
            at_best = table[best].to_numpy()
            p = _paired_p(base, at_best)
            more = gains[best] >= small_gain and p < alpha
            cells.append((f"{label} {metric}: {gains[best]:+.1%} at G = {int(best)} (better on "
                          f"{int((at_best < base).sum())} of {len(base)} demos, p = {p:.2g})", not more))
    if missing:
        return Verdict(claim, NOT_TESTABLE, f"no G = {F6B_DEFAULT_G} and larger G on the same demos for "
                                            f"{', '.join(missing)}", quote)
    return Verdict(claim, _of_parts(holds for _, holds in cells), "; ".join(text for text, _ in cells), quote)


def f1b_more_demos(values, metric: str = "truth_hausdorff", parameter: str = "n_demos",
                   alpha: float = ALPHA) -> Verdict:
    """Fig. 1b: more demonstrations give a more accurate GMR barycenter (error to the true path), over seeds.

    Every group is a seed of the synthetic set. For every pipeline: the mean error over seeds falls with D (Spearman
    correlation below zero), and the error at the largest D is below the one at the smallest D in a two-sided
    paired t-test over the seeds (p < ``alpha``). Kept when every pipeline improves so, not kept when none does,
    mixed otherwise. Not testable with fewer than two D, fewer than two seeds, or a seed missing at some D.
    """
    from scipy.stats import spearmanr

    claim = f"F1b: more demonstrations, lower {metric} (over seeds)"
    quote = QUOTES["f1b"]
    rows = _select(values, metric=metric)
    if parameter not in rows or rows[parameter].nunique() < 2:
        return Verdict(claim, NOT_TESTABLE, f"fewer than two values of {parameter} with {metric}", quote)
    parts = []
    for label, part in rows.groupby("label", sort=False):
        table = part.pivot_table(index="group", columns=parameter, values="value", aggfunc="mean", dropna=False)
        if table.shape[1] < 2 or table.shape[0] < 2 or table.isna().any().any():
            return Verdict(claim, NOT_TESTABLE, f"{label}: {table.shape[0]} seed(s) x {table.shape[1]} D, "
                                                "every seed at every D needed (two of each at least)", quote)
        table = table.sort_index(axis=1)
        means = table.mean(axis=0)
        correlation = float(spearmanr(means.index, means.to_numpy()).statistic)
        first, last = table.iloc[:, 0].to_numpy(), table.iloc[:, -1].to_numpy()
        p = _paired_p(first, last)
        falls = correlation < 0 and last.mean() < first.mean() and p < alpha
        parts.append((f"{label}: D = {int(means.index[0])} {_g(means.iloc[0])} -> D = {int(means.index[-1])} "
                      f"{_g(means.iloc[-1])} (lower on {int((last < first).sum())} of {len(first)} seeds, "
                      f"p = {p:.2g}), Spearman {correlation:+.2f}", falls))
    return Verdict(claim, _of_parts(falls for _, falls in parts), "; ".join(text for text, _ in parts), quote)


#: The methods of the paper's Table II (the ``method`` of the rows; GMR in the paper's settings is ``gmr``).
T2_PAPER_METHODS = ("gmr", "euclidean", "dba", "softdtw", "dtwgi", "dtan")


def paper_claims(values, t2_groups: Iterable[str] | None = None) -> list[Verdict]:
    """Every claim the report checks, on the values of each experiment (the ``experiment`` column).

    T2 on the single-pattern LASA shapes (the paper's reading; ``t2_groups``: the shapes its runs expect, default
    those with values); T3 against the same reference sets for every pipeline (the recordings and their SS samples:
    the fair comparison), on AutoLab and on the synthetic set; F7b (premise, d_H, d_DTW), F6b, F1b on their own
    experiments.
    """
    from lfd.report.tables import MULTI_PATTERN_SHAPES

    def part(experiment: str):
        if "experiment" not in values or not len(values):
            return values.iloc[0:0] if len(values.columns) else values
        return values[values["experiment"] == experiment]

    t2 = part("t2")
    if len(t2):
        t2 = t2[~t2["group"].isin(MULTI_PATTERN_SHAPES)]
    groups = None if t2_groups is None else set(t2_groups) - set(MULTI_PATTERN_SHAPES)
    verdicts = [t2_all_cells(t2, T2_PAPER_METHODS, groups=groups)]
    for experiment, name in (("t3", "AutoLab"), ("t3_synthetic", "synthetic")):
        for reference in ("recordings", "ss"):
            for metric in ("hausdorff", "dtw"):
                verdict = t3_order(part(experiment), metric, reference)
                verdicts.append(Verdict(f"{verdict.claim} ({name})", verdict.verdict, verdict.numbers))
    f7b = part("f7b")
    verdicts += [f7b_premise(f7b), f7b_finer(f7b), f7b_dtw_direction(f7b), f6b_components(part("f6b")),
                 f1b_more_demos(part("f1b"))]
    return verdicts


def policy_phase_variable(rows, metric: str = "policy_hausdorff_truth", confidence: float = 0.95) -> Verdict:
    """Is a skill easier to imitate with arc length as the phase variable than with time? (lfd's question, issue 21)

    ``rows``: one per (seed, phase variable) of the ``metrics.policy`` stage (:class:`lfd.pipeline.policy.PolicyRollout`),
    with columns ``policy_seed``, ``policy_phase`` (``"arc_length"`` or ``"time"``), ``metric`` (lower is better) and
    ``policy_success``. Seeds with both arms are paired; the difference time - arc length per seed gives a mean and a
    t interval at ``confidence``. kept: the interval lies above 0 (arc length lower); not kept: it lies below 0
    (time lower), or it holds 0 (no difference shown); not testable here: fewer than 2 paired seeds.
    """
    import pandas as pd
    from scipy.stats import t as student

    claim = f"arc length as the phase variable gives a lower {metric} than time (paired over seeds)"
    table = pd.DataFrame(list(rows) if not isinstance(rows, pd.DataFrame) else rows)
    needed = {"policy_seed", "policy_phase", metric, "policy_success"}
    if not needed <= set(table.columns):
        return Verdict(claim, NOT_TESTABLE, f"the rows lack {sorted(needed - set(table.columns))}")
    wide = table.pivot_table(index="policy_seed", columns="policy_phase", values=[metric, "policy_success"],
                             aggfunc="mean")
    if ("arc_length" not in wide[metric]) or ("time" not in wide[metric]):
        return Verdict(claim, NOT_TESTABLE, "one phase variable has no rows")
    paired = wide.dropna()
    n = len(paired)
    if n < 2:
        return Verdict(claim, NOT_TESTABLE, f"{n} seed(s) with both phase variables; a comparison needs 2 or more")
    arc, clock = paired[metric]["arc_length"].to_numpy(float), paired[metric]["time"].to_numpy(float)
    differences = clock - arc
    mean, spread = float(differences.mean()), float(differences.std(ddof=1))
    half = float(student.ppf(0.5 + confidence / 2, n - 1)) * spread / np.sqrt(n)
    low, high = mean - half, mean + half
    verdict = KEPT if low > 0 else NOT_KEPT
    direction = ("arc length lower" if low > 0 else "time lower" if high < 0 else "no difference shown")
    success = paired["policy_success"]
    numbers = (f"{n} seeds; {metric}: arc length {_g(arc.mean())}, time {_g(clock.mean())}; time - arc length "
               f"{_g(mean)}, {confidence:.0%} interval [{_g(low)}, {_g(high)}]: {direction}; success rate: arc length "
               f"{_g(success['arc_length'].mean())}, time {_g(success['time'].mean())}")
    return Verdict(claim, verdict, numbers)
