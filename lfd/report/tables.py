"""Tables from run outputs (:func:`lfd.report.runs.read_runs`): the values per demo, the paper's numbers beside.

The paper's numbers are those of Braglia et al., IROS 2025 (Tables I-III); they are facts quoted for comparison, not
results of this code. :func:`demo_values` turns the metrics rows into one value per (group, demo, metric), from which
:func:`t2_comparison` and :func:`t3_comparison` give the rows of the machine-readable comparisons with the paper.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lfd.report.format import markdown_table, mean_std

__all__ = [
    "COMPARISON_COLUMNS",
    "METHOD_NAMES",
    "MULTI_PATTERN_SHAPES",
    "METRIC_NAMES",
    "PAPER_T1",
    "PAPER_T2",
    "PAPER_T3",
    "T2_BETTER",
    "T2_COLUMNS",
    "T2_TOLERANCE",
    "T3_COLUMNS",
    "T3_RATIO_FACTOR",
    "T3_READINGS",
    "demo_values",
    "l2_spread",
    "spread",
    "summary",
    "t2_comparison",
    "t3_comparison",
    "t3_ratios",
    "with_values",
]

METRIC_NAMES = {
    "rho": "rho",
    "entropy": "H",
    "sncsd": "snCSD",
    "l2": "l2",
    "hausdorff": "d_H",
    "dtw": "d_DTW",
    "truth_hausdorff": "d_H to truth",
    "truth_dtw": "d_DTW² to truth",
    "hausdorff_recordings": "d_H",
    "dtw_recordings": "d_DTW",
    "dtw_squared_recordings": "d_DTW²",
    "hausdorff_ss": "d_H vs SS",
    "dtw_ss": "d_DTW vs SS",
    "dtw_squared_ss": "d_DTW² vs SS",
    "hausdorff_own": "d_H vs own set",
    "dtw_own": "d_DTW vs own set",
    "dtw_squared_own": "d_DTW² vs own set",
    "hausdorff_truth": "d_H to truth",
    "dtw_truth": "d_DTW to truth",
    "dtw_squared_truth": "d_DTW² to truth",
}
#: Display names of the methods, as the pipelines' labels spell them (``SS/EUCLIDEAN``, ``TIME/SOFTDTW``), so that
#: the tables, the figures and metrics.csv agree (the paper writes EUC and sDTW).
METHOD_NAMES = {"gmr": "GMR", "euclidean": "EUCLIDEAN", "dba": "DBA", "softdtw": "SOFTDTW", "dtwgi": "DTWGI",
                "dtan": "DTAN", "dtan_variance": "DTAN_VARIANCE"}

#: LASA shapes that hold several motions each: not comparable point to point, left out of the paper's Table II.
MULTI_PATTERN_SHAPES = ("Multi_Models_1", "Multi_Models_2", "Multi_Models_3", "Multi_Models_4")

#: How close a T2 mean must come to the paper's to count as reproduced (l2's scale is unresolved: a ratio instead).
T2_TOLERANCE = {"rho": 0.002, "entropy": 0.01, "sncsd": 0.005}

#: Columns of docs/t2_paper_comparison.csv and docs/t3_paper_comparison.csv.
COMPARISON_COLUMNS = ["method", "domain", "metric", "mean", "std", "paper_mean", "paper_std", "within_tolerance"]
#: docs/t2_paper_comparison.csv: with each cell's shape count and the count its reading expects.
T2_COLUMNS = [*COMPARISON_COLUMNS, "shapes", "expected_shapes"]
#: docs/t3_paper_comparison.csv: the reading first, then each d_H / d_DTW mean over TIME/GMR's, beside the paper's.
T3_COLUMNS = ["reading", *COMPARISON_COLUMNS, "ratio_to_time_gmr", "paper_ratio_to_time_gmr"]
#: T3's readings, by reference set: the same sets for every pipeline (the fair comparison, which the verdicts use),
#: or each pipeline against its own processed set (how the paper's Table III fits).
T3_READINGS = {"recordings": "same reference", "ss": "same reference", "own": "paper"}
#: In the paper's reading, each pipeline's d_DTW over TIME/GMR's should come within this factor of the paper's.
T3_RATIO_FACTOR = 1.5

#: Paper Table I: elapsed time per trajectory [s], mean and std (the authors' machine).
PAPER_T1 = {
    "dtw": (2.40, 1.305),
    "cdtw": (0.82, 0.530),
    "fastdtw": (0.0080, 0.00403),
    "ss_0.001": (0.03, 0.014),
    "ss_0.01": (0.02, 0.012),
}

#: Paper Table II: metric -> method -> ((time mean, std), (arc-length mean, std)), LASA, delta = 0.02.
PAPER_T2 = {
    "rho": {
        "gmr": ((0.994, 0.0058), (0.997, 0.0025)), "euclidean": ((0.995, 0.0061), (0.998, 0.0027)),
        "dba": ((0.994, 0.0066), (0.998, 0.0027)), "softdtw": ((0.995, 0.0061), (0.998, 0.0026)),
        "dtwgi": ((0.995, 0.0061), (0.998, 0.0026)), "dtan": ((0.995, 0.0060), (0.998, 0.0025)),
    },
    "entropy": {
        "gmr": ((1.292, 0.1187), (1.228, 0.0850)), "euclidean": ((1.281, 0.1169), (1.214, 0.0753)),
        "dba": ((1.301, 0.1179), (1.222, 0.0750)), "softdtw": ((1.287, 0.1175), (1.220, 0.0750)),
        "dtwgi": ((1.281, 0.1172), (1.218, 0.0744)), "dtan": ((1.282, 0.1170), (1.214, 0.0753)),
    },
    "sncsd": {
        "gmr": ((0.942, 0.0467), (0.975, 0.0167)), "euclidean": ((0.963, 0.0437), (0.990, 0.0086)),
        "dba": ((0.927, 0.0482), (0.986, 0.0106)), "softdtw": ((0.961, 0.0440), (0.985, 0.0132)),
        "dtwgi": ((0.963, 0.0436), (0.988, 0.0091)), "dtan": ((0.963, 0.0437), (0.990, 0.0086)),
    },
    "l2": {
        "gmr": ((98.371, 46.5363), (70.236, 32.6700)), "euclidean": ((92.250, 47.1034), (66.967, 33.4304)),
        "dba": ((105.341, 52.3183), (69.136, 32.7610)), "softdtw": ((92.657, 48.4249), (68.717, 32.8724)),
        "dtwgi": ((92.168, 47.4000), (67.632, 33.3254)), "dtan": ((92.248, 47.1020), (66.970, 33.4248)),
    },
}
#: Which way is better for each T2 metric: +1 higher, -1 lower (the paper: lower entropy means synchronized).
T2_BETTER = {"rho": 1, "entropy": -1, "sncsd": 1, "l2": -1}

#: Paper Table III: metric -> pipeline -> (mean, std); d_H in units of 1e-2 m, AutoLab (21 symbols).
PAPER_T3 = {
    "hausdorff": {"TIME/GMR": (2.4, 0.81), "DTW/GMR": (2.1, 0.65), "SS/GMR": (2.0, 0.63), "SS/DTAN": (0.9, 0.26)},
    "dtw": {"TIME/GMR": (1.34, 0.645), "DTW/GMR": (0.96, 0.432), "SS/GMR": (0.09, 0.029), "SS/DTAN": (0.06, 0.018)},
}


def demo_values(table):
    """One row per (run, group, demo, metric) from the metrics rows: the long table the claims and spreads read.

    Parameters
    ----------
    table : DataFrame
        Metrics rows (:func:`lfd.report.runs.read_runs`); only those without an error are used.

    Returns
    -------
    DataFrame
        Every column of the rows except the metric columns, plus ``demo`` (the demo's index; NaN for a value the
        row holds once for its group, such as the errors to the true path), ``metric`` and ``value``. A row without a
        ``per_demo`` column (an older run) gives its group means, with ``demo`` NaN.
    """
    import json

    import pandas as pd

    ok = table[table["error"] == ""] if "error" in table else table
    metric_columns = [column for column in METRIC_NAMES if column in ok]
    keys = [column for column in ok.columns if column not in metric_columns and column != "per_demo"]
    rows, demos, metrics, values = [], [], [], []  # per value: its row's position in ok, demo, metric, value
    raws = ok["per_demo"].tolist() if "per_demo" in ok else [None] * len(ok)
    numbers = {metric: pd.to_numeric(ok[metric], errors="coerce").tolist() for metric in metric_columns}
    for position, raw in enumerate(raws):
        per_demo = json.loads(raw) if isinstance(raw, str) and raw else {}
        for metric in metric_columns:
            if metric in per_demo:
                for demo, value in enumerate(per_demo[metric]):
                    rows.append(position)
                    demos.append(demo)
                    metrics.append(metric)
                    values.append(np.nan if value is None else float(value))
            elif np.isfinite(numbers[metric][position]):
                rows.append(position)
                demos.append(np.nan)
                metrics.append(metric)
                values.append(float(numbers[metric][position]))
    names = [*keys, "demo", "metric", "value"]
    if not rows:
        return pd.DataFrame([], columns=names)
    # each column typed from its values as pandas types a frame of one dict a value, without building the dicts
    columns = {key: pd.Series(ok[key].to_numpy()[rows]) if ok[key].dtype != object
               else pd.Series(ok[key].to_numpy()[rows]).infer_objects() for key in keys}
    return pd.DataFrame({**columns, "demo": pd.Series(demos), "metric": metrics, "value": values}, columns=names)


def spread(values) -> tuple[float, float, int]:
    """Mean, population std and count of the finite values (NaN, NaN, 0 when there are none)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return float("nan"), float("nan"), 0
    return float(values.mean()), float(values.std()), int(values.size)


