"""F7b of the paper (Fig. 7b, Fig. 4): SS/GMR with one delta against each demo's optimal delta, the three parts of the
paper's sentence, the optimisation's d_H against delta."""

from __future__ import annotations

import json

import numpy as np

from lfd import figures
from lfd.report import claims
from lfd.report.format import markdown_table, verdict_line
from lfd.report.rows import GEOMETRY, label_order, values_table
from lfd.report.tables import METRIC_NAMES, demo_values

__all__ = ["SECTIONS"]


def _f7b(part, saver, root) -> str:
    ok = part[part["error"] == ""]
    values = demo_values(part)
    labels = label_order(ok, ["SS/GMR", "SS*/GMR"])
    own = ["hausdorff_own", "dtw_own"] if len(values) and (values["metric"] == "dtw_own").any() else []
    text = [values_table(values, ["label"], GEOMETRY + ["dtw_squared_recordings", *own]), "",
            "The paper's sentence, in three parts tested separately (d_H against the recordings; d_DTW against each "
            "pipeline's own SS samples, where more samples mean a longer DTW sum):", "",
            *[f"- {verdict_line(verdict)}" for verdict in
              (claims.f7b_premise(values), claims.f7b_finer(values), claims.f7b_dtw_direction(values))], ""]
    deltas = []
    for _, row in ok.iterrows():
        if isinstance(row.get("resample_delta"), str) and row.get("resample") == "ss_optimal":
            for index, delta in enumerate(json.loads(row["resample_delta"])):
                found = json.loads(row["resample_hausdorff"])[index]
                deltas.append([row["group"], index, f"{delta:.5g}", f"{found:.5g}"])
    if deltas:
        text += ["Per-demo optimal delta (data unit) and its d_H:\n", markdown_table(["group", "demo", "delta*", "d_H"], deltas), ""]
        first = ok[ok["resample"] == "ss_optimal"].iloc[0]
        history = json.loads(first["resample_history"])[0]
        target = float(first.get("resample.max_hausdorff", np.nan))
        text.append(
            saver.save(
                figures.delta_curve(history, target, json.loads(first["resample_delta"])[0], f"{first['group']}/0"),
                "f7b_delta_curve",
                "Fig. 4a: d_H against delta during the optimisation (demo 0)",
            )
        )
    text.append(saver.save(figures.boxes_by_label(values, GEOMETRY, labels, METRIC_NAMES), "f7b_boxes",
                           "Fig. 7b: SS/GMR with one delta vs each demo's optimal delta, one point per demo"))
    return "\n".join(text)


SECTIONS = {"f7b": ("F7b: per-demo optimal delta (paper Fig. 7b, Fig. 4)", _f7b)}
