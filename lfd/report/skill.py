"""The skill-accuracy table: rows of ``benchmarks/bench_skill_accuracy.py`` -> Markdown, with its verdicts.

Every number and verdict here is computed from the rows (one per case and method: family, path, seed, noise,
n_demos, pause_fraction, method, truth_hausdorff, truth_dtw, start_error, goal_error, seconds). The ``noise floor``
row (:data:`FLOOR`) is the true path plus the demos' noise averaged over the demos; it is no method.

- :func:`family_table`: per family and method, the mean of each metric over all cases, and the spread of the truth
  d_H over seeds (std of the per-seed means);
- :func:`choose_default`: the method whose worst ratio to the family's best mean truth d_H is smallest, over the
  families (the most accurate method that holds across them);
- :func:`verdicts`: per family, the default against the best method (at most :data:`BEST_FACTOR` times) and against
  the noise floor (at most :data:`FLOOR_FACTOR` times), and whether any method comes that near the floor.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["BEST_FACTOR", "FLOOR", "FLOOR_FACTOR", "choose_default", "condition_table", "family_table", "render",
           "verdicts"]

FLOOR = "noise floor"
METRICS = ("truth_hausdorff", "truth_dtw", "start_error", "goal_error")
FACTORS = ("noise", "n_demos", "pause_fraction")
BEST_FACTOR = 1.2
FLOOR_FACTOR = 2.0


def family_table(rows: pd.DataFrame) -> pd.DataFrame:
    """Per (family, method): mean of each metric over the cases, ``truth_hausdorff_std`` over seeds, ``cases``."""
    means = rows.groupby(["family", "method"], sort=False)[list(METRICS)].mean()
    per_seed = rows.groupby(["family", "method", "seed"], sort=False)["truth_hausdorff"].mean()
    means["truth_hausdorff_std"] = per_seed.groupby(level=[0, 1], sort=False).std(ddof=0)
    means["cases"] = rows.groupby(["family", "method"], sort=False).size()
    means["seconds"] = rows.groupby(["family", "method"], sort=False)["seconds"].mean()
    return means.reset_index()


def _ratios(table: pd.DataFrame) -> pd.DataFrame:
    """Each method's mean truth d_H over the family's best method's (the floor left out), one column per family."""
    methods = table[table["method"] != FLOOR].pivot(index="method", columns="family", values="truth_hausdorff")
    return methods / methods.min(axis=0)


def choose_default(table: pd.DataFrame) -> str:
    """The method of least worst-family ratio to the best (ties: least mean ratio), from :func:`family_table`."""
    ratios = _ratios(table)
    order = pd.DataFrame({"worst": ratios.max(axis=1), "mean": ratios.mean(axis=1)}).sort_values(["worst", "mean"])
    return str(order.index[0])


def verdicts(table: pd.DataFrame, default: str) -> pd.DataFrame:
    """Per family: the best method, the default's ratios to it and to the floor, and the verdicts (booleans)."""
    out = []
    for family, part in table.groupby("family", sort=False):
        values = part.set_index("method")["truth_hausdorff"]
        floor = float(values[FLOOR])
        methods = values.drop(FLOOR)
        best = str(methods.idxmin())
        out.append({
            "family": family, "best": best, "best_d_H": float(methods[best]), "default_d_H": float(methods[default]),
            "floor_d_H": floor, "default_to_best": float(methods[default] / methods[best]),
            "default_to_floor": float(methods[default] / floor) if floor > 0 else np.inf,
            "best_to_floor": float(methods[best] / floor) if floor > 0 else np.inf,
        })
    frame = pd.DataFrame(out)
    frame["within_best"] = frame["default_to_best"] <= BEST_FACTOR
    frame["within_floor"] = frame["default_to_floor"] <= FLOOR_FACTOR
    frame["any_near_floor"] = frame["best_to_floor"] <= FLOOR_FACTOR
    return frame


