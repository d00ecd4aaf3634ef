"""The parts of a report that hold the paper's experiments: the fidelity summary that opens it, the machine-readable
comparisons (docs/t2_paper_comparison.csv, docs/t3_paper_comparison.csv), and the deviations that close it.

Rendering only: the verdicts come from :mod:`lfd.report.claims`, the numbers from :mod:`lfd.report.tables`.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from lfd.report import claims
from lfd.report.format import markdown_table
from lfd.report.rows import T2_METHODS, T3_LABELS, experiment_rows, label_order, method_name, method_order, setting
from lfd.report.tables import (
    METRIC_NAMES,
    T2_COLUMNS,
    T2_TOLERANCE,
    T3_COLUMNS,
    T3_RATIO_FACTOR,
    l2_spread,
    t2_comparison,
    t3_comparison,
    t3_ratios,
)

__all__ = ["PAPER_EXPERIMENTS", "deviations", "fidelity", "write_comparisons"]

#: The experiments of the paper (SPEC section 6): a report holding any of them opens with the fidelity summary.
PAPER_EXPERIMENTS = ("t1", "t2", "t3", "t3_synthetic", "f6a", "f6b", "f7b", "f1b")


def fidelity(values, t2_groups: set | None = None) -> str:
    """The report's opening: each claim's verdict, and how many table cells fall within tolerance of the paper.

    ``t2_groups``: the shapes the T2 runs expect (a cell short of them is n/a and counts as no verdict).
    """
    verdicts = claims.paper_claims(values, t2_groups=t2_groups)
    lines = [markdown_table(["claim", "verdict", "numbers", "the paper's sentence"],
                            [[v.claim, f"**{v.verdict}**", v.numbers.replace("|", "/"),
                              f'"{v.quote}"' if v.quote else ""] for v in verdicts]),
             ""]
    t2 = experiment_rows(values, "t2")
    if len(t2):
        rows = t2_comparison(t2, method_order(t2, T2_METHODS), groups=t2_groups)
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
        off = [f"{method_name(row['method'])} {METRIC_NAMES[row['metric']]} "
               f"{'t' if row['domain'] == 'time' else 's'}: {row['mean']:.4f} vs paper {row['paper_mean']:g} "
               f"({row['mean'] - row['paper_mean']:+.4f})" for row in scored if not row["within_tolerance"]]
        off += [f"{method_name(row['method'])} {METRIC_NAMES[row['metric']]} {'t' if row['domain'] == 'time' else 's'}: "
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
        part = experiment_rows(values, experiment)
        if not len(part):
            continue
        rows = t3_comparison(part, label_order(part, T3_LABELS))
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


def deviations(table, values) -> str:
    """Every remaining deviation from the paper, with its reason and, where the rows have it, the number."""
    ok = table[table["error"] == ""]
    items = []
    dtan = ok[ok["method"].astype(str).str.startswith("dtan")] if "method" in ok else ok.iloc[0:0]
    moved = []
    if "warp_deviation" in dtan and len(dtan):
        for method, part in dtan.groupby("method", sort=True):
            moved.append(f"{method_name(method)} ({', '.join(sorted(set(part['label'])))}) at most "
                         f"{part['warp_deviation'].max():.2g}")
    items.append(
        "**DTAN** as the authors' script ran it (loss MSE between the warped and the input curves, no prior, the "
        "library's default tessellation of 6 cells): that loss is minimal at the identity warp, so the warps stay "
        "there and the paper's 'DTAN' (T2) and 'SS/DTAN' (T3) are the mean of the (Bernstein-smoothed) curves. That "
        "is what the paper measured, so the paper's columns use it; DTAN with its own objective (within-class "
        "variance plus the smoothness prior) is a separate, labelled column."
        + (f" Largest distance of a warp from the identity on [0, 1]: {'; '.join(moved)}." if moved else ""))
    t1 = experiment_rows(values, "t1")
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
            f"with random timing laws and {setting(f1b, 'dataset.noise')} (data unit) of sensor noise per sample, so "
            f"that they differ in space as well as in time; {f1b['group'].nunique()} seeds, D = "
            f"{setting(f1b, 'n_demos')}.")
    f6b = experiment_rows(values, "f6b")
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
    t3 = experiment_rows(values, "t3")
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
    compiled = setting(rows, "fastdtw_compiled", "?")
    fastdtw = {"1": "FastDTW compiled", "0": "FastDTW's pure-Python path (its C extension did not build here)"}
    ratios = {name: rows[f"ratio_{name}"].mean() for name in ("cdtw", "fastdtw", "ss_0.001", "ss_python_0.001")
              if f"ratio_{name}" in rows}
    shown = ", ".join(f"{name} {value:.3g}" for name, value in ratios.items())
    return (f"banded cDTW and full DTW in dtaidistance's C, {fastdtw.get(compiled, 'FastDTW ?')}, SS compiled and as "
            f"a Python transcription of Algorithm 1 (ratios to DTW here: {shown}; the paper's: cdtw 0.342, fastdtw "
            "0.0033, ss_0.001 0.0125).")


def write_comparisons(values, out: Path, t2_groups: set | None = None) -> list[Path]:
    """docs/t2_paper_comparison.csv (with each cell's shape count) and docs/t3_paper_comparison.csv (both readings,
    named in its ``reading`` column), from the values of the runs."""
    import pandas as pd

    written = []
    t2, t3 = experiment_rows(values, "t2"), experiment_rows(values, "t3")
    if len(t2):
        rows = t2_comparison(t2, method_order(t2, T2_METHODS), groups=t2_groups)
        written.append(out / "t2_paper_comparison.csv")
        pd.DataFrame(rows)[T2_COLUMNS].to_csv(written[-1], index=False)
    if len(t3):
        rows = t3_comparison(t3, label_order(t3, T3_LABELS))
        written.append(out / "t3_paper_comparison.csv")
        pd.DataFrame(rows, columns=T3_COLUMNS).to_csv(written[-1], index=False)
    return written
