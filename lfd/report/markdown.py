"""The Markdown report of a run or multirun folder: the paper's tables rebuilt beside its numbers, and the figures.

``write_report(path)`` reads every ``metrics.csv`` under ``path`` and writes ``report.md`` and ``figures/`` (into
``path`` unless ``out`` says elsewhere). A report holding any of the paper's experiments opens with the fidelity
summary (each claim's verdict, from :mod:`lfd.report.claims`; how many table cells fall within tolerance of the
paper, each miss named), writes ``t2_paper_comparison.csv`` and ``t3_paper_comparison.csv`` beside itself, and ends
with the deviations from the paper that remain. Each experiment found (the ``experiment`` column: t1, t2, t3, ...)
gets its section; rows of runs without an experiment get a generic summary. Failed groups are listed with their
errors. This module decides nothing: the numbers come from :mod:`lfd.report.tables`, the verdicts from the claims.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import numpy as np

from lfd.report import claims, figures, generic, pose
from lfd.report.runs import status_section
from lfd.report.tables import (
    METHOD_NAMES,
    METRIC_NAMES,
    MULTI_PATTERN_SHAPES,
    PAPER_T1,
    PAPER_T3,
    T2_COLUMNS,
    T2_TOLERANCE,
    T3_COLUMNS,
    T3_RATIO_FACTOR,
    demo_values,
    l2_spread,
    markdown_table,
    mean_std,
    read_runs,
    spread,
    summary,
    t2_comparison,
    t3_comparison,
    t3_ratios,
)

__all__ = ["write_report"]

T2_METHODS = list(claims.T2_PAPER_METHODS)
T3_LABELS = list(claims.T3_ORDER)
SYNCHRONY = ["rho", "entropy", "sncsd", "l2"]
#: d_H and d_DTW (root form, the paper's columns; and squared) of every pipeline against the same reference set.
REFERENCES = {"recordings": "the recordings as loaded", "ss": "their spatial samples (the same for every pipeline)"}
#: The paper's reading of Table III: each pipeline against its own processed set (lfd.pipeline.measure.processed_set).
OWN = ("own", "each pipeline's own processed set (the paper's reading: the recordings for TIME/GMR, the DTW-aligned "
              "set for DTW/GMR, the SS samples for SS/GMR, the DTAN-warped demos for SS/DTAN)")
GEOMETRY = ["hausdorff_recordings", "dtw_recordings"]
TRUTH = ["hausdorff_truth", "dtw_truth"]


class _Figures:
    """Saves figures under ``out/figures`` and hands back their Markdown links."""

    def __init__(self, out: Path) -> None:
        self.folder = out / "figures"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.saved: set[str] = set()

    def save(self, figure, name: str, caption: str) -> str:
        import matplotlib.pyplot as plt

        name = base = re.sub(r"[^A-Za-z0-9_.-]+", "_", name)
        copy = 1
        while name in self.saved:  # two figures of one name in a report: neither overwrites the other
            copy += 1
            name = f"{base}_{copy}"
        self.saved.add(name)
        figure.savefig(self.folder / f"{name}.png", dpi=150)
        plt.close(figure)
        return f"![{caption}](figures/{name}.png)\n\n*{caption}*\n"


def _labels(part, preferred: list[str]) -> list[str]:
    present = list(dict.fromkeys(part["label"]))
    return [label for label in preferred if label in present] + [label for label in present if label not in preferred]


def _group_arrays(root: Path, rows) -> dict[str, dict]:
    """The saved arrays (``groups/<group>.npz``) of each row's group, by group name."""
    groups = {}
    for _, row in rows.iterrows():
        file = root / row["run"] / "groups" / f"{re.sub(r'[^A-Za-z0-9_.-]', '_', str(row['group']))}.npz"
        if file.exists():
            with np.load(file) as arrays:
                groups[str(row["group"])] = dict(arrays)
    return groups


