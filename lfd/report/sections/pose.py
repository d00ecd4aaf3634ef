"""The pose section of the report (``experiment=pose``): errors against the true pose path, the verdict, 3-D frames.

The verdict is computed here from the rows (:func:`angle_verdict`); :func:`section` only renders it, with the table
and the figure (:func:`lfd.figures.pose_frames`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lfd.report.arrays import group_arrays
from lfd.figures import pose_frames
from lfd.report.format import markdown_table, mean_std

__all__ = ["POSE_LABELS", "POSE_METRICS", "SECTIONS", "angle_verdict", "section"]

POSE_LABELS = ["TIME/GMR", "SS/EUC", "SS/GMR"]

#: Columns of the pose table and how they read.
POSE_METRICS = {
    "truth_hausdorff": "position d_H to truth (m)",
    "truth_angle_hausdorff": "angle d_H to truth (rad)",
    "truth_angle_mean": "mean angle to truth (rad)",
    "truth_pose_dtw": "pose d_DTW to truth",
    "angle_hausdorff": "angle d_H to demos (rad)",
    "pose_dtw": "pose d_DTW to demos",
}


def angle_verdict(
    rows, metric: str = "truth_angle_hausdorff", better: str = "SS/GMR", than: str = "TIME/GMR", needed: int = 9,
    seeds: int = 10,
) -> dict:
    """Whether ``better``'s ``metric`` is below ``than``'s on at least ``needed`` of the ``seeds`` groups (seeds).

    Parameters
    ----------
    rows : DataFrame
        Metrics rows with ``label``, ``group``, ``error`` and ``metric``; groups are paired by name.

    Returns
    -------
    dict
        ``verdict`` (``"kept"``, ``"not kept"`` or ``"not testable here"``), ``wins`` and ``paired`` (counts),
        ``losses`` (the groups where it is not below, each ``(group, better's value, than's value)``) and ``reason``
        (why not testable, else empty).
    """
    ok = rows[(rows["error"] == "")] if "error" in rows else rows
    if metric not in ok:
        return {"verdict": "not testable here", "wins": 0, "paired": 0, "losses": [], "reason": f"no column {metric}"}
    values = {label: ok[ok["label"] == label].set_index("group")[metric].dropna() for label in (better, than)}
    groups = sorted(set(values[better].index) & set(values[than].index))
    if len(groups) < seeds:
        return {"verdict": "not testable here", "wins": 0, "paired": len(groups), "losses": [],
                "reason": f"{len(groups)} group(s) with both {better} and {than} rows; {seeds} are needed"}
    losses = [(group, float(values[better][group]), float(values[than][group])) for group in groups
              if not values[better][group] < values[than][group]]
    wins = len(groups) - len(losses)
    return {"verdict": "kept" if wins >= needed * len(groups) / seeds else "not kept", "wins": wins,
            "paired": len(groups), "losses": losses, "reason": ""}


def _where(rows, label: str, groups: Sequence[str]) -> str:
    """Where along the true path (0 start, 1 end) ``label``'s angle d_H is attained, on ``groups``."""
    part = rows[(rows["label"] == label) & rows["group"].isin(groups)]
    if "truth_angle_worst_at" not in part or not len(part):
        return "n/a"
    at = part["truth_angle_worst_at"].to_numpy(dtype=float)
    ends = int(((at <= 0.02) | (at >= 0.98)).sum())
    return f"{ends} of {len(at)} at an end of the path (median position {np.median(at):.2f})"


def _explain(rows, verdict: dict, needed: int) -> str:
    """The verdict in words, with the reason computed from the rows when the claim is not kept."""
    claim = f"SS/GMR's angle d_H to the true orientation path below TIME/GMR's on at least {needed} of 10 seeds"
    if verdict["verdict"] == "not testable here":
        return f"Claim ({claim}): **not testable here**: {verdict['reason']}."
    text = f"Claim ({claim}): **{verdict['verdict']}**, {verdict['wins']} of {verdict['paired']} seeds."
    if verdict["verdict"] == "kept":
        return text
    lost = [group for group, _, _ in verdict["losses"]]
    mean = angle_verdict(rows, metric="truth_angle_mean", needed=needed)
    return (
        text + " Why not, from the rows: on the seeds where it is not below, SS/GMR's largest angle error sits "
        f"{_where(rows, 'SS/GMR', lost)}, TIME/GMR's {_where(rows, 'TIME/GMR', lost)}. The Hausdorff distance is "
        "one worst point. At the ends GMR's first and last components each fit one line in the phase over about "
        "1/G of the path, and a line fit of a curved stretch errs most at its end; TIME/GMR's pauses at rest put "
        "hundreds of samples on the end poses, which pull a component onto them, while SS leaves each demo one "
        "sample there (pauses vanish). "
        f"On the mean angle to the true path, SS/GMR is below TIME/GMR on {mean['wins']} of {mean['paired']} seeds"
        f" ({mean['verdict']} under the same 9-of-10 rule), and SS/EUC's angle d_H is below TIME/GMR's on "
        f"{angle_verdict(rows, better='SS/EUC', needed=needed)['wins']} of {verdict['paired']}."
    )


def section(part, saver, root) -> str:
    """The report section of ``experiment=pose``: table over the seeds, the verdict, the 3-D frames of one seed."""
    ok = part[part["error"] == ""]
    labels = [label for label in POSE_LABELS if (ok["label"] == label).any()]
    labels += [label for label in dict.fromkeys(ok["label"]) if label not in labels]
    rows = [[name, *[mean_std(ok.loc[ok["label"] == label, metric]) if metric in ok else "-" for label in labels]]
            for metric, name in POSE_METRICS.items()]
    verdict = angle_verdict(part)
    text = [
        "Synthetic pose demonstrations (`dataset=synthetic_pose`: the figure-8 in the plane z = 0 with the closed-form "
        "orientation path `lfd.datasets.true_orientation('sweep')`, replayed with random timing laws, pauses, sensor "
        "and rotation noise), one group per seed; mean ± std over the seeds. Errors against the TRUE pose path; "
        "angles in rad; pose distance `sqrt(|dp|^2 + (lam theta)^2)` with the `lam` of `metrics.orientation`.\n",
        markdown_table(["metric", *labels], rows),
        "",
        _explain(part, verdict, 9),
        "",
    ]
    per_seed = sorted(set(ok["group"]))
    if per_seed:
        first = per_seed[0]
        arrays = {}
        for label in labels:
            found = group_arrays(root, ok[(ok["label"] == label) & (ok["group"] == first)])
            if first in found and {"raw_q", "barycenter_q"} <= set(found[first]):
                arrays[label] = found[first]
        if arrays:
            text.append(saver.save(pose_frames(arrays, title=f"{first}: demos (grey) and barycenter (black), "
                                               "frames x/y/z in red/green/blue"), "pose_frames",
                                   f"Pose skills, {first}: 3-D paths with orientation frames, demos against the "
                                   "barycenter (dashed: the true path)"))
    return "\n".join(text)


SECTIONS = {"pose": ("Pose skills (issue 12): TIME/GMR, SS/EUC, SS/GMR against the true pose path", section)}
