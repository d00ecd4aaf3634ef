"""The report: tables beside the paper's numbers, the T2 / T3 verdicts, failed groups shown, figures saved."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from lfd.align import Euclidean
from lfd.demos import DemoSet
from lfd.pipeline import Pipeline, SpatialResample
from lfd.report import read_runs, write_report
from lfd.report import figures
from lfd.report.tables import PAPER_T2, T2_BETTER, t2_cells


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


def test_t2_cells_find_the_cell_where_time_wins():
    assert all(cell["arc_better"] for cell in t2_cells(_t2_rows(None)))
    cells = t2_cells(_t2_rows(("dba", "entropy")))
    assert [(c["method"], c["metric"]) for c in cells if not c["arc_better"]] == [("dba", "entropy")]
    assert len(cells) == 24


def test_t2_compares_only_shapes_that_ran_in_both_domains():
    rows = _t2_rows(None)
    # shape B of DTAN failed on arc length; its time row (much worse l2 than A's) must not count
    failed = (rows["method"] == "dtan") & (rows["group"] == "B") & (rows["domain"] == "arc_length")
    rows.loc[failed, "error"] = "DemoError: too short"
    rows.loc[(rows["method"] == "dtan") & (rows["group"] == "B") & (rows["domain"] == "time"), "l2"] = 100.0
    cell = next(c for c in t2_cells(rows) if (c["method"], c["metric"]) == ("dtan", "l2"))
    assert cell["groups"] == 1 and cell["arc_better"]
    assert cell["time"] == pytest.approx(1.1) and cell["arc_length"] == pytest.approx(1.0)


def test_report_says_which_t2_cells_do_not_hold(tmp_path):
    _t2_rows(("softdtw", "l2")).to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    assert "23 of 24 cells" in text and "sDTW/l2" in text
    assert "paper 92.657 ± 48.4249" in text  # the paper's own number beside ours
    assert (tmp_path / "figures" / "t2_boxes.png").exists()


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