def _overlays(root: Path, part, saver: _Figures, experiment: str) -> str:
    text = []
    order = {label: index for index, label in enumerate(_labels(part, T3_LABELS))}
    part = part.sort_values("label", key=lambda labels: labels.map(order), kind="stable")
    for (run, label), rows in part.groupby(["run", "label"], sort=False):
        groups = _group_arrays(root, rows)
        if groups:
            figure = figures.barycenter_overlays(groups, title=f"{experiment}: {label}")
            text.append(saver.save(figure, f"{experiment}_{label}_barycenters", f"{label}: recordings (grey), barycenter (red)"))
    return "\n".join(text)


def _t1_paper(name: str) -> tuple[float, float] | None:
    """The paper's Table I entry for a timed method (its SS was Python: ``ss_python_<delta>`` and ``ss_<delta>``)."""
    return PAPER_T1.get(name.replace("ss_python_", "ss_"))


def _t1(part, saver, root) -> str:
    names = [column[len("seconds_"):] for column in part.columns
             if column.startswith("seconds_") and not column.endswith("_std")
             and column not in ("seconds_resample", "seconds_align", "seconds_metrics")]
    rows = []
    for name in names:
        quoted = _t1_paper(name)
        rows.append(
            [
                name,
                f"{part[f'seconds_{name}'].mean():.4g} ± {part[f'seconds_{name}_std'].mean():.2g}",  # std over demos
                f"{part[f'ratio_{name}'].mean():.4f}",
                f"{quoted[0]} ± {quoted[1]}" if quoted else "-",
                f"{quoted[0] / PAPER_T1['dtw'][0]:.4f}" if quoted else "-",
            ]
        )
    samples = mean_std(part["samples_mean"], 0) if "samples_mean" in part else "-"
    compiled = _setting(part, "fastdtw_compiled", "?")
    fastdtw = {"1": "compiled (its C extension)", "0": "its pure-Python path (no C extension here)"}.get(compiled, "?")
    return (
        "Run time per trajectory, measured side by side in one process (each demo warped against the next one by "
        f"the DTW variants; mean samples per recording: {samples}; signals of {_setting(part, 'signal_dims')} "
        "dimension(s), every method on the same ones). DTW and cDTW (Sakoe-Chiba band of "
        f"{_setting(part, 'cdtw_band')} of the longer series) are dtaidistance's compiled C; FastDTW is {fastdtw}; "
        "`ss_<delta>` is lfd's compiled spatial sampling, `ss_python_<delta>` Algorithm 1 in plain Python (the form "
        "the paper timed). Absolute times belong to the machine; the ratios to full DTW are what compares.\n\n"
        + markdown_table(["method", "seconds ± std over demos (this machine)", "ratio to DTW", "paper [s]",
                          "paper ratio"], rows)
        + "\n"
    )


def _setting(part, column: str, default: str = "?") -> str:
    """The distinct values of a config column in these rows, as text (``default`` when the column is absent)."""
    if column not in part:
        return default
    values = [
        str(int(v)) if isinstance(v, float) and v.is_integer() else str(v) for v in part[column].dropna().unique()
    ]
    return ", ".join(values) if values else default


def _name(method: str) -> str:
    return METHOD_NAMES.get(method, method)


def _methods(values, preferred: list[str]) -> list[str]:
    """``preferred`` first, then any other method found in the values (e.g. DTAN with its own objective)."""
    present = list(dict.fromkeys(values["method"])) if len(values) and "method" in values else []
    return preferred + [method for method in present if method not in preferred]


def _verdict_line(verdict: claims.Verdict) -> str:
    quote = f' The paper: "{verdict.quote}"' if verdict.quote else ""
    return f"{verdict.claim}: **{verdict.verdict}** ({verdict.numbers}).{quote}"


