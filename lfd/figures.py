"""Figures of lfd's results, one function per figure, each returning a matplotlib Figure (the runner and the report
save them).

Tables passed in are long tables of values (:func:`lfd.report.tables.demo_values`: one row per (run, group, demo,
metric), with columns ``metric`` and ``value`` beside the run's settings), so a box holds one point per demonstration.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = [
    "barycenter_overlays",
    "boxes_by_label",
    "boxes_time_vs_arc_length",
    "delta_curve",
    "metric_against",
    "png",
    "pose_frames",
]

TIME_COLOR, ARC_COLOR = "tab:blue", "tab:green"  # the paper's Fig. 5 colours

#: The overlay figure's layout: a cell's side, the suptitle's, the legend's and the margins' room, in inches; the
#: part of a cell's side that its drawing takes, and of its height that its name takes.
CELL_IN, SUPTITLE_IN, LEGEND_IN, MARGIN_IN = 2.4, 0.4, 0.5, 0.05
CELL_DRAWN, CELL_TITLE = 0.82, 0.08


def _pyplot():
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def png(figure, dpi: int) -> bytes:
    """The figure as PNG bytes, then closed. zlib at its fastest level: on these mostly flat images it is a third
    faster than the default and the file no larger (a 30-group overlay: 0.13 s and 535 kB, against 0.18 s and
    583 kB)."""
    import io

    plt = _pyplot()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, pil_kwargs={"compress_level": 1})
    plt.close(figure)
    return buffer.getvalue()


def _split(values: np.ndarray, offsets: np.ndarray) -> list[np.ndarray]:
    return [values[offsets[i] : offsets[i + 1]] for i in range(len(offsets) - 1)]


def _thin(curve: np.ndarray, max_points: int = 300) -> np.ndarray:
    """About ``max_points`` of a drawn curve's samples, its last one kept (10k-sample recordings draw slowly)."""
    step = max(1, len(curve) // max_points)
    return curve if step == 1 else np.concatenate([curve[::step], curve[-1:]])


def barycenter_overlays(groups: Mapping[str, Mapping[str, np.ndarray]], title: str | None = None, max_groups: int = 30):
    """Each group's recordings (grey) with its barycenter (red) and the true path where known (dashed), in x-y.

    The groups are small multiples, six a row, each scaled into its own cell (equal x and y scale within a cell, so
    a shape keeps its proportions; cells do not share a scale) and named above it. They are drawn in one axes: 30
    separate axes cost most of a run's time outside the method.

    Parameters
    ----------
    groups : mapping of group name -> arrays
        ``raw_x`` (sum N_i, d) and ``raw_offsets`` (D + 1,) the concatenated recordings; optional ``barycenter``
        (M, d) and ``truth`` (P, d). The files ``groups/<group>.npz`` of a run hold exactly these. Optional
        ``barycenters``, a mapping label -> (M, d), draws several methods' barycenters in colour, with a legend.
    title : str, optional
    max_groups : int
        Draw at most this many groups.
    """
    plt = _pyplot()
    from matplotlib.collections import LineCollection

    names = list(groups)[:max_groups]
    columns = min(6, max(1, len(names)))
    rows = max(1, math.ceil(len(names) / columns))
    legend = bool(names) and "barycenters" in groups[names[0]]
    top, bottom = SUPTITLE_IN if title else MARGIN_IN, LEGEND_IN if legend else MARGIN_IN
    width, height = CELL_IN * columns, CELL_IN * rows + top + bottom
    figure = plt.figure(figsize=(width, height))
    axis = figure.add_axes((0, bottom / height, 1, CELL_IN * rows / height))
    axis.set_axis_off()
    axis.set_xlim(0, columns)
    axis.set_ylim(-rows, 0)
    layers: dict[tuple, list[np.ndarray]] = {}  # (colour, width, style, label) -> the segments of every cell
    frames = []
    for cell, name in enumerate(names):
        arrays = groups[name]
        row, column = divmod(cell, columns)
        curves = [("0.6", 0.7, "solid", None, _thin(demo)[:, :2])
                  for demo in _split(np.asarray(arrays["raw_x"]), np.asarray(arrays["raw_offsets"]))]
        if "truth" in arrays:
            curves.append(("k", 1.0, "dashed", "true path", np.asarray(arrays["truth"])[:, :2]))
        if "barycenter" in arrays:
            curves.append(("tab:red", 1.5, "solid", "barycenter", np.asarray(arrays["barycenter"])[:, :2]))
        for index, (label, barycenter) in enumerate(dict(arrays.get("barycenters", {})).items()):
            curves.append((f"C{index}", 1.0, "solid", label, np.asarray(barycenter)[:, :2]))
        points = np.concatenate([curve[-1] for curve in curves])
        low, high = points.min(axis=0), points.max(axis=0)
        scale = CELL_DRAWN / max(float((high - low).max()), 1e-12)
        centre = np.array([column + 0.5, -row - 0.5 - 0.5 * CELL_TITLE])
        for colour, line_width, style, label, curve in curves:
            layers.setdefault((colour, line_width, style, label), []).append((curve - (low + high) / 2) * scale + centre)
        axis.text(column + 0.5, -row - 0.02, str(name), fontsize=8, ha="center", va="top")
        frames.append([(column + 0.02, -row - 0.98), (column + 0.98, -row - 0.98), (column + 0.98, -row - 0.02),
                       (column + 0.02, -row - 0.02), (column + 0.02, -row - 0.98)])
    axis.add_collection(LineCollection(frames, colors="0.85", linewidths=0.6))
    for (colour, line_width, style, label), segments in layers.items():
        axis.add_collection(LineCollection(segments, colors=colour, linewidths=line_width, linestyles=style,
                                           label=label if label is not None else "_nolegend_"))
    if title:
        figure.suptitle(title, y=1 - 0.5 * SUPTITLE_IN / height, va="center")
    if legend:  # one entry per method, below the panels, readable at any size
        handles, labels = axis.get_legend_handles_labels()
        figure.legend(handles, labels, loc="lower center", ncol=min(len(labels), 7), fontsize=9, frameon=False)
    return figure


def boxes_time_vs_arc_length(table, metrics: Sequence[str], methods: Sequence[str], names: Mapping[str, str] = None):
    """Box plots of each metric per method, time (blue) beside arc length (green), as in the paper's Fig. 5.

    Parameters
    ----------
    table : DataFrame
        Long values with columns ``method``, ``domain`` (``"time"`` / ``"arc_length"``), ``metric``, ``value``.
    metrics : list of str
        Metric columns, one panel each.
    methods : list of str
        Methods in display order.
    names : mapping, optional
        Display names of metrics and methods.
    """
    plt = _pyplot()
    names = dict(names or {})
    figure, axes = plt.subplots(1, len(metrics), figsize=(max(3.6, 0.6 * len(methods) + 1.2) * len(metrics), 3.8),
                                squeeze=False)
    for axis, metric in zip(axes[0], metrics, strict=True):
        positions, data, colors = [], [], []
        for index, method in enumerate(methods):
            for offset, domain, color in ((-0.18, "time", TIME_COLOR), (0.18, "arc_length", ARC_COLOR)):
                values = table.loc[(table["method"] == method) & (table["domain"] == domain)
                                   & (table["metric"] == metric), "value"].dropna()
                if len(values):
                    positions.append(index + offset)
                    data.append(values.to_numpy(dtype=float))
                    colors.append(color)
        if data:
            boxes = axis.boxplot(data, positions=positions, widths=0.3, patch_artist=True, showfliers=False)
            for patch, color in zip(boxes["boxes"], colors, strict=True):
                patch.set_facecolor(color)
                patch.set_alpha(0.6)
        axis.set_xticks(range(len(methods)), [names.get(method, method) for method in methods], fontsize=7,
                        rotation=90)  # long names never overlap
        axis.set_title(names.get(metric, metric))
    axes[0][0].plot([], [], color=TIME_COLOR, linewidth=6, alpha=0.6, label="time")
    axes[0][0].plot([], [], color=ARC_COLOR, linewidth=6, alpha=0.6, label="arc length")
    axes[0][0].legend(fontsize=7)
    figure.tight_layout()
    return figure


def boxes_by_label(table, metrics: Sequence[str], labels: Sequence[str], names: Mapping[str, str] = None):
    """Box plots of each metric per pipeline label (the paper's Fig. 8: TIME/GMR, DTW/GMR, SS/GMR, SS/DTAN).

    Parameters
    ----------
    table : DataFrame
        Long values with columns ``label``, ``metric``, ``value`` (one per demo, or per group for the truth errors).
    metrics : list of str
    labels : list of str
        Pipelines in display order.
    """
    plt = _pyplot()
    names = dict(names or {})
    figure, axes = plt.subplots(1, len(metrics), figsize=(3.8 * len(metrics), 3.2), squeeze=False)
    for axis, metric in zip(axes[0], metrics, strict=True):
        data = [table.loc[(table["label"] == label) & (table["metric"] == metric), "value"].dropna().to_numpy(dtype=float)
                for label in labels]
        axis.boxplot(data, widths=0.5, showfliers=False)
        for index, values in enumerate(data, start=1):  # the values themselves, few as they are here
            axis.plot(np.full(len(values), index), values, ".", color="tab:red", markersize=4)
        axis.set_xticks(range(1, len(labels) + 1), labels, fontsize=7, rotation=30, ha="right",
                        rotation_mode="anchor")
        axis.set_title(names.get(metric, metric))
    figure.tight_layout()
    return figure


def metric_against(table, parameter: str, metrics: Sequence[str], by: str = "label", names: Mapping[str, str] = None):
    """Mean +- std of each metric against a swept parameter, one line per ``by`` value (Figs. 6a, 6b, 1b).

    Parameters
    ----------
    table : DataFrame
        Long values with the ``parameter`` column, the ``by`` column, ``metric`` and ``value``.
    parameter : str
        The swept column (``reference``, ``n_components``, ``n_demos``).
    metrics : list of str
        One panel each.
    by : str
        Column whose values get one line each.
    """
    plt = _pyplot()
    names = dict(names or {})
    figure, axes = plt.subplots(1, len(metrics), figsize=(4.0 * len(metrics), 3.0), squeeze=False)
    for axis, metric in zip(axes[0], metrics, strict=True):
        for key, part in table[table["metric"] == metric].groupby(by, sort=False):
            stats = part.groupby(parameter)["value"].agg(["mean", "std"]).sort_index()
            axis.errorbar(stats.index.to_numpy(dtype=float), stats["mean"], yerr=stats["std"].fillna(0.0),
                          marker="o", capsize=3, label=str(key))
        axis.set_xlabel(names.get(parameter, parameter))
        axis.set_title(names.get(metric, metric))
        axis.legend(fontsize=7)
    figure.tight_layout()
    return figure


def delta_curve(history: Sequence[Sequence[float]], max_hausdorff: float, delta: float, title: str | None = None):
    """The delta optimisation (paper Fig. 4a): d_H at every delta tried, the progression and the chosen step.

    Parameters
    ----------
    history : sequence of (delta, d_H)
        In the order evaluated: the progression ``delta_1 * 2^k`` first, then the bisection.
    max_hausdorff : float
        ``d_H*``.
    delta : float
        The chosen step.
    """
    plt = _pyplot()
    steps = np.asarray(history, dtype=float).reshape(-1, 2)
    figure, axis = plt.subplots(figsize=(4.6, 3.2))
    order = np.argsort(steps[:, 0])
    axis.plot(steps[order, 0], steps[order, 1], "k.-", linewidth=0.8, label="d_H(delta), all tried")
    progression = [0]
    for index in range(1, len(steps)):
        if np.isclose(steps[index, 0], 2.0 * steps[progression[-1], 0]):
            progression.append(index)
        else:
            break
    axis.plot(steps[progression, 0], steps[progression, 1], "r.-", label="progression delta_1 * 2^k")
    axis.axhline(max_hausdorff, color="tab:gray", linestyle="--", label="d_H*")
    axis.axvline(delta, color="tab:green", linestyle=":", label=f"delta* = {delta:.4g}")
    axis.set_xscale("log")
    axis.set_xlabel("delta [log scale]")
    axis.set_ylabel("d_H(delta)")
    if title:
        axis.set_title(title, fontsize=9)
    axis.legend(fontsize=7)
    figure.tight_layout()
    return figure


def pose_frames(arrays: Mapping[str, Mapping[str, np.ndarray]], title: str | None = None, n_frames: int = 10):
    """3-D paths with orientation frames along them: the demos (grey) against the barycenter (colour), per pipeline.

    Parameters
    ----------
    arrays : mapping of pipeline label -> arrays
        ``raw_x`` (sum N_i, 3), ``raw_q`` (sum N_i, 4), ``raw_offsets`` (D + 1,), ``barycenter`` (M, 3) and
        ``barycenter_q`` (M, 4), optionally ``truth`` (P, 3): a group's ``groups/<group>.npz``.
    title : str, optional
    n_frames : int
        Frames drawn along each path, evenly spaced in sample index; x, y, z axes in red, green, blue.
    """
    from scipy.spatial.transform import Rotation

    plt = _pyplot()
    labels = list(arrays)
    figure = plt.figure(figsize=(4.2 * max(1, len(labels)), 4.2))
    for index, label in enumerate(labels, start=1):
        group = arrays[label]
        axis = figure.add_subplot(1, max(1, len(labels)), index, projection="3d")
        barycenter = np.asarray(group["barycenter"])
        size = 0.12 * float(np.ptp(barycenter, axis=0).max() or 1.0)

        def frames(x, q, alpha, width):
            at = np.linspace(0, len(x) - 1, n_frames).round().astype(int)
            axes = Rotation.from_quat(q[at]).as_matrix()  # (n, 3, 3), columns = the frame's axes
            for column, color in enumerate(("tab:red", "tab:green", "tab:blue")):
                axis.quiver(*x[at].T, *(size * axes[:, :, column]).T, color=color, alpha=alpha, linewidth=width)

        for x, q in zip(_split(np.asarray(group["raw_x"]), np.asarray(group["raw_offsets"])),
                        _split(np.asarray(group["raw_q"]), np.asarray(group["raw_offsets"])), strict=True):
            thin = _thin(x)
            axis.plot(*thin.T, color="0.6", linewidth=0.6)
            frames(x, q, 0.25, 0.6)
        if "truth" in group:
            axis.plot(*np.asarray(group["truth"]).T, "k--", linewidth=0.8)
        axis.plot(*barycenter.T, color="black", linewidth=1.6)
        frames(barycenter, np.asarray(group["barycenter_q"]), 1.0, 1.4)
        # one scale on all three axes, so that a planar path lies flat and frames keep their right angles
        low, high = barycenter.min(axis=0), barycenter.max(axis=0)
        center, half = 0.5 * (low + high), 0.6 * float((high - low).max() or 1.0)
        setters = (axis.set_xlim, axis.set_ylim, axis.set_zlim)
        for setter, middle, share in zip(setters, center, (1, 1, 0.5), strict=True):
            setter(middle - share * half, middle + share * half)
        axis.set_box_aspect((1, 1, 0.5))
        axis.set_title(label, fontsize=9)
        axis.tick_params(labelsize=6)
    if title:
        figure.suptitle(title, fontsize=9)
    figure.tight_layout()
    return figure