def t2_comparison(values, methods: Sequence[str], single_pattern: bool = True, groups=None) -> list[dict]:
    """Table II beside the paper's, one dict per (method, domain, metric): the rows of docs/t2_paper_comparison.csv.

    Means and stds over all (shape, demo) values of the single-pattern shapes (:data:`MULTI_PATTERN_SHAPES` left
    out). A cell needs every shape of ``groups`` (the shapes its runs expect; default: every shape with a value in
    ``values``): ``shapes`` is how many it has, ``expected_shapes`` how many it needs. ``within_tolerance`` is True
    or False for rho, H and snCSD (:data:`T2_TOLERANCE`) in a cell with all its shapes, ``"n/a"`` in a cell short of
    them, for l2 (its scale is unresolved: ``ratio`` to the paper's instead) and for a method the paper has no
    column for. Extra key ``ratio`` (mean / paper mean). ``single_pattern=False`` keeps every shape (the 30-shape
    table).
    """
    out = []
    keep = (lambda names: {name for name in names if name not in MULTI_PATTERN_SHAPES}) if single_pattern else set
    single = values[~values["group"].isin(MULTI_PATTERN_SHAPES)] if len(values) and single_pattern else values
    expected = keep(groups) if groups is not None else keep(with_values(single))
    for method in methods:
        rows = single[single["method"] == method] if len(single) else single
        for domain_index, domain in enumerate(("time", "arc_length")):
            for metric in PAPER_T2:
                part = rows[(rows["domain"] == domain) & (rows["metric"] == metric)] if len(rows) else rows
                shapes = with_values(part) & expected
                part = part[part["group"].isin(shapes)] if len(part) else part
                mean, std, _ = spread(part["value"] if len(part) else [])
                paper = PAPER_T2[metric].get(method)
                paper_mean, paper_std = paper[domain_index] if paper else (float("nan"), float("nan"))
                complete = bool(expected) and len(shapes) == len(expected)
                if metric in T2_TOLERANCE and paper and complete and np.isfinite(mean):
                    within = bool(abs(mean - paper_mean) <= T2_TOLERANCE[metric] + 1e-12)
                else:
                    within = "n/a"
                out.append({"method": method, "domain": domain, "metric": metric, "mean": mean, "std": std,
                            "paper_mean": paper_mean, "paper_std": paper_std, "within_tolerance": within,
                            "shapes": len(shapes), "expected_shapes": len(expected),
                            "ratio": mean / paper_mean if paper else float("nan")})
    return out


