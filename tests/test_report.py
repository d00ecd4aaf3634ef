"""The report: tables beside the paper's numbers, the T2 / T3 verdicts, failed groups shown, figures saved."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pandas as pd
import pytest

from lfd.align import Euclidean
from lfd.demos import DemoSet
from lfd.pipeline import Pipeline, SpatialResample
from lfd.report import read_runs, write_report
from lfd import figures
from lfd.report.tables import PAPER_T2, T2_BETTER


def _t2_rows(losing: tuple[str, str] | None) -> pd.DataFrame:
    """Rows where arc length wins every cell by 10 %, except the ``losing`` (method, metric) cell."""
    rows = []
    for method, group in itertools.product(PAPER_T2["rho"], ["A", "B"]):
        for domain in ("time", "arc_length"):
            row = {"experiment": "t2", "method": method, "domain": domain, "group": group, "error": "",
                   "label": f"{'SS' if domain == 'arc_length' else 'TIME'}/{method.upper()}", "run": "."}
            for metric, better in T2_BETTER.items():
                win = domain == "arc_length" and (method, metric) != losing
                row[metric] = 1.0 * (1.1 if win == (better > 0) else 1.0)
            rows.append(row)
    return pd.DataFrame(rows)


def _paper_t2_rows(shapes: list[str], demos: int = 3) -> pd.DataFrame:
    """T2 rows whose per-demo values all sit on the paper's means, except Multi_Models_1, far from them."""
    rows = []
    for method, group in itertools.product(PAPER_T2["rho"], shapes):
        for index, domain in enumerate(("time", "arc_length")):
            row = {"experiment": "t2", "method": method, "domain": domain, "group": group, "error": "",
                   "label": f"{'SS' if domain == 'arc_length' else 'TIME'}/{method.upper()}", "run": "."}
            per_demo = {}
            for metric in PAPER_T2:
                value = PAPER_T2[metric][method][index][0] * (0.5 if group == "Multi_Models_1" else 1.0)
                per_demo[metric] = [value] * demos
                row[metric] = value
            row["per_demo"] = json.dumps(per_demo)
            rows.append(row)
    return pd.DataFrame(rows)


def test_report_opens_with_the_fidelity_summary_and_names_the_losing_cell(tmp_path):
    _t2_rows(("softdtw", "l2")).to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    assert text.index("## Fidelity to the paper") < text.index("## T2")
    assert "T2: arc length better than time in all 24 cells | **mixed**" in text
    assert "23 of 24 cells (2 shapes); not in softdtw/l2" in text
    assert "paper 92.657 ± 48.4249" in text  # the paper's own number beside ours
    assert (tmp_path / "figures" / "t2_boxes.png").exists()
    assert "## Deviations from the paper" in text


def test_t2_paper_reading_is_the_single_pattern_shapes_with_the_std_over_demos(tmp_path):
    rows = _paper_t2_rows(["Angle", "CShape", "Multi_Models_1"])
    # one shape's demos spread around the paper's mean: the std is over (shape, demo) values (numpy's, below)
    spread = {"rho": [-0.001, 0.0, 0.001]}
    for index in rows.index[(rows["group"] == "Angle") & (rows["method"] == "gmr") & (rows["domain"] == "time")]:
        per_demo = json.loads(rows.at[index, "per_demo"])
        per_demo["rho"] = [value + offset for value, offset in zip(per_demo["rho"], spread["rho"], strict=True)]
        rows.at[index, "per_demo"] = json.dumps(per_demo)
    rows.to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    # Multi_Models_1 (values at half the paper's) is out of the paper's table: every cell there is within tolerance
    assert "36 of 36 rho/H/snCSD cells within tolerance" in text
    expected = np.std([0.993, 0.994, 0.995, 0.994, 0.994, 0.994])
    assert f"0.994 ± {expected:.4f} (paper 0.994 ± 0.0058)" in text
    assert "### T2 over all 3 shapes" in text
    table = pd.read_csv(tmp_path / "t2_paper_comparison.csv", keep_default_na=False, dtype=str)
    assert list(table.columns) == ["method", "domain", "metric", "mean", "std", "paper_mean", "paper_std",
                                   "within_tolerance", "shapes", "expected_shapes"]
    assert len(table) == 6 * 2 * 4
    assert set(table["shapes"]) == {"2"} and set(table["expected_shapes"]) == {"2"}
    assert set(table.loc[table["metric"] == "l2", "within_tolerance"]) == {"n/a"}
    assert set(table.loc[table["metric"] != "l2", "within_tolerance"]) == {"True"}


