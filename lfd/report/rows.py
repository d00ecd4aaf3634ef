"""What several report sections read from the metrics rows: label and method orders, config settings as text, the
rows of one experiment, the groups its runs expect, a table of values.

Selections only: the numbers come from :mod:`lfd.report.tables`, the verdicts from :mod:`lfd.report.claims`.
"""

from __future__ import annotations

from lfd.report import claims
from lfd.report.format import markdown_table, mean_std
from lfd.report.tables import METHOD_NAMES, METRIC_NAMES

__all__ = ["GEOMETRY", "SYNCHRONY", "T2_METHODS", "T3_LABELS", "TRUTH", "expected_groups", "experiment_rows",
           "label_order", "method_name", "method_order", "setting", "values_table"]

T2_METHODS = list(claims.T2_PAPER_METHODS)
T3_LABELS = list(claims.T3_ORDER)
SYNCHRONY = ["rho", "entropy", "sncsd", "l2"]
GEOMETRY = ["hausdorff_recordings", "dtw_recordings"]
TRUTH = ["hausdorff_truth", "dtw_truth"]


def label_order(part, preferred: list[str]) -> list[str]:
    """The pipeline labels of ``part``: ``preferred`` first (those present), then the others in order of appearance."""
    present = list(dict.fromkeys(part["label"]))
    return [label for label in preferred if label in present] + [label for label in present if label not in preferred]


def setting(part, column: str, default: str = "?") -> str:
    """The distinct values of a config column in these rows, as text (``default`` when the column is absent)."""
    if column not in part:
        return default
    values = [
        str(int(v)) if isinstance(v, float) and v.is_integer() else str(v) for v in part[column].dropna().unique()
    ]
    return ", ".join(values) if values else default


def method_name(method: str) -> str:
    """A method's display name (:data:`lfd.report.tables.METHOD_NAMES`), else the method as it is."""
    return METHOD_NAMES.get(method, method)


def method_order(values, preferred: list[str]) -> list[str]:
    """``preferred`` first, then any other method found in the values (e.g. DTAN with its own objective)."""
    present = list(dict.fromkeys(values["method"])) if len(values) and "method" in values else []
    return preferred + [method for method in present if method not in preferred]


def expected_groups(table, experiment: str) -> set:
    """The groups the runs of ``experiment`` hold or expect (their ``run.json``), so that a cut run shows as short."""
    part = table[table["experiment"] == experiment] if "experiment" in table else table.iloc[0:0]
    groups = set(part["group"].dropna().astype(str))
    runs = set(part["run"]) if "run" in part else set()
    status = table.attrs.get("completeness")
    for run in getattr(status, "runs", ()):
        if run.run in runs and run.groups:
            groups |= set(run.groups)
    return groups


def experiment_rows(values, name: str):
    """The rows of ``values`` whose ``experiment`` is ``name`` (none when the column is absent)."""
    return values[values["experiment"] == name] if len(values) and "experiment" in values else values.iloc[0:0]


def values_table(values, by: list[str], metrics: list[str]) -> str:
    """Mean ± std of each metric over all (group, demo) values, one line per combination of ``by``."""
    metrics = [metric for metric in metrics if (values["metric"] == metric).any()] if len(values) else []
    lines = []
    if len(values):
        for key, rows in values.groupby(by, sort=True):
            key = key if isinstance(key, tuple) else (key,)
            key = [int(v) if isinstance(v, float) and v.is_integer() else v for v in key]
            cells = [mean_std(rows.loc[rows["metric"] == metric, "value"], 4) for metric in metrics]
            lines.append([*key, rows["group"].nunique(), *cells])
    return markdown_table([*by, "groups", *[METRIC_NAMES.get(metric, metric) for metric in metrics]], lines)