def with_values(rows) -> set:
    """The groups with at least one finite value in ``rows``."""
    if not len(rows):
        return set()
    return set(rows.loc[np.isfinite(np.asarray(rows["value"], dtype=float)), "group"])


def l2_spread(rows: Sequence[dict], methods: Sequence[str]) -> dict[str, tuple[float, float]]:
    """l2's coefficient of variation (std / mean over the (shape, demo) values), per domain, here and in the paper.

    Its scale cannot be read from the paper (how l2 was normalized is not said), its spread can. Each domain's value
    is the mean over ``methods`` of each cell's std / mean, from the rows of :func:`t2_comparison`; the paper's
    from :data:`PAPER_T2` for the methods it has. Returns domain -> (lfd's, the paper's); NaN where no cell is.
    """
    out = {}
    for domain_index, domain in enumerate(("time", "arc_length")):
        ours = [row["std"] / row["mean"] for row in rows if row["metric"] == "l2" and row["domain"] == domain
                and row["method"] in methods and np.isfinite(row["mean"]) and row["mean"] != 0]
        paper = [PAPER_T2["l2"][method][domain_index][1] / PAPER_T2["l2"][method][domain_index][0]
                 for method in methods if method in PAPER_T2["l2"]]
        out[domain] = (float(np.mean(ours)) if ours else float("nan"), float(np.mean(paper)) if paper else float("nan"))
    return out