def _expected_groups(table, experiment: str) -> set:
    """The groups the runs of ``experiment`` hold or expect (their ``run.json``), so that a cut run shows as short."""
    part = table[table["experiment"] == experiment] if "experiment" in table else table.iloc[0:0]
    groups = set(part["group"].dropna().astype(str))
    runs = set(part["run"]) if "run" in part else set()
    status = table.attrs.get("completeness")
    for run in getattr(status, "runs", ()):
        if run.run in runs and run.groups:
            groups |= set(run.groups)
    return groups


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
    return markdown_table(["metric", "domain", *[_name(method) for method in methods]], lines)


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
            points = _setting(rows, "resample.n_points", "")
            if domain == "time":
                cells.append(f"{name}: {points or '?'} points uniform in time")
            else:
                cells.append(f"{name}: " + (f"SS curves resampled to {points} points in arc length" if points
                                            else "the SS samples"))
        if cells:
            described.append(f"{_name(method)} ({', '.join(cells)})")
    return "; ".join(described)


def _t2(part, saver, root) -> str:
    values = demo_values(part)
    single = values[~values["group"].isin(MULTI_PATTERN_SHAPES)] if len(values) else values
    methods = _methods(values, T2_METHODS)
    groups = _expected_groups(part, "t2")
    single_groups = {group for group in groups if group not in MULTI_PATTERN_SHAPES}
    rows = t2_comparison(values, methods, groups=groups)
    expected = rows[0]["expected_shapes"] if rows else 0
    short = [row for row in rows if row["shapes"] < row["expected_shapes"]]
    extra = [method for method in methods if method not in T2_METHODS]
    dtan = part[part["method"] == "dtan"]
    against = _setting(part, "synchrony_against", "demos")
    compared = ("each demonstration on its own normalized parameter (time, or arc length after SS)"
                if against == "demos" else "each method's aligned copies of the demonstrations")
    text = [
        f"Synchrony of {compared} with the method's barycenter, both resampled to "
        f"{_setting(part, 'synchrony_points')} points; mean ± std over all (shape, demo) values of the "
        f"{expected} single-pattern LASA shapes the runs expect (the paper's reading; Multi_Models_1-4 left out; "
        "rows 'shapes': how many each column has"
        + (f"; {len(short)} cell(s) short of them show n/a and get no verdict" if short else "") + "); "
        "t = uniform normalized time, s = spatial sampling (delta = 0.02 in the unit box). What each method saw: "
        f"{_t2_inputs(part, methods)}. Better: higher rho and snCSD, lower H and l2 (a sum "
        f"over the points). ✗: more than the tolerance (rho ± {T2_TOLERANCE['rho']}, H ± {T2_TOLERANCE['entropy']}, "
        f"snCSD ± {T2_TOLERANCE['sncsd']}) from the paper. DTAN: loss {_setting(dtan, 'align.loss')}, "
        f"{_setting(dtan, 'align.epochs')} epochs"
        + (f"; {', '.join(_name(m) for m in extra)}: not in the paper (no paper numbers)." if extra else ".") + "\n",
        _t2_table(rows, methods, with_paper=True),
        "",
        _verdict_line(claims.t2_all_cells(single, T2_METHODS, groups=single_groups)),
        "",
    ]
    for method in extra:  # not a claim of the paper: the same test on a column it does not have
        text += [f"{_name(method)} (not in the paper): "
                 + _verdict_line(claims.t2_all_cells(single, [method], groups=single_groups)), ""]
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
            _verdict_line(claims.t2_all_cells(values, T2_METHODS, groups=groups)),
            "",
        ]
    return "\n".join(text)


def _t2_overlays(root: Path, part, saver: _Figures) -> str:
    """One figure per domain: every shape's recordings with the six methods' barycenters in colour."""
    text = []
    ok = part[part["error"] == ""]
    for domain, name in (("time", "time"), ("arc_length", "arc length")):
        shapes: dict[str, dict] = {}
        for method in _methods(ok, T2_METHODS):  # every method that ran: one legend entry each
            rows = ok[(ok["method"] == method) & (ok["domain"] == domain)]
            for group, arrays in _group_arrays(root, rows).items():
                entry = shapes.setdefault(group, {"raw_x": arrays["raw_x"], "raw_offsets": arrays["raw_offsets"],
                                                  "barycenters": {}})
                entry["barycenters"][_name(method)] = arrays["barycenter"]
        if shapes:
            figure = figures.barycenter_overlays(shapes, title=f"t2: barycenters, {name}")
            text.append(saver.save(figure, f"t2_{domain}_barycenters",
                                   f"LASA in {name}: recordings (grey), each method's barycenter (colours)"))
    return "\n".join(text)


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
    labels = _labels(part, T3_LABELS)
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
            text += [_verdict_line(claims.t3_order(values, metric, reference)), ""]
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
        _overlays(root, part, saver, experiment),
    ]
    return "\n".join(text)


