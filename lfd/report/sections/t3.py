"""T3 of the paper (Table III, Fig. 8a): each pipeline's barycenter against the same reference sets, beside the paper's
(AutoLab), and the synthetic T3 against the true path."""

from __future__ import annotations

import numpy as np

from lfd import figures
from lfd.report import claims
from lfd.report.arrays import overlays
from lfd.report.format import markdown_table, mean_std, verdict_line
from lfd.report.rows import GEOMETRY, T3_LABELS, TRUTH, label_order
from lfd.report.tables import (
    METRIC_NAMES,
    PAPER_T3,
    T3_RATIO_FACTOR,
    demo_values,
    spread,
    t3_comparison,
    t3_ratios,
)

__all__ = ["OWN", "REFERENCES", "SECTIONS"]

#: d_H and d_DTW (root form, the paper's columns; and squared) of every pipeline against the same reference set.
REFERENCES = {"recordings": "the recordings as loaded", "ss": "their spatial samples (the same for every pipeline)"}
#: The paper's reading of Table III: each pipeline against its own processed set (lfd.pipeline.measure.processed_set).
OWN = ("own", "each pipeline's own processed set (the paper's reading: the recordings for TIME/GMR, the DTW-aligned "
              "set for DTW/GMR, the SS samples for SS/GMR, the DTAN-warped demos for SS/DTAN)")


def _t3_table(values, labels: list[str], reference: str, with_paper: bool) -> str:
    lines = []
    for metric in ("hausdorff", "dtw", "dtw_squared"):
        column = f"{metric}_{reference}"
        scale = 100.0 if metric == "hausdorff" else 1.0  # d_H in 1e-2 of the data unit, as the paper
        line = [METRIC_NAMES[column] + (" [1e-2]" if metric == "hausdorff" else "")]
        for label in labels:
            found = values[(values["label"] == label) & (values["metric"] == column)]["value"]
            mean, std, count = spread(np.asarray(found, dtype=float) * scale)
            cell = "-" if not count else f"{mean:.4g} ± {std:.2g}"
            quoted = PAPER_T3.get(metric, {}).get(label)
            if with_paper and quoted:
                cell += f" (paper {quoted[0]} ± {quoted[1]})"
            line.append(cell)
        lines.append(line)
    return markdown_table(["metric", *labels], lines)


def _t3(part, saver, root, truth: bool = False) -> str:
    values = demo_values(part)
    labels = label_order(part, T3_LABELS)
    ok = part[part["error"] == ""]
    experiment = str(part["experiment"].iloc[0])
    groups = ok["group"].nunique()
    text = [
        f"Errors of each barycenter against the same reference sets for every pipeline; mean ± std over all "
        f"({groups} group(s) x demo) values. d_H in 1e-2 of the data unit; d_DTW in root form "
        "(`tslearn.metrics.dtw`, the form the paper's magnitudes fit) and squared (the metrics note's eq. 12). "
        + ("The truth rows compare each barycenter with the TRUE path (one value per path).\n" if truth else
           f"The paper's numbers are over 21 symbols; here {groups} symbol(s).\n"),
    ]
    for reference, what in REFERENCES.items():
        if not (values["metric"] == f"hausdorff_{reference}").any() if len(values) else True:
            continue
        text += [f"Against {what}:\n", _t3_table(values, labels, reference, with_paper=not truth), ""]
        for metric in ("hausdorff", "dtw"):
            text += [verdict_line(claims.t3_order(values, metric, reference)), ""]
    reference, what = OWN
    if len(values) and (values["metric"] == f"hausdorff_{reference}").any():
        text += [f"**The paper's reading** (not a fair comparison, no verdict): against {what}. d_DTW, a sum over "
                 "the DTW path, then shrinks with the number of samples each pipeline kept (thousands recorded against "
                 "tens to hundreds after SS: the table below), which is the pattern of the paper's Table III.\n",
                 _t3_table(values, labels, reference, with_paper=not truth), ""]
        if not truth:
            ratios = t3_ratios(t3_comparison(values, labels, [reference]))
            text += ["Each pipeline's d_DTW over TIME/GMR's in this reading, against the paper's: " + "; ".join(
                f"{label} {ours:.3g} (paper {paper:.3g}, x{ours / paper:.2f})" for label, ours, paper, _ in ratios)
                + f"; within a factor {T3_RATIO_FACTOR:g} for {sum(r[3] for r in ratios)} of {len(ratios)}.", ""]
    if truth:
        lines = []
        for column in ("hausdorff_truth", "dtw_truth", "dtw_squared_truth"):
            scale = 100.0 if column.startswith("hausdorff") else 1.0
            line = [METRIC_NAMES[column] + (" [1e-2]" if scale != 1.0 else "")]
            for label in labels:
                found = values[(values["label"] == label) & (values["metric"] == column)]["value"]
                mean, std, count = spread(np.asarray(found, dtype=float) * scale)
                line.append("-" if not count else f"{mean:.4g} ± {std:.2g} ({count} paths)")
            lines.append(line)
        text += ["Against the true path:\n", markdown_table(["metric", *labels], lines), ""]
    if "points_mean" in ok:  # how many samples each aligner saw
        text += [markdown_table(["", *labels], [["points per demo the aligner saw",
                 *[mean_std(ok.loc[ok["label"] == label, "points_mean"], 0) for label in labels]]]), ""]
    shown = GEOMETRY + [f"{m}_ss" for m in ("hausdorff", "dtw") if (values["metric"] == f"{m}_ss").any()] \
        + (TRUTH if truth else [])
    text += [
        saver.save(figures.boxes_by_label(values, shown, labels, METRIC_NAMES), f"{experiment}_boxes",
                   "Fig. 8a: box plots per pipeline, one point per demo (per path for the truth errors)"),
        overlays(root, part, saver, experiment),
    ]
    return "\n".join(text)


SECTIONS = {
    "t3": ("T3: skill synthesis on AutoLab (paper Table III, Fig. 8a)", _t3),
    "t3_synthetic": ("T3 on synthetic co-manipulation data, against the true path", lambda p, s, r: _t3(p, s, r, truth=True)),
}