def t3_comparison(values, labels: Sequence[str], references: Sequence[str] = ("recordings", "ss", "own")) -> list[dict]:
    """Table III beside the paper's, one dict per (reference set, pipeline, metric): docs/t3_paper_comparison.csv.

    ``reading`` names how the barycenters were scored (:data:`T3_READINGS`): ``same reference`` (every pipeline
    against the same set: ``domain`` ``recordings``, the recordings as loaded, or ``ss``, their SS samples) or
    ``paper`` (``domain`` ``own``: each pipeline against its own processed set, how the paper's Table III fits). d_H
    is in 1e-2 of the data unit, as the paper's. The paper's numbers (over 21 symbols) are put beside every reading;
    ``within_tolerance``: the mean lies within the paper's mean +- its std (its spread over symbols), ``"n/a"`` where
    the paper has no number (d_DTW squared, an extra pipeline). ``ratio_to_time_gmr``: the mean over TIME/GMR's in
    the same reading and metric, beside the paper's (NaN without TIME/GMR or a paper number).
    """
    out = []
    for reference in references:
        base = {}
        for label in labels:
            for metric in ("hausdorff", "dtw", "dtw_squared"):
                column = f"{metric}_{reference}"
                part = values[(values["label"] == label) & (values["metric"] == column)] if len(values) else values
                mean, std, count = spread(part["value"] if len(part) else [])
                if not count:
                    continue
                scale = 100.0 if metric == "hausdorff" else 1.0
                paper = PAPER_T3.get(metric, {}).get(label)
                paper_mean, paper_std = paper if paper else (float("nan"), float("nan"))
                within = bool(abs(mean * scale - paper_mean) <= paper_std) if paper else "n/a"
                out.append({"reading": T3_READINGS.get(reference, reference), "method": label, "domain": reference,
                            "metric": metric, "mean": mean * scale, "std": std * scale, "paper_mean": paper_mean,
                            "paper_std": paper_std, "within_tolerance": within})
                if label == "TIME/GMR":
                    base[metric] = out[-1]
        for row in out:
            if row["domain"] != reference:
                continue
            first = base.get(row["metric"])
            paper_first = PAPER_T3.get(row["metric"], {}).get("TIME/GMR")
            row["ratio_to_time_gmr"] = row["mean"] / first["mean"] if first else float("nan")
            row["paper_ratio_to_time_gmr"] = (row["paper_mean"] / paper_first[0] if paper_first
                                              and np.isfinite(row["paper_mean"]) else float("nan"))
    return out


def t3_ratios(rows: Sequence[dict], reading: str = "paper", metric: str = "dtw",
              factor: float = T3_RATIO_FACTOR) -> list[tuple[str, float, float, bool]]:
    """Each pipeline's ``metric`` over TIME/GMR's in one reading of :func:`t3_comparison`, against the paper's.

    Returns (pipeline, lfd's ratio, the paper's ratio, whether they are within ``factor`` of each other), for the
    pipelines the paper has.
    """
    out = []
    for row in rows:
        if row["reading"] == reading and row["metric"] == metric and np.isfinite(row["paper_ratio_to_time_gmr"]):
            ours, paper = row["ratio_to_time_gmr"], row["paper_ratio_to_time_gmr"]
            within = bool(np.isfinite(ours) and ours > 0 and 1.0 / factor <= ours / paper <= factor)
            out.append((row["method"], ours, paper, within))
    return out


def summary(table, by: Sequence[str], metrics: Sequence[str], digits: int = 3, names: dict | None = None) -> str:
    """Mean +- std of each metric over the groups, one line per combination of the ``by`` columns.

    ``names`` gives the metrics' column headers (default :data:`METRIC_NAMES`); two metrics that would share a header
    (``hausdorff`` and ``hausdorff_recordings`` are both d_H there) get their column names beside it.
    """
    metrics = [metric for metric in metrics if metric in table]
    names = {**METRIC_NAMES, **(names or {})}
    headers = [names.get(metric, metric) for metric in metrics]
    headers = [f"{header} ({metric})" if headers.count(header) > 1 else header
               for header, metric in zip(headers, metrics, strict=True)]
    rows = []
    ok = table[table["error"] == ""]
    for key, part in ok.groupby(list(by), sort=False, dropna=False):
        key = key if isinstance(key, tuple) else (key,)
        key = [int(value) if isinstance(value, float) and value.is_integer() else value for value in key]
        rows.append([*key, len(part), *[mean_std(part[metric], digits) for metric in metrics]])
    return markdown_table([*by, "groups", *headers], rows)