def condition_table(rows: pd.DataFrame, default: str) -> pd.DataFrame:
    """Per family and condition (noise, D, pauses): mean truth d_H of the floor, the best method and the default."""
    out = []
    for keys, part in rows.groupby(["family", *FACTORS], sort=False):
        values = part.groupby("method", sort=False)["truth_hausdorff"].mean()
        methods = values.drop(FLOOR)
        best = str(methods.idxmin())
        out.append({**dict(zip(["family", *FACTORS], keys, strict=True)), "floor": float(values[FLOOR]),
                    "best": best, "best_d_H": float(methods[best]), "default_d_H": float(methods[default])})
    return pd.DataFrame(out)


def _mm(value: float) -> str:
    return f"{1e3 * value:.2f}"


def _yes(flag: bool) -> str:
    return "yes" if flag else "**no**"


def render(rows: pd.DataFrame, command: str = "", wall_seconds: float | None = None) -> str:
    """The Markdown page: the default and why, the verdicts, the per-family tables, the per-condition table."""
    table = family_table(rows)
    default = choose_default(table)
    checks = verdicts(table, default)
    ratios = _ratios(table)
    seeds = rows["seed"].nunique()
    lines = [
        "# Skill accuracy: every method against the true path",
        "",
        f"Made by `lfd.report.skill` from the rows of `{command or 'benchmarks/bench_skill_accuracy.py'}` "
        f"(docs/skill_accuracy.csv: {len(rows)} rows, {rows.groupby(['family', 'path', 'seed', *FACTORS]).ngroups} "
        f"cases, {seeds} seeds" + (f", {wall_seconds:.0f} s wall" if wall_seconds is not None else "") + "). "
        "Errors in mm; mean over the family's cases (paths x conditions x seeds), +- the std over seeds of the "
        "per-seed means. The benchmark's docstring defines the families, the conditions and the metrics.",
        "",
        "## The default",
        "",
        f"**{default}**: its worst ratio to the best method of a family is {ratios.loc[default].max():.2f} "
        f"(mean {ratios.loc[default].mean():.2f}), the least of all methods. Worst ratios: "
        + ", ".join(f"{method} {value:.2f}" for method, value in ratios.max(axis=1).sort_values().items()) + ".",
        "",
        "| family | best method | best d_H | default d_H | default / best | noise floor | default / floor | "
        f"default <= {BEST_FACTOR}x best | default <= {FLOOR_FACTOR:g}x floor | "
        f"any method <= {FLOOR_FACTOR:g}x floor |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in checks.itertuples():
        lines.append(f"| {row.family} | {row.best} | {_mm(row.best_d_H)} | {_mm(row.default_d_H)} | "
                     f"{row.default_to_best:.2f} | {_mm(row.floor_d_H)} | {row.default_to_floor:.1f} | "
                     f"{_yes(row.within_best)} | {_yes(row.within_floor)} | {_yes(row.any_near_floor)} |")
    lines += ["", f"Default within {BEST_FACTOR}x of the best on {int(checks['within_best'].sum())} of "
              f"{len(checks)} families, within {FLOOR_FACTOR:g}x of the noise floor on "
              f"{int(checks['within_floor'].sum())}; some method within {FLOOR_FACTOR:g}x of the floor on "
              f"{int(checks['any_near_floor'].sum())}.", ""]
    for family, part in table.groupby("family", sort=False):
        lines += [f"## {family}", "",
                  "| method | truth d_H | truth d_DTW | start error | goal error | s per set (CPU) |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for row in part.sort_values("truth_hausdorff").itertuples():
            name = f"**{row.method}**" if row.method == default else row.method
            lines.append(f"| {name} | {_mm(row.truth_hausdorff)} +- {_mm(row.truth_hausdorff_std)} | "
                         f"{_mm(row.truth_dtw)} | {_mm(row.start_error)} | {_mm(row.goal_error)} | {row.seconds:.3f} |")
        lines.append("")
    lines += ["## By condition", "", "Mean truth d_H (mm) per family and condition (one factor varied at a time).", "",
              "| family | noise (mm) | D | pauses | noise floor | best method | best | default |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for row in condition_table(rows, default).itertuples():
        lines.append(f"| {row.family} | {1e3 * row.noise:g} | {row.n_demos} | {row.pause_fraction:g} | "
                     f"{_mm(row.floor)} | {row.best} | {_mm(row.best_d_H)} | {_mm(row.default_d_H)} |")
    return "\n".join(lines) + "\n"
