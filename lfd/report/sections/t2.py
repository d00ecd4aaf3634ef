"""T2 of the paper (Table II, Fig. 5): synchrony in time against arc length on LASA, per method, beside the paper's."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lfd import figures
from lfd.report import claims
from lfd.report.arrays import group_arrays
from lfd.report.format import markdown_table, verdict_line
from lfd.report.rows import SYNCHRONY, T2_METHODS, expected_groups, method_name, method_order, setting
from lfd.report.tables import METHOD_NAMES, METRIC_NAMES, MULTI_PATTERN_SHAPES, T2_TOLERANCE, demo_values, t2_comparison

__all__ = ["SECTIONS"]


def _num(value: float, digits: int = 3) -> str:
    return "-" if not np.isfinite(value) else f"{value:.{digits}f}"


def _t2_table(rows: list[dict], methods: list[str], with_paper: bool) -> str:
    """Table II: one line per (metric, domain), one column per method; cells off the paper's tolerance marked, and
    "n/a" (with its shape count) for a cell short of the shapes its runs expect."""
    by_key = {(row["method"], row["domain"], row["metric"]): row for row in rows}
    lines = []
    for metric in SYNCHRONY:
        for domain in ("time", "arc_length"):
            line = [METRIC_NAMES[metric], "t" if domain == "time" else "s"]
            for method in methods:
                row = by_key[method, domain, metric]
                if row["shapes"] < row["expected_shapes"]:
                    line.append(f"n/a ({row['shapes']} of {row['expected_shapes']} shapes)")
                    continue
                cell = f"{_num(row['mean'])} ± {_num(row['std'], 4)}"
                if with_paper and np.isfinite(row["paper_mean"]):
                    mark = " ✗" if row["within_tolerance"] is False else ""
                    cell += f" (paper {row['paper_mean']:g} ± {row['paper_std']:g}){mark}"
                line.append(cell)
            lines.append(line)
    for domain in ("time", "arc_length"):
        counts = [min(by_key[method, domain, metric]["shapes"] for metric in SYNCHRONY) for method in methods]
        lines.append([f"shapes ({'t' if domain == 'time' else 's'})", "", *[str(count) for count in counts]])
    return markdown_table(["metric", "domain", *[method_name(method) for method in methods]], lines)


def _t2_inputs(part, methods: list[str]) -> str:
    """What each method saw in each domain, from the rows' settings (the T2 reading's per-method inputs)."""
    ok = part[part["error"] == ""]
    described = []
    for method in methods:
        cells = []
        for domain, name in (("time", "t"), ("arc_length", "s")):
            rows = ok[(ok["method"] == method) & (ok["domain"] == domain)]
            if not len(rows):
                continue
            points = setting(rows, "resample.n_points", "")
            if domain == "time":
                cells.append(f"{name}: {points or '?'} points uniform in time")
            else:
                cells.append(f"{name}: " + (f"SS curves resampled to {points} points in arc length" if points
                                            else "the SS samples"))
        if cells:
            described.append(f"{method_name(method)} ({', '.join(cells)})")
    return "; ".join(described)


def _t2(part, saver, root) -> str:
    values = demo_values(part)
    single = values[~values["group"].isin(MULTI_PATTERN_SHAPES)] if len(values) else values
    methods = method_order(values, T2_METHODS)
    groups = expected_groups(part, "t2")
    single_groups = {group for group in groups if group not in MULTI_PATTERN_SHAPES}
    rows = t2_comparison(values, methods, groups=groups)
    expected = rows[0]["expected_shapes"] if rows else 0
    short = [row for row in rows if row["shapes"] < row["expected_shapes"]]
    extra = [method for method in methods if method not in T2_METHODS]
    dtan = part[part["method"] == "dtan"]
    against = setting(part, "synchrony_against", "demos")
    compared = ("each demonstration on its own normalized parameter (time, or arc length after SS)"
                if against == "demos" else "each method's aligned copies of the demonstrations")
    text = [
        f"Synchrony of {compared} with the method's barycenter, both resampled to "
        f"{setting(part, 'synchrony_points')} points; mean ± std over all (shape, demo) values of the "
        f"{expected} single-pattern LASA shapes the runs expect (the paper's reading; Multi_Models_1-4 left out; "
        "rows 'shapes': how many each column has"
        + (f"; {len(short)} cell(s) short of them show n/a and get no verdict" if short else "") + "); "
        "t = uniform normalized time, s = spatial sampling (delta = 0.02 in the unit box). What each method saw: "
        f"{_t2_inputs(part, methods)}. Better: higher rho and snCSD, lower H and l2 (a sum "
        f"over the points). ✗: more than the tolerance (rho ± {T2_TOLERANCE['rho']}, H ± {T2_TOLERANCE['entropy']}, "
        f"snCSD ± {T2_TOLERANCE['sncsd']}) from the paper. DTAN: loss {setting(dtan, 'align.loss')}, "
        f"{setting(dtan, 'align.epochs')} epochs"
        + (f"; {', '.join(method_name(m) for m in extra)}: not in the paper (no paper numbers)." if extra else ".") + "\n",
        _t2_table(rows, methods, with_paper=True),
        "",
        verdict_line(claims.t2_all_cells(single, T2_METHODS, groups=single_groups)),
        "",
    ]
    for method in extra:  # not a claim of the paper: the same test on a column it does not have
        text += [f"{method_name(method)} (not in the paper): "
                 + verdict_line(claims.t2_all_cells(single, [method], groups=single_groups)), ""]
    text += [
        saver.save(
            figures.boxes_time_vs_arc_length(single, SYNCHRONY, methods, {**METHOD_NAMES, **METRIC_NAMES}),
            "t2_boxes",
            "Fig. 5: time (blue) vs arc length (green), per method, one value per (shape, demo)",
        ),
        _t2_overlays(root, part, saver),
    ]
    multi = sorted(set(values["group"]) & set(MULTI_PATTERN_SHAPES)) if len(values) else []
    if multi:
        text += [
            f"### T2 over all {values['group'].nunique()} shapes (extra, not the paper's reading)\n",
            f"The same metrics with {', '.join(multi)} included (several motions per shape, which normalized time "
            "or arc length pair up point by point although they are not alike).\n",
            _t2_table(t2_comparison(values, methods, single_pattern=False, groups=groups), methods, with_paper=False),
            "",
            verdict_line(claims.t2_all_cells(values, T2_METHODS, groups=groups)),
            "",
        ]
    return "\n".join(text)


def _t2_overlays(root: Path, part, saver) -> str:
    """One figure per domain: every shape's recordings with the six methods' barycenters in colour."""
    text = []
    ok = part[part["error"] == ""]
    for domain, name in (("time", "time"), ("arc_length", "arc length")):
        shapes: dict[str, dict] = {}
        for method in method_order(ok, T2_METHODS):  # every method that ran: one legend entry each
            rows = ok[(ok["method"] == method) & (ok["domain"] == domain)]
            for group, arrays in group_arrays(root, rows).items():
                entry = shapes.setdefault(group, {"raw_x": arrays["raw_x"], "raw_offsets": arrays["raw_offsets"],
                                                  "barycenters": {}})
                entry["barycenters"][method_name(method)] = arrays["barycenter"]
        if shapes:
            figure = figures.barycenter_overlays(shapes, title=f"t2: barycenters, {name}")
            text.append(saver.save(figure, f"t2_{domain}_barycenters",
                                   f"LASA in {name}: recordings (grey), each method's barycenter (colours)"))
    return "\n".join(text)


SECTIONS = {"t2": ("T2: time vs arc length on LASA (paper Table II, Fig. 5)", _t2)}
