"""Resumes that refuse and reports that say when they are partial, on real folders (issue 26).

A refused resume exits 2 and leaves every byte of the folder as it was; a group file changed or deleted after the
run is named by ``lfd-report`` and run again by a resume; a folder in use by another ``lfd`` is refused. The oracle
of a resumed folder is its own bytes before the damage.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd
import pytest
from test_reliability_cli import FAST, _lfd

from lfd.align import Euclidean
from lfd.cli import report_main
from lfd.datasets import load_lasa
from lfd.lock import Locked, acquire, release
from lfd.pipeline import Pipeline, SpatialResample
from lfd.report import read_runs

SHAPES = ["Angle", "CShape", "Sshape"]
SWEEP = ["-m", "dataset.shapes=[Angle]", *FAST]


def _files(folder: Path) -> dict[str, bytes]:
    return {str(file.relative_to(folder)): file.read_bytes() for file in sorted(folder.rglob("*")) if file.is_file()}


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sweep") / "s"
    done = _lfd(*SWEEP, "resample.delta=0.02,0.03", f"hydra.sweep.dir={folder}", cwd=folder.parent)
    assert done.returncode == 0, done.stderr[-2000:]
    return folder


@pytest.mark.parametrize("change", [
    ["resample.delta=0.03,0.02"],  # the same jobs in another order: job 0 would be job 1
    ["resample.delta=0.02,0.03,0.04"],  # a superset
    ["resample.delta=0.02"],  # a subset
    ["resample.delta=0.02,0.03", "resample.tolerance=0.001"],  # an added key
], ids=["reordered", "superset", "subset", "added-key"])
def test_a_resume_of_other_jobs_exits_2_in_one_line_and_changes_no_byte(sweep, change):
    before = _files(sweep)
    done = _lfd(*SWEEP, *change, f"hydra.sweep.dir={sweep}", "resume=true", cwd=sweep.parent)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr[-2000:]
    assert lines[0].startswith(f"lfd: {sweep} holds a sweep of 2 jobs of other overrides") and "job " in lines[0]
    assert _files(sweep) == before


def test_lfd_report_of_the_refused_sweeps_folder_is_complete_and_exits_0(sweep, tmp_path, capsys):
    with pytest.raises(SystemExit) as exited:
        report_main([str(sweep), "--out", str(tmp_path)])
    assert exited.value.code == 0, capsys.readouterr().err
    assert "All 2 run(s) complete" in (tmp_path / "report.md").read_text()


def test_lfd_report_of_a_sweep_missing_a_job_exits_1_and_says_so(sweep, tmp_path, capsys):
    import shutil

    partial = tmp_path / "s"
    shutil.copytree(sweep, partial)
    shutil.rmtree(partial / "1")
    with pytest.raises(SystemExit) as exited:
        report_main([str(partial), "--out", str(tmp_path / "report")])
    err = capsys.readouterr().err
    assert exited.value.code == 1 and "partial report: not every run is complete (1 missing)" in err, err


def test_a_resume_with_other_runner_values_keeps_the_metrics_bytes(tmp_path):
    run = tmp_path / "run"
    first = _lfd("dataset.shapes=[Angle,CShape]", *FAST, f"hydra.run.dir={run}", cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-2000:]
    before = (run / "metrics.csv").read_bytes()
    (run / "groups" / "CShape.json").unlink()  # one group to run again, under other runner values
    again = _lfd("dataset.shapes=[Angle,CShape]", *FAST, "runner.threads=1", f"hydra.run.dir={run}", "resume=true",
                 cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-2000:]
    assert (run / "metrics.csv").read_bytes() == before  # one overrides text: runner.* is how, not what
    assert set(pd.read_csv(run / "metrics.csv")["overrides"]) == {"dataset.shapes=[Angle,CShape] align=euclidean"}


def test_a_folder_in_use_by_a_live_process_is_refused_and_a_dead_ones_lock_is_taken_over(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    lock = run / ".lfd-lock"
    acquire(lock, "held by the test (PID {pid})")  # this process: alive, with its start time
    try:
        done = _lfd("dataset.shapes=[Angle]", *FAST, f"hydra.run.dir={run}", "resume=true", cwd=tmp_path)
        assert done.returncode == 2, done.stderr[-2000:]
        assert done.stderr.strip() == (f"lfd: another lfd (PID {os.getpid()}) is running in {run}; wait until it "
                                       f"ends (its lock is {lock})")
        assert sorted(path.name for path in run.iterdir()) == [".lfd-lock"]
    finally:
        release(lock)
    assert not lock.exists()
    # a live PID whose process started at another time (the PID was reused): stale, taken over
    lock.write_text(f"{os.getppid()} 1.0\n")
    acquire(lock, "refused: {pid}")
    assert lock.read_text().split()[0] == str(os.getpid())
    with pytest.raises(Locked, match=f"refused: {os.getpid()}"):  # and now it is live: a second taker is refused
        acquire(lock, "refused: {pid}")
    release(lock)


# ------------------------------------------------------------------------------- group files, reports, in process


@pytest.fixture(scope="module")
def lasa_groups():
    return load_lasa(SHAPES)


def _run(groups, folder, **kwargs):
    return Pipeline(load=lambda: groups, resample=SpatialResample(0.02), align=Euclidean(), progress=False).run(
        folder, **kwargs)


@pytest.fixture(scope="module")
def reference(tmp_path_factory, lasa_groups):
    folder = tmp_path_factory.mktemp("reference") / "run"
    _run(lasa_groups, folder)
    return folder


def _copy(reference: Path, folder: Path) -> Path:
    import shutil

    shutil.copytree(reference, folder)
    return folder


def _edit_row(file: Path) -> None:
    record = json.loads(file.read_text())
    record["row"]["points_mean"] = 0.123  # a value of the row (the issue edited rho)
    file.write_text(json.dumps(record, indent=1) + "\n")


@pytest.mark.parametrize("damage", ["edited", "deleted"])
def test_a_changed_or_deleted_group_file_is_named_by_the_report_and_run_again_by_a_resume(tmp_path, reference,
                                                                                           lasa_groups, damage):
    folder = _copy(reference, tmp_path / "run")
    file = folder / "groups" / ("CShape.json" if damage == "edited" else "CShape.npz")
    _edit_row(file) if damage == "edited" else file.unlink()
    problems = read_runs(folder).attrs["completeness"].problems
    assert len(problems) == 1 and problems[0].startswith(f"groups/{file.name}: "), problems
    results = _run(lasa_groups, folder, resume=True)
    assert [result.demos is None for result in results] == [True, False, True]  # only CShape ran again
    assert (folder / "metrics.csv").read_bytes() == (reference / "metrics.csv").read_bytes()
    assert json.loads((folder / "groups" / "CShape.json").read_text())["row"]["points_mean"] != 0.123
    assert read_runs(folder).attrs["completeness"].problems == ()


def test_a_resume_removes_the_temporary_files_a_kill_left(tmp_path, reference, lasa_groups):
    folder = _copy(reference, tmp_path / "run")
    (folder / "groups" / "Sshape.json").unlink()
    left = [folder / ".metrics.csv.99999.tmp", folder / "groups" / ".Sshape.npz.99999.tmp"]
    for file in left:
        file.write_bytes(b"half")
    _run(lasa_groups, folder, resume=True)
    assert not [file for file in folder.rglob("*.tmp")]


@pytest.mark.parametrize("damage", ["metrics truncated", "metrics emptied", "metrics changed", "run.json deleted",
                                    "npz deleted", "json changed"])
def test_lfd_report_exits_1_and_names_the_file_when_its_report_is_partial(tmp_path, reference, damage, capsys):
    folder = _copy(reference, tmp_path / "run")
    metrics = folder / "metrics.csv"
    named = {"metrics truncated": "metrics.csv", "metrics emptied": "metrics.csv", "metrics changed": "metrics.csv",
             "run.json deleted": "run.json", "npz deleted": "groups/Angle.npz", "json changed": "groups/Angle.json"}
    if damage == "metrics truncated":
        metrics.write_bytes(metrics.read_bytes()[:-40])
    elif damage == "metrics emptied":
        metrics.write_bytes(b"")
    elif damage == "metrics changed":  # one digit, same length
        text = metrics.read_text()
        metrics.write_text(text.replace("0.", "1.", 1))
    elif damage == "run.json deleted":
        metrics.write_bytes(metrics.read_bytes()[:-40])  # and the table cut: it must not be read as it is
        (folder / "run.json").unlink()
    elif damage == "npz deleted":
        (folder / "groups" / "Angle.npz").unlink()
    else:
        _edit_row(folder / "groups" / "Angle.json")
    with pytest.raises(SystemExit) as exited:
        report_main([str(folder), "--out", str(tmp_path / "report")])
    err = capsys.readouterr().err
    assert exited.value.code == 1, err
    assert f"lfd-report: partial report: left out {named[damage]}: " in err
    text = (tmp_path / "report" / "report.md").read_text()
    assert "All 1 run(s) complete" not in text and named[damage] in text
