"""Reliability of a run's files, in process: rows saved as groups finish, resume, checksums, deterministic tables.

The oracle of each test is an independent run (an uninterrupted one, a second identical one) or the file's own
bytes, never the code under test's idea of what the numbers should be.
"""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from lfd.align import Euclidean
from lfd.datasets import load_lasa
from lfd.pipeline import OutputExists, Pipeline, ResumeMismatch, SpatialResample
from lfd.pipeline.instantiate import ConfigError, check_parameters, instantiate
from lfd.report import read_runs, write_report
from lfd.report.runs import completeness

SHAPES = ["Angle", "CShape", "Sshape"]


@pytest.fixture(scope="module")
def lasa_groups():
    return load_lasa(SHAPES)


def _pipeline(groups, **kwargs):
    return Pipeline(load=lambda: groups, resample=SpatialResample(0.02), align=Euclidean(), progress=False, **kwargs)


class _StopAfter:
    """An aligner that lets ``n`` groups through, then stops the run as Ctrl-C would (a KeyboardInterrupt)."""

    name = "euclidean"

    def __init__(self, n: int) -> None:
        self.n, self.seen, self.aligner = n, 0, Euclidean()

    def fit(self, demos):
        if self.seen == self.n:
            raise KeyboardInterrupt
        self.seen += 1
        return self.aligner.fit(demos)


def test_two_identical_runs_write_byte_identical_metrics_and_keep_timings_apart(tmp_path, lasa_groups):
    _pipeline(lasa_groups).run(tmp_path / "a")
    _pipeline(lasa_groups).run(tmp_path / "b")
    assert (tmp_path / "a" / "metrics.csv").read_bytes() == (tmp_path / "b" / "metrics.csv").read_bytes()
    metrics = pd.read_csv(tmp_path / "a" / "metrics.csv")
    timings = pd.read_csv(tmp_path / "a" / "timings.csv")
    assert not [column for column in metrics if column.startswith("seconds_")]
    assert list(timings["group"]) == SHAPES and (timings["seconds_align"] > 0).all()
    # the report gets the timings back beside the metrics
    table = read_runs(tmp_path / "a")
    assert list(table["group"]) == SHAPES and "seconds_align" in table


def test_an_interrupted_run_keeps_its_finished_rows_and_resume_completes_it_identically(tmp_path, lasa_groups):
    _pipeline(lasa_groups).run(tmp_path / "whole")
    stopped = Pipeline(load=lambda: lasa_groups, resample=SpatialResample(0.02), align=_StopAfter(2), progress=False)
    with pytest.raises(KeyboardInterrupt):
        stopped.run(tmp_path / "cut")
    state = json.loads((tmp_path / "cut" / "run.json").read_text())
    assert state["state"] == "running" and state["done"] == SHAPES[:2] and state["groups"] == SHAPES
    kept = pd.read_csv(tmp_path / "cut" / "metrics.csv")
    assert list(kept["group"]) == SHAPES[:2]
    whole = pd.read_csv(tmp_path / "whole" / "metrics.csv")
    pd.testing.assert_frame_equal(kept, whole.iloc[:2])
    assert not completeness(tmp_path / "cut").complete
    with pytest.raises(OutputExists, match="resume=true"):
        _pipeline(lasa_groups).run(tmp_path / "cut")
    resumed = _pipeline(lasa_groups).run(tmp_path / "cut", resume=True)
    assert [result.demos is None for result in resumed] == [True, True, False]  # only the missing group ran
    assert (tmp_path / "cut" / "metrics.csv").read_bytes() == (tmp_path / "whole" / "metrics.csv").read_bytes()
    assert json.loads((tmp_path / "cut" / "run.json").read_text())["state"] == "complete"
    assert completeness(tmp_path / "cut").complete


