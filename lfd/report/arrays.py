"""The arrays each run saved per group (``groups/<group>.npz``), and the barycenter overlays drawn from them."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from lfd import figures
from lfd.report.rows import T3_LABELS, label_order

__all__ = ["group_arrays", "overlays"]


def group_arrays(root: Path, rows) -> dict[str, dict]:
    """The saved arrays (``groups/<group>.npz``) of each row's group, by group name."""
    groups = {}
    for _, row in rows.iterrows():
        file = root / row["run"] / "groups" / f"{re.sub(r'[^A-Za-z0-9_.-]', '_', str(row['group']))}.npz"
        if file.exists():
            with np.load(file) as arrays:
                groups[str(row["group"])] = dict(arrays)
    return groups


def overlays(root: Path, part, saver, experiment: str) -> str:
    """One figure per (run, pipeline): its groups' recordings (grey) and barycenter (red); their Markdown links.

    ``saver`` is the report's figure saver (``save(figure, name, caption) -> str``).
    """
    text = []
    order = {label: index for index, label in enumerate(label_order(part, T3_LABELS))}
    part = part.sort_values("label", key=lambda column: column.map(order), kind="stable")
    for (run, label), rows in part.groupby(["run", "label"], sort=False):
        groups = group_arrays(root, rows)
        if groups:
            figure = figures.barycenter_overlays(groups, title=f"{experiment}: {label}")
            text.append(saver.save(figure, f"{experiment}_{label}_barycenters", f"{label}: recordings (grey), barycenter (red)"))
    return "\n".join(text)