def _values_table(values, by: list[str], metrics: list[str]) -> str:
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


def _sweep(part, saver, root, parameter: str, metrics: list[str], caption: str, name: str, claim=None) -> str:
    if parameter not in part:
        return f"(no column {parameter} in these rows)\n"
    values = demo_values(part)
    metrics = [metric for metric in metrics if len(values) and (values["metric"] == metric).any()]
    text = [_values_table(values, ["label", parameter], metrics), ""]
    if claim is not None:
        text += [_verdict_line(claim(values)), ""]
    text.append(saver.save(figures.metric_against(values, parameter, metrics, "label", METRIC_NAMES), name, caption))
    return "\n".join(text)


def _f7b(part, saver, root) -> str:
    ok = part[part["error"] == ""]
    values = demo_values(part)
    labels = _labels(ok, ["SS/GMR", "SS*/GMR"])
    own = ["hausdorff_own", "dtw_own"] if len(values) and (values["metric"] == "dtw_own").any() else []
    text = [_values_table(values, ["label"], GEOMETRY + ["dtw_squared_recordings", *own]), "",
            "The paper's sentence, in three parts tested separately (d_H against the recordings; d_DTW against each "
            "pipeline's own SS samples, where more samples mean a longer DTW sum):", "",
            *[f"- {_verdict_line(verdict)}" for verdict in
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


def _generic(part, saver, root, name: str) -> str:
    """One row per distinct configuration (labels told apart by what differs), its legend, the non-converged groups,
    one figure per configuration."""
    metrics = [metric for metric in SYNCHRONY + ["hausdorff", "dtw"] + GEOMETRY + ["truth_hausdorff", "truth_dtw"]
               if metric in part]
    part = generic.distinct_labels(part, root)
    names = {metric: generic.METRIC_LEGEND[metric][0] for metric in metrics if metric in generic.METRIC_LEGEND}
    return "\n".join([generic.legend(metrics), summary(part, ["label"], metrics, names=names), "",
                      generic.not_converged(part), _overlays(root, part, saver, name)])


SECTIONS = {
    "t1": ("T1: run times (paper Table I)", _t1),
    "t2": ("T2: time vs arc length on LASA (paper Table II, Fig. 5)", _t2),
    "t3": ("T3: skill synthesis on AutoLab (paper Table III, Fig. 8a)", _t3),
    "t3_synthetic": ("T3 on synthetic co-manipulation data, against the true path", lambda p, s, r: _t3(p, s, r, truth=True)),
    "f6a": ("F6a: DTW/GMR against the reference demo (paper Fig. 6a)",
            lambda p, s, r: _sweep(p, s, r, "align.reference", GEOMETRY, "Fig. 6a: DTW/GMR per reference demo", "f6a")),
    "f6b": ("F6b: number of GMM components G (paper Fig. 6b)",
            lambda p, s, r: _sweep(p, s, r, "align.n_components", GEOMETRY, "Fig. 6b: metrics against G", "f6b",
                                   claims.f6b_components)),
    "f7b": ("F7b: per-demo optimal delta (paper Fig. 7b, Fig. 4)", _f7b),
    "f1b": ("F1b: number of demonstrations D (paper Fig. 1b), errors against the true path",
            lambda p, s, r: _sweep(p, s, r, "n_demos", ["truth_hausdorff", "truth_dtw", *GEOMETRY],
                                   "Fig. 1b: error against D", "f1b", claims.f1b_more_demos)),
    "pose": ("Pose skills (issue 12): TIME/GMR, SS/EUC, SS/GMR against the true pose path", pose.section),
}


#: The experiments of the paper (SPEC section 6): a report holding any of them opens with the fidelity summary.
PAPER_EXPERIMENTS = ("t1", "t2", "t3", "t3_synthetic", "f6a", "f6b", "f7b", "f1b")


def _experiment(values, name: str):
    return values[values["experiment"] == name] if len(values) and "experiment" in values else values.iloc[0:0]


def _fidelity(values, t2_groups: set | None = None) -> str:
    """The report's opening: each claim's verdict, and how many table cells fall within tolerance of the paper.

    ``t2_groups``: the shapes the T2 runs expect (a cell short of them is n/a and counts as no verdict).
    """
    verdicts = claims.paper_claims(values, t2_groups=t2_groups)
    lines = [markdown_table(["claim", "verdict", "numbers", "the paper's sentence"],
                            [[v.claim, f"**{v.verdict}**", v.numbers.replace("|", "/"),
                              f'"{v.quote}"' if v.quote else ""] for v in verdicts]),
             ""]
    t2 = _experiment(values, "t2")
    if len(t2):
        rows = t2_comparison(t2, _methods(t2, T2_METHODS), groups=t2_groups)
        paper_cells = [row for row in rows if row["method"] in T2_METHODS and row["metric"] in T2_TOLERANCE]
        scored = [row for row in paper_cells if isinstance(row["within_tolerance"], bool)]
        within = [row for row in scored if row["within_tolerance"]]
        short = [row for row in paper_cells if not isinstance(row["within_tolerance"], bool)]
        expected = paper_cells[0]["expected_shapes"] if paper_cells else 0
        lines.append(
            f"**T2 (paper reading, {expected} single-pattern shapes expected): {len(within)} of {len(paper_cells)} "
            f"rho/H/snCSD cells within tolerance of the paper** (rho ± {T2_TOLERANCE['rho']}, H ± "
            f"{T2_TOLERANCE['entropy']}, snCSD ± {T2_TOLERANCE['sncsd']}, on the mean)"
            + (f"; {len(short)} cell(s) n/a, short of their shapes: no count can be claimed for them." if short
               else ".")
        )
        off = [f"{_name(row['method'])} {METRIC_NAMES[row['metric']]} "
               f"{'t' if row['domain'] == 'time' else 's'}: {row['mean']:.4f} vs paper {row['paper_mean']:g} "
               f"({row['mean'] - row['paper_mean']:+.4f})" for row in scored if not row["within_tolerance"]]
        off += [f"{_name(row['method'])} {METRIC_NAMES[row['metric']]} {'t' if row['domain'] == 'time' else 's'}: "
                f"n/a ({row['shapes']} of {row['expected_shapes']} shapes)" for row in short]
        if off:
            lines.append("Not within tolerance, or n/a: " + "; ".join(off) + ".")
        complete_l2 = [row for row in rows if row["metric"] == "l2" and np.isfinite(row["ratio"])
                       and row["shapes"] == row["expected_shapes"]]
        ratios = [row["ratio"] for row in complete_l2]
        if ratios:
            cv = l2_spread(complete_l2, sorted({row["method"] for row in complete_l2}))
            lines.append(
                "l2: its scale is unresolved (the paper does not say how l2 was normalized; mean over the paper's "
                f"as a ratio: {min(ratios):.3f} to {max(ratios):.3f} over {len(ratios)} cells). Its spread can be read: "
                "coefficient of variation (std / mean over the (shape, demo) values, averaged over the methods) "
                + ", ".join(f"{'t' if domain == 'time' else 's'} {ours:.2f} (paper {paper:.2f})"
                            for domain, (ours, paper) in cv.items()) + ".")
        lines.append("")
    for experiment in ("t3",):  # the synthetic T3 has no paper numbers
        part = _experiment(values, experiment)
        if not len(part):
            continue
        rows = t3_comparison(part, _labels(part, T3_LABELS))
        for reading, what in (("same reference", "every pipeline against the same sets (the fair comparison)"),
                              ("paper", "each pipeline against its own processed set (the paper's reading)")):
            scored = [row for row in rows if row["reading"] == reading and isinstance(row["within_tolerance"], bool)]
            if not scored:
                continue
            inside = [row for row in scored if row["within_tolerance"]]
            lines.append(
                f"**{experiment}, {what}: {len(inside)} of {len(scored)} d_H / d_DTW cells within the paper's mean ± "
                "std** (its spread over 21 symbols): " + "; ".join(
                    f"{row['method']} {METRIC_NAMES[row['metric']]} vs {row['domain']} {row['mean']:.3g} "
                    f"(paper {row['paper_mean']:g}){'' if row['within_tolerance'] else ' ✗'}" for row in scored) + ".")
        ratios = t3_ratios(rows)
        if ratios:
            lines.append(
                f"**{experiment}, the paper's reading: d_DTW over TIME/GMR's within a factor {T3_RATIO_FACTOR:g} of "
                f"the paper's for {sum(r[3] for r in ratios)} of {len(ratios)} pipelines**: " + "; ".join(
                    f"{label} {ours:.3g} (paper {paper:.3g}, x{ours / paper:.2f}){'' if within else ' ✗'}"
                    for label, ours, paper, within in ratios) + ".")
        lines.append("")
    return "\n".join(lines)


def _range(values, label: str | None = None, metric: str | None = None) -> str:
    """``min to max`` of a selection of values, or ``n/a``."""
    rows = values
    if label is not None:
        rows = rows[rows["label"] == label]
    if metric is not None:
        rows = rows[rows["metric"] == metric]
    found = np.asarray(rows["value"], dtype=float) if len(rows) else np.array([])
    found = found[np.isfinite(found)]
    return "n/a" if not found.size else f"{found.min():.4g} to {found.max():.4g}"


def _deviations(table, values) -> str:
    """Every remaining deviation from the paper, with its reason and, where the rows have it, the number."""
    ok = table[table["error"] == ""]
    items = []
    dtan = ok[ok["method"].astype(str).str.startswith("dtan")] if "method" in ok else ok.iloc[0:0]
    moved = []
    if "warp_deviation" in dtan and len(dtan):
        for method, part in dtan.groupby("method", sort=True):
            moved.append(f"{_name(method)} ({', '.join(sorted(set(part['label'])))}) at most "
                         f"{part['warp_deviation'].max():.2g}")
    items.append(
        "**DTAN** as the authors' script ran it (loss MSE between the warped and the input curves, no prior, the "
        "library's default tessellation of 6 cells): that loss is minimal at the identity warp, so the warps stay "
        "there and the paper's 'DTAN' (T2) and 'SS/DTAN' (T3) are the mean of the (Bernstein-smoothed) curves. That "
        "is what the paper measured, so the paper's columns use it; DTAN with its own objective (within-class "
        "variance plus the smoothness prior) is a separate, labelled column."
        + (f" Largest distance of a warp from the identity on [0, 1]: {'; '.join(moved)}." if moved else ""))
    t1 = _experiment(values, "t1")
    t1_rows = table[table["experiment"] == "t1"] if "experiment" in table else table.iloc[0:0]
    if len(t1) or len(t1_rows):
        items.append(
            "**T1** times this library's implementations, not the authors': " + _t1_note(t1_rows[t1_rows["error"] == ""]) + " Absolute "
            "times belong to the machine; only ratios to full DTW measured side by side compare.")
    f7b = table[(table["experiment"] == "f7b") & (table["error"] == "")] if "experiment" in table else table.iloc[0:0]
    deltas = [delta for raw in f7b.get("resample_delta", []) if isinstance(raw, str) and raw.startswith("[")
              for delta in json.loads(raw)]
    optimal = [delta for raw, kind in zip(f7b.get("resample_delta", []), f7b.get("resample", []), strict=False)
               if kind == "ss_optimal" and isinstance(raw, str) for delta in json.loads(raw)]
    if deltas:
        items.append(
            f"**F7b** on symbol {', '.join(sorted(set(f7b['group'].astype(str))))} only: each demo's optimal delta "
            f"(d_H* = 4 mm) comes out at {min(optimal) * 1e3:.2f} to {max(optimal) * 1e3:.2f} mm"
            + (", coarser than the fixed 5 mm, so d_H cannot come out lower as in the paper"
               if optimal and min(optimal) >= 0.005 else "") + " (verdict in the F7b section)."
            if optimal else "**F7b**: no optimal-delta rows.")
    f1b = table[(table["experiment"] == "f1b") & (table["error"] == "")] if "experiment" in table else table.iloc[0:0]
    if len(f1b) and "dataset.noise" in f1b:
        items.append(
            f"**F1b** on synthetic demonstrations (the paper's Fig. 1b data are not given): one known path replayed "
            f"with random timing laws and {_setting(f1b, 'dataset.noise')} (data unit) of sensor noise per sample, so "
            f"that they differ in space as well as in time; {f1b['group'].nunique()} seeds, D = "
            f"{_setting(f1b, 'n_demos')}.")
    f6b = _experiment(values, "f6b")
    if len(f6b):
        items.append(
            "**F6b** on symbol 17 only: DTW/GMR's d_H moves strongly with G at small G (d_H "
            f"{_range(f6b, 'DTW/GMR', 'hausdorff_recordings')} m over G), the others less (TIME/GMR "
            f"{_range(f6b, 'TIME/GMR', 'hausdorff_recordings')}, SS/GMR {_range(f6b, 'SS/GMR', 'hausdorff_recordings')}).")
    entropy = values[values["metric"] == "entropy"] if len(values) else values
    if len(entropy):
        items.append(
            "**Entropy in nats**, not base 10 as the metrics note says: a pair's base-10 symbolic entropy is at most "
            f"log10(9) = {np.log10(9):.3f}, below the paper's 1.2-1.3, so the published values are natural-log "
            f"(multiSyncPy's convention); here H ranges {_range(entropy)}.")
    t3 = _experiment(values, "t3")
    if len(t3):
        symbols = sorted(set(t3["group"].astype(str)))
        items.append(
            f"**T3 on {len(symbols)} AutoLab symbol(s)** ({', '.join(symbols)}): only symbol 17 ships offline; the "
            "paper's Table III averages 21 symbols, so its std is over symbols and ours over demos. The synthetic T3 "
            "(21 known paths) stands in for the breadth, with errors to the true path.")
    if len(t3):
        items.append(
            "**T3's reference set**: the paper does not say what d_H and d_DTW compare the barycenter with. Every "
            "pipeline is scored against the same sets, the recordings as loaded (the verdicts of the summary) and "
            "their SS samples; the paper's reading (each pipeline against its own processed set, whose d_DTW sums "
            "over far fewer path steps for the SS pipelines) is shown beside the paper's cells without a verdict, as "
            "it is how the paper's 15x smaller d_DTW of the SS pipelines comes about, not a fair comparison.")
    failed = table[table["error"] != ""]
    if len(failed):
        items.append(f"**{len(failed)} group(s) failed** (listed under 'Failed groups'); every table compares only "
                     "what ran.")
    return "\n".join(f"- {item}" for item in items) + "\n"


def _t1_note(rows) -> str:
    """What T1's rows say about the implementations that were timed."""
    if not len(rows):
        return "no T1 rows."
    compiled = _setting(rows, "fastdtw_compiled", "?")
    fastdtw = {"1": "FastDTW compiled", "0": "FastDTW's pure-Python path (its C extension did not build here)"}
    ratios = {name: rows[f"ratio_{name}"].mean() for name in ("cdtw", "fastdtw", "ss_0.001", "ss_python_0.001")
              if f"ratio_{name}" in rows}
    shown = ", ".join(f"{name} {value:.3g}" for name, value in ratios.items())
    return (f"banded cDTW and full DTW in dtaidistance's C, {fastdtw.get(compiled, 'FastDTW ?')}, SS compiled and as "
            f"a Python transcription of Algorithm 1 (ratios to DTW here: {shown}; the paper's: cdtw 0.342, fastdtw "
            "0.0033, ss_0.001 0.0125).")


def _write_comparisons(values, out: Path, t2_groups: set | None = None) -> list[Path]:
    """docs/t2_paper_comparison.csv (with each cell's shape count) and docs/t3_paper_comparison.csv (both readings,
    named in its ``reading`` column), from the values of the runs."""
    import pandas as pd

    written = []
    t2, t3 = _experiment(values, "t2"), _experiment(values, "t3")
    if len(t2):
        rows = t2_comparison(t2, _methods(t2, T2_METHODS), groups=t2_groups)
        written.append(out / "t2_paper_comparison.csv")
        pd.DataFrame(rows)[T2_COLUMNS].to_csv(written[-1], index=False)
    if len(t3):
        rows = t3_comparison(t3, _labels(t3, T3_LABELS))
        written.append(out / "t3_paper_comparison.csv")
        pd.DataFrame(rows, columns=T3_COLUMNS).to_csv(written[-1], index=False)
    return written


def write_report(
    path: str | Path, out: str | Path | None = None, title: str = "lfd report", preamble: str = "",
    filename: str = "report.md",
) -> Path:
    """Write ``report.md`` and ``figures/`` for the runs under ``path``.

    Parameters
    ----------
    path : str or Path
        A run folder (holding ``metrics.csv``) or a multirun folder (searched recursively).
    out : str or Path, optional
        Folder for ``report.md`` and ``figures/``; ``path`` when omitted.
    title : str
        The report's heading.
    preamble : str
        Markdown put under the heading (e.g. how the runs were made and how long they took).
    filename : str
        Name of the Markdown file in ``out``.

    Returns
    -------
    Path
        The report file.
    """
    root = Path(path)
    table = read_runs(root)
    status = table.attrs["completeness"]
    out = Path(out) if out is not None else root
    out.mkdir(parents=True, exist_ok=True)
    saver = _Figures(out)
    failed = table[table["error"] != ""]
    values = demo_values(table)
    paper = bool(set(table["experiment"].dropna().astype(str)) & set(PAPER_EXPERIMENTS))
    lines = [f"# {title}", ""]
    if paper:
        t2_groups = _expected_groups(table, "t2") if "t2" in set(table["experiment"].dropna().astype(str)) else None
        lines += ["## Fidelity to the paper", "", _fidelity(values, t2_groups), ""]
        _write_comparisons(values, out, t2_groups)
    lines += [preamble, "" if preamble else "",
              f"Source: `{root}`: {table['run'].nunique()} run(s), {len(table)} group rows, {len(failed)} failed.", "",
              "## Run status", "", status_section(status), ""]
    if len(failed):
        lines += ["## Failed groups", "",
                  markdown_table(["experiment", "pipeline", "group", "error"],
                                 [[row["experiment"], row["label"], row["group"], str(row["error"]).replace("|", "/")[:300]]
                                  for _, row in failed.iterrows()]), ""]
    experiments = table["experiment"].fillna("").astype(str)
    found = list(dict.fromkeys(experiments))
    for experiment in [name for name in SECTIONS if name in found] + [name for name in found if name not in SECTIONS]:
        part = table[experiments == experiment]
        heading, section = SECTIONS.get(experiment, (f"Runs{' of ' + experiment if experiment else ''}", None))
        lines += [f"## {heading}", ""]
        try:
            lines.append(section(part, saver, root) if section else _generic(part, saver, root, experiment or "run"))
        except Exception as error:  # noqa: BLE001 - one broken section must not lose the others
            if os.environ.get("LFD_REPORT_STRICT"):  # the test suite: a broken section fails it
                raise
            lines.append(f"(this section could not be built: {type(error).__name__}: {error})")
        lines.append("")
    if paper:
        lines += ["## Deviations from the paper that remain, and why", "", _deviations(table, values)]
    report = out / filename
    report.write_text("\n".join(lines))
    return report