def test_resume_refuses_another_configuration(tmp_path, lasa_groups):
    _pipeline(lasa_groups[:1]).run(tmp_path, signature="one")
    with pytest.raises(ResumeMismatch, match="another configuration"):
        _pipeline(lasa_groups[:1]).run(tmp_path, resume=True, signature="two")
    with pytest.raises(ResumeMismatch, match="groups"):
        _pipeline(lasa_groups[:2]).run(tmp_path, resume=True, signature="one")


@pytest.mark.parametrize("cut", ["mid-number", "empty", "garbled"])
def test_a_truncated_metrics_file_is_named_not_read_and_the_other_runs_are(tmp_path, lasa_groups, cut):
    _pipeline(lasa_groups[:2]).run(tmp_path / "good")
    _pipeline(lasa_groups[:2]).run(tmp_path / "bad")
    file = tmp_path / "bad" / "metrics.csv"
    text = file.read_text()
    file.write_text({"mid-number": text[: text.rindex(",") + 3], "empty": "", "garbled": '"\n,,\x00'}[cut])
    table = read_runs(tmp_path)
    assert set(table["run"]) == {"good"} and len(table) == 2
    problems = table.attrs["completeness"].problems
    assert len(problems) == 1 and problems[0].startswith("bad/metrics.csv") and "not read" in problems[0]
    report = write_report(tmp_path).read_text()
    assert "bad/metrics.csv" in report and "not read" in report and "SS/EUCLIDEAN" in report


def test_a_metrics_file_without_record_that_cannot_be_parsed_is_named(tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "metrics.csv").write_text('group,l2\n"Angle,4')
    table = read_runs(tmp_path)
    assert table.empty and table.attrs["completeness"].problems[0].startswith("run/metrics.csv: cannot be read")


def test_a_t2_cell_with_a_missing_domain_is_not_testable(tmp_path):
    from lfd.report.tables import PAPER_T2, T2_BETTER

    rows = []
    for method in PAPER_T2["rho"]:
        for domain in ("time", "arc_length"):
            if method == "dtan" and domain == "arc_length":
                continue  # the job that was interrupted
            row = {"experiment": "t2", "method": method, "domain": domain, "group": "Angle", "error": "",
                   "label": f"{'SS' if domain == 'arc_length' else 'TIME'}/{method.upper()}"}
            row.update({metric: 1.0 + 0.1 * (domain == "arc_length") * better for metric, better in T2_BETTER.items()})
            rows.append(row)
    pd.DataFrame(rows).to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    (t2_claim,) = [line for line in text.splitlines() if line.startswith("| T2: arc length better")]
    assert "**not testable here**" in t2_claim and "dtan/rho" in t2_claim
    assert "**kept**" not in t2_claim and "**not kept**" not in t2_claim


@pytest.mark.parametrize(
    ("key", "node", "message"),
    [
        ("resample", {"_target_": "lfd.pipeline.SpatialResample", "delta": -1.0}, "resample.delta=-1.0: must be > 0"),
        ("resample", {"_target_": "lfd.pipeline.SpatialResample", "delta": 0}, "resample.delta=0: must be > 0"),
        ("resample", {"_target_": "lfd.pipeline.SpatialResample", "delta": math.nan},
         "resample.delta=nan: must be a finite number"),
        ("resample", {"_target_": "lfd.pipeline.SpatialResample", "delta": math.inf},
         "resample.delta=inf: must be a finite number"),
        ("align", {"_target_": "lfd.align.GMR", "n_components": 0}, "align.n_components=0: must be an integer >= 1"),
        ("dataset", {"_target_": "lfd.pipeline.LoadLasa", "shapes": []}, "dataset.shapes=[]: empty"),
    ],
)
def test_parameters_that_fail_every_group_are_refused_naming_the_key(key, node, message):
    with pytest.raises(ConfigError) as refused:
        instantiate(node, key=key)
    assert str(refused.value).startswith(message)
    check_parameters({"delta": 0.02, "tolerance": None, "shapes": None, "n_components": 3}, "resample")