def test_a_t2_cut_short_shows_n_a_for_every_short_cell_and_gives_no_verdict(tmp_path):
    """Issue 26: DBA's time job holds 1 of 3 shapes, DTAN's arc-length job 2: those cells are n/a, no verdict."""
    rows = _paper_t2_rows(["Angle", "CShape", "GShape"])
    cut = ((rows["method"] == "dba") & (rows["domain"] == "time") & (rows["group"] != "Angle")) | (
        (rows["method"] == "dtan") & (rows["domain"] == "arc_length") & (rows["group"] == "GShape"))
    rows[~cut].to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    assert "T2: arc length better than time in all 24 cells | **not testable here**" in text
    assert "arc length better in" not in text
    assert "**T2 (paper reading, 3 single-pattern shapes expected): 30 of 36 rho/H/snCSD cells" in text
    assert "6 cell(s) n/a, short of their shapes" in text
    assert text.count("n/a (1 of 3 shapes)") == 4 + 3 and text.count("n/a (2 of 3 shapes)") == 4 + 3  # table, list
    table_text = text.split("| metric | domain |")[1].split("\n\n")[0]
    assert "✗" not in table_text and "paper 0.994 ± 0.0066" not in table_text  # no DBA rho t cell, no mark
    table = pd.read_csv(tmp_path / "t2_paper_comparison.csv", keep_default_na=False, dtype=str)
    dba_time = table[(table["method"] == "dba") & (table["domain"] == "time")]
    assert set(dba_time["shapes"]) == {"1"} and set(dba_time["within_tolerance"]) == {"n/a"}
    assert set(table["expected_shapes"]) == {"3"}


def test_report_names_each_cell_off_the_paper_with_its_number(tmp_path):
    rows = _paper_t2_rows(["Angle"])
    off = (rows["method"] == "dba") & (rows["domain"] == "arc_length")
    rows.loc[off, "per_demo"] = rows.loc[off, "per_demo"].map(
        lambda raw: json.dumps({**json.loads(raw), "entropy": [1.25, 1.25, 1.25]}))
    rows.to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    assert "35 of 36 rho/H/snCSD cells within tolerance" in text
    assert "DBA H s: 1.2500 vs paper 1.222 (+0.0280)" in text


def test_report_of_a_real_run_lists_its_failed_group(tmp_path):
    rng = np.random.default_rng(1)
    arcs = [np.column_stack([np.cos(a), np.sin(a)]) for a in (np.linspace(0, 1.5, 200) ** rng.uniform(0.5, 2) for _ in range(3))]
    groups = [DemoSet.from_arrays(arcs, name="arc"), DemoSet.from_arrays([np.zeros((30, 2))] * 2, name="still")]
    Pipeline(load=lambda: groups, resample=SpatialResample(0.02), align=Euclidean(), progress=False).run(tmp_path / "run")
    text = write_report(tmp_path, out=tmp_path / "report").read_text()
    assert "## Failed groups" in text and "| still |" in text.replace("|  |", "|")
    assert "SS/EUCLIDEAN" in text
    assert any((tmp_path / "report" / "figures").glob("*barycenters.png"))
    assert len(read_runs(tmp_path)) == 2


def test_read_runs_says_when_a_folder_holds_no_run(tmp_path):
    with pytest.raises(FileNotFoundError, match="no metrics.csv"):
        read_runs(tmp_path)


def test_delta_curve_marks_the_progression_and_the_choice():
    from lfd.sampling import optimal_delta

    u = np.linspace(0, 1, 500)
    x = np.column_stack([u, 0.2 * np.sin(6 * u)])
    found = optimal_delta(u, x, max_hausdorff=0.01, tolerance=1e-4, delta_start=0.001)
    figure = figures.delta_curve(found.history, 0.01, found.delta)
    axis = figure.axes[0]
    assert axis.get_xscale() == "log"
    assert len(axis.lines) >= 3
