"""The paper's parameter sweeps: F6a (the reference demo of DTW/GMR), F6b (GMM components G), F1b (demonstrations D);
one table over the parameter, the claim's verdict, the metrics against the parameter."""

from __future__ import annotations

from lfd import figures
from lfd.report import claims
from lfd.report.format import verdict_line
from lfd.report.rows import GEOMETRY, values_table
from lfd.report.tables import METRIC_NAMES, demo_values

__all__ = ["SECTIONS"]


def _sweep(part, saver, root, parameter: str, metrics: list[str], caption: str, name: str, claim=None) -> str:
    if parameter not in part:
        return f"(no column {parameter} in these rows)\n"
    values = demo_values(part)
    metrics = [metric for metric in metrics if len(values) and (values["metric"] == metric).any()]
    text = [values_table(values, ["label", parameter], metrics), ""]
    if claim is not None:
        text += [verdict_line(claim(values)), ""]
    text.append(saver.save(figures.metric_against(values, parameter, metrics, "label", METRIC_NAMES), name, caption))
    return "\n".join(text)


SECTIONS = {
    "f6a": ("F6a: DTW/GMR against the reference demo (paper Fig. 6a)",
            lambda p, s, r: _sweep(p, s, r, "align.reference", GEOMETRY, "Fig. 6a: DTW/GMR per reference demo", "f6a")),
    "f6b": ("F6b: number of GMM components G (paper Fig. 6b)",
            lambda p, s, r: _sweep(p, s, r, "align.n_components", GEOMETRY, "Fig. 6b: metrics against G", "f6b",
                                   claims.f6b_components)),
    "f1b": ("F1b: number of demonstrations D (paper Fig. 1b), errors against the true path",
            lambda p, s, r: _sweep(p, s, r, "n_demos", ["truth_hausdorff", "truth_dtw", *GEOMETRY],
                                   "Fig. 1b: error against D", "f1b", claims.f1b_more_demos)),
}
