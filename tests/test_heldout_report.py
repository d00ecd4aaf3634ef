"""Reports on folders that are not all complete, and the paper's claims on both sides of each of their bands.

Oracles: folders built here from real runs and records whose state the test sets (so the right answer is known
before the report reads them), and small tables whose numbers put a claim clearly inside or clearly outside what
the paper states (Fig. 7b: SS*/GMR "achieved ... lower d_H values", "leading to higher d_DTW values";
Table II: higher rho and snCSD, lower entropy ("lower entropy values indicate synchronized, regular behavior") and
lower l2 error are better).
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from lfd.align import Euclidean
from lfd.demos import Demo, DemoSet
from lfd.pipeline import Pipeline
from lfd.pipeline.runner import write_state
from lfd.report import read_runs, write_report
from lfd.report.claims import KEPT, NOT_KEPT, f7b_dtw_direction, f7b_finer, t2_cell
from lfd.report.runs import completeness, status_section


def _groups() -> list[DemoSet]:
    t = np.linspace(0.0, 1.0, 15)
    return [DemoSet((Demo(t=t, x=np.column_stack([t, np.sin(3 * t + k)]), label=f"g{k}/0"),
                     Demo(t=t, x=np.column_stack([t, np.sin(3 * t + k) + 0.01]), label=f"g{k}/1")), name=f"g{k}")
            for k in range(2)]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """A sweep folder: jobs 0 and 1 complete (real runs), job 2 refused before any work (as the CLI records it)."""
    root = tmp_path_factory.mktemp("sweep")
    groups = _groups()
    for job in ("0", "1"):
        Pipeline(load=lambda: groups, align=Euclidean(n_points=10), progress=False, tags={"job": job}).run(root / job)
    write_state(root / "2", state="refused", error="resample.delta: must be positive and finite, got -1.0",
                overrides="resample.delta=-1")
    return root


def test_a_refused_job_beside_complete_ones_is_not_reported_complete(sweep):
    status = completeness(sweep)
    states = {run.run: run.state for run in status.runs}
    assert states == {"0": "complete", "1": "complete", "2": "refused"}
    assert status.count("complete") == 2 and status.count("refused") == 1
    assert not status.complete
    text = status_section(status)
    assert "All" not in text.split("\n")[0] and "1 refused" in text
    assert "resample.delta" in text  # the refusal's reason is shown with its job
    assert not read_runs(sweep).attrs["completeness"].complete
    report = write_report(sweep, sweep / "report").read_text()
    assert "run(s) complete" not in report and "refused" in report


def test_the_same_sweep_without_the_refused_job_is_complete(sweep, tmp_path):
    import shutil

    for job in ("0", "1"):
        shutil.copytree(sweep / job, tmp_path / job)
    status = completeness(tmp_path)
    assert status.complete and status.count("complete") == 2
    assert status_section(status).startswith("All 2 run(s) complete")


@pytest.mark.parametrize(("record", "state"), [
    ({"state": "running", "groups": ["g0", "g1"], "done": ["g0"]}, "incomplete"),
    ({"state": "refused", "error": "bad key"}, "refused"),
    ({"state": "complete", "groups": ["g0"], "done": ["g0"]}, "complete"),
])
def test_every_state_of_run_json_reads_as_its_report_state(sweep, tmp_path, record, state):
    """Each recorded state beside a complete run: the folder is complete only when every run is."""
    import shutil

    shutil.copytree(sweep / "0", tmp_path / "0")
    write_state(tmp_path / "1", **record)
    status = completeness(tmp_path)
    assert {run.run: run.state for run in status.runs} == {"0": "complete", "1": state}
    assert status.complete == (state == "complete")


def test_an_unreadable_run_json_and_a_job_without_record_are_not_complete(sweep, tmp_path):
    import shutil

    shutil.copytree(sweep / "0", tmp_path / "0")
    shutil.copytree(sweep / "1", tmp_path / "1")
    text = (tmp_path / "1" / "run.json").read_text()
    (tmp_path / "1" / "run.json").write_text(text[: len(text) // 2])
    (tmp_path / "2" / ".hydra").mkdir(parents=True)
    (tmp_path / "2" / ".hydra" / "overrides.yaml").write_text("- align=dba\n")
    status = completeness(tmp_path)
    assert {run.run: run.state for run in status.runs} == {"0": "complete", "1": "incomplete", "2": "incomplete"}
    assert not status.complete and any("run.json" in problem for problem in status.problems)
    assert json.loads((tmp_path / "0" / "run.json").read_text())["state"] == "complete"  # untouched


# ---------------------------------------------------------------------------------------------------- claims


def _f7b(fixed: tuple[float, float], optimal: tuple[float, float]) -> pd.DataFrame:
    """Per-demo d_H (against the recordings) and d_DTW (against each pipeline's own samples) of SS/GMR and SS*/GMR
    on two symbols of three demos: each value the mean given times a per-demo factor shared by both pipelines."""
    rows = []
    for label, (hausdorff, dtw) in (("SS/GMR", fixed), ("SS*/GMR", optimal)):
        for group in ("17", "18"):
            for demo, scale in enumerate((0.9, 1.0, 1.1)):
                rows += [{"label": label, "group": group, "demo": demo, "metric": "hausdorff_recordings",
                          "value": hausdorff * scale},
                         {"label": label, "group": group, "demo": demo, "metric": "dtw_own", "value": dtw * scale}]
    return pd.DataFrame(rows)


@pytest.mark.parametrize(("ratio", "verdict"), [(1.3, KEPT), (2.5, KEPT), (0.8, NOT_KEPT), (0.1, NOT_KEPT),
                                                (0.01, NOT_KEPT)])
def test_f7b_d_dtw_direction_on_both_sides(ratio, verdict):
    """The paper: smaller deltas led "to higher d_DTW values": a much lower d_DTW is not that claim."""
    result = f7b_dtw_direction(_f7b(fixed=(0.010, 0.50), optimal=(0.008, 0.50 * ratio)))
    assert result.verdict == verdict, result.numbers


@pytest.mark.parametrize(("hausdorff", "verdict"), [(0.008, KEPT), (0.001, KEPT), (0.010, NOT_KEPT),
                                                    (0.012, NOT_KEPT), (0.05, NOT_KEPT)])
def test_f7b_d_h_lower_on_both_sides(hausdorff, verdict):
    result = f7b_finer(_f7b(fixed=(0.010, 0.50), optimal=(hausdorff, 0.60)))
    assert result.verdict == verdict, result.numbers


#: Table II's directions, transcribed from the paper (Sec. IV and its metric definitions).
PAPER_BETTER = {"rho": "higher", "sncsd": "higher", "entropy": "lower", "l2": "lower"}


@pytest.mark.parametrize("metric", sorted(PAPER_BETTER))
@pytest.mark.parametrize("arc_higher", [True, False])
def test_t2_cell_on_both_sides_of_each_metric(metric, arc_higher):
    low, high = [0.40, 0.42], [0.60, 0.62]
    rows = []
    for domain, values in (("time", high if not arc_higher else low), ("arc_length", high if arc_higher else low)):
        rows += [{"method": "gmr", "domain": domain, "group": group, "demo": i, "metric": metric, "value": v}
                 for group in ("Angle", "CShape") for i, v in enumerate(values)]
    better = (PAPER_BETTER[metric] == "higher") == arc_higher
    assert t2_cell(pd.DataFrame(rows), "gmr", metric).verdict == (KEPT if better else NOT_KEPT)
