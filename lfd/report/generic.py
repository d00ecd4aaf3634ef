"""The report of runs outside the paper's experiments (``experiment=quick``, a user's own runs): one row per distinct
configuration, and the legend that says what each number is; :func:`section` is the report's section of such runs.

Runs that share a pipeline label (``SS/GMR``) but differ in their configuration are told apart by what differs: the
configuration columns of their rows (``resample.delta=0.01``), else their overrides (``.hydra/overrides.yaml``), else
their folder. Nothing here computes a number; :mod:`lfd.report.tables` does.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd.report.arrays import overlays
from lfd.report.rows import GEOMETRY, SYNCHRONY
from lfd.report.tables import summary

__all__ = ["METRIC_LEGEND", "distinct_labels", "legend", "not_converged", "section"]

#: Per metric column: its name in the table, what it measures, its unit, and which way is better (+1 higher).
METRIC_LEGEND = {
    "rho": ("rho", "phase synchrony (multiSyncPy's rho) of each demo with the barycenter", "no unit, 0 to 1", 1),
    "entropy": ("H", "symbolic entropy of the pair's phase pattern", "nats", -1),
    "sncsd": ("snCSD", "spectral coherence (multiSyncPy's snCSD) of each demo with the barycenter",
              "no unit, 0 to 1", 1),
    "l2": ("l2", "sum over the points of the distance between a demo and the barycenter", "the data's unit", -1),
    "hausdorff": ("d_H vs input", "Hausdorff distance from the barycenter to each demo as the aligner got it",
                  "the data's unit", -1),
    "dtw": ("d_DTW² vs input", "squared DTW score from the barycenter to each demo as the aligner got it",
            "the data's unit squared", -1),
    "hausdorff_recordings": ("d_H vs recordings", "Hausdorff distance from the barycenter to each recording as loaded",
                             "the data's unit", -1),
    "dtw_recordings": ("d_DTW vs recordings", "DTW distance (root form) from the barycenter to each recording",
                       "the data's unit", -1),
    "truth_hausdorff": ("d_H to truth", "Hausdorff distance from the barycenter to the true path", "the data's unit",
                        -1),
    "truth_dtw": ("d_DTW² to truth", "squared DTW score from the barycenter to the true path",
                  "the data's unit squared", -1),
}

#: Columns of a row that are results or bookkeeping, not configuration.
_NOT_CONFIG = {"run", "label", "group", "error", "per_demo", "experiment"}


def _first_values(rows, columns) -> dict:
    first = rows.iloc[0]
    return {column: first[column] for column in columns}


def _text(value) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return "none" if value is None or (isinstance(value, float) and np.isnan(value)) else str(value)


def _overrides(root: Path, run: str) -> str:
    record = root / run / ".hydra" / "overrides.yaml"
    if not record.is_file():
        return ""
    lines = [line.strip()[2:].strip() for line in record.read_text().splitlines() if line.strip().startswith("- ")]
    return " ".join(lines)


def distinct_labels(part, root: Path):
    """The rows with ``label`` made distinct per configuration: ``SS/GMR (resample.delta=0.01)``.

    Parameters
    ----------
    part : DataFrame
        Metrics rows with ``run`` and ``label`` columns.
    root : Path
        The folder reported on (where ``<run>/.hydra/overrides.yaml`` is looked up).

    Returns
    -------
    DataFrame
        A copy, ``label`` changed only for labels that several differently configured runs share.
    """
    part = part.copy()
    if not len(part) or "run" not in part:
        return part
    config = [column for column in part.columns if "." in column and column not in _NOT_CONFIG]
    for label, rows in part.groupby("label", sort=False):
        runs = list(dict.fromkeys(rows["run"]))
        if len(runs) < 2:
            continue
        settings = {run: _first_values(rows[rows["run"] == run], config) for run in runs}
        differ = [column for column in config
                  if len({_text(settings[run][column]) for run in runs}) > 1]
        overrides = {run: _overrides(root, run) for run in runs}
        for run in runs:
            if differ:
                what = ", ".join(f"{column}={_text(settings[run][column])}" for column in differ)
            elif len(set(overrides.values())) == len(runs):
                what = overrides[run] or "no overrides"
            else:
                what = f"run {run}"
            part.loc[(part["label"] == label) & (part["run"] == run), "label"] = f"{label} ({what})"
    return part


def legend(metrics, groups_per_row: bool = True) -> str:
    """What the generic table's columns are: metric, unit, which way is better, and what ``±`` means."""
    lines = ["Each row is one pipeline configuration; `groups` is how many groups (shapes, symbols) ran without "
             "error. Each cell is the mean ± the standard deviation over those groups of each group's value (a "
             "group's value is its mean over its demos), population std (ddof 0)."
             if groups_per_row else "", ""]
    for metric in metrics:
        name, what, unit, better = METRIC_LEGEND.get(metric, (metric, "as in metrics.csv", "?", 0))
        way = {1: "higher is better", -1: "lower is better"}.get(better, "")
        lines.append(f"- **{name}**: {what}; {unit}{'; ' + way if way else ''}.")
    return "\n".join(lines) + "\n"


def not_converged(part) -> str:
    """A line naming the groups whose aligner did not converge (their numbers are in the table all the same)."""
    if "converged" not in part or not len(part):
        return ""
    ok = part[part["error"] == ""] if "error" in part else part
    flags = ok["converged"].map(lambda value: str(value).strip().lower() in ("false", "0", "0.0"))
    rows = ok[flags]
    if not len(rows):
        return f"Every aligner converged ({len(ok)} group(s)).\n"
    names = "; ".join(f"{label}: {group}" for label, group in zip(rows["label"], rows["group"], strict=True))
    return (f"**Not converged: {len(rows)} of {len(ok)} group(s)** ({names}); their values are in the table above "
            "and in metrics.csv, from the aligner's last iteration.\n")


def section(part, saver, root, name: str) -> str:
    """One row per distinct configuration (labels told apart by what differs), its legend, the non-converged groups,
    one figure per configuration."""
    metrics = [metric for metric in SYNCHRONY + ["hausdorff", "dtw"] + GEOMETRY + ["truth_hausdorff", "truth_dtw"]
               if metric in part]
    part = distinct_labels(part, root)
    names = {metric: METRIC_LEGEND[metric][0] for metric in metrics if metric in METRIC_LEGEND}
    return "\n".join([legend(metrics), summary(part, ["label"], metrics, names=names), "",
                      not_converged(part), overlays(root, part, saver, name)])
