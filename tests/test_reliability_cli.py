"""Reliability from the command line, as a user meets it: bad values, kills, resumes, and launchers beyond joblib.

Small and real: LASA from its wheel, spatial sampling and the Euclidean aligner (a few seconds per job); every run
is a real ``lfd`` process, every interrupt a real signal. The oracle of a resumed run is an uninterrupted one.
"""

from __future__ import annotations

import os
import re
import shlex
import signal
import subprocess
import sys
import time

import pandas as pd
import psutil
import pytest

from lfd.report import write_report
from lfd.report.runs import completeness

LFD = [sys.executable, "-c", "from lfd.cli import main; main()"]
#: the settings of the runs whose figures no test here looks at: without the overlay figure (matplotlib's import and
#: a render, about 0.6 s of CPU a process); the figure's own tests are in test_pipeline.py and test_pipeline_sweep.py
FAST = ["align=euclidean", "runner.progress=false", "runner.figures=false"]
#: the kill-and-resume runs: 8 of LASA's 30 shapes (a run's cost is mostly its start; each group adds ~0.1 s of CPU),
#: enough groups that a signal sent after the first ones lands before the last
SHAPES = "dataset.shapes=[Angle,BendedLine,CShape,GShape,JShape,Khamesh,Leaf_1,Sshape]"
N_SHAPES = 8


def _lfd(*arguments, cwd, timeout=300):
    return subprocess.run([*LFD, *arguments], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def _start(*arguments, cwd):
    return subprocess.Popen([*LFD, *arguments], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(condition, timeout=240.0):
    start = time.monotonic()
    while not condition():
        if time.monotonic() - start > timeout:
            raise AssertionError("timed out waiting for the run to get going")
        time.sleep(0.02)


def _resume_command(stderr: str) -> list[str]:
    """The command the interrupt line tells the user to run, as this interpreter runs it."""
    line = next(line for line in stderr.splitlines() if line.startswith("lfd: interrupted:"))
    words = shlex.split(line.split("resume with: ", 1)[1])
    assert words[0] == "lfd" and words[-1] == "resume=true"
    return words[1:]


def _alive(pids: list[int]) -> list[int]:
    alive = []
    for pid in pids:
        try:
            if psutil.Process(pid).status() != psutil.STATUS_ZOMBIE:
                alive.append(pid)
        except psutil.NoSuchProcess:
            pass
    return alive


def test_a_bad_value_is_refused_in_one_line_and_its_folder_takes_the_corrected_run(tmp_path):
    run = tmp_path / "run"
    done = _lfd("resample.delta=-1", "dataset.shapes=[Angle]", *FAST, f"hydra.run.dir={run}", cwd=tmp_path)
    lines = (done.stdout + done.stderr).strip().splitlines()
    assert done.returncode == 2 and len(lines) <= 3, lines
    assert "resample.delta=-1" in done.stderr and "Traceback" not in done.stderr
    assert not (run / "metrics.csv").exists()
    again = _lfd("dataset.shapes=[Angle]", *FAST, f"hydra.run.dir={run}", cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-2000:]
    assert len(pd.read_csv(run / "metrics.csv")) == 1
    before = (run / "metrics.csv").read_bytes()
    third = _lfd("dataset.shapes=[Angle]", *FAST, f"hydra.run.dir={run}", cwd=tmp_path)
    assert third.returncode == 2 and "already holds a run" in third.stderr and "resume=true" in third.stderr
    assert (run / "metrics.csv").read_bytes() == before


def test_empty_input_is_an_input_error_and_lfd_debug_shows_its_traceback(tmp_path):
    empty = tmp_path / "autolab"
    empty.mkdir()
    arguments = ["dataset=autolab", f"dataset.root={empty}", *FAST, f"hydra.run.dir={tmp_path / 'run'}"]
    done = subprocess.run([*LFD, *arguments], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "LFD_DEBUG": "1"})
    assert done.returncode == 2 and "Traceback" in done.stderr, done.stderr[-2000:]
    assert f"lfd: AutoLab: no Panda_CoManipulation_Data folder at {empty}" in done.stderr
    assert "dataset.root=" in done.stderr and not (tmp_path / "run" / "metrics.csv").exists()


def test_a_run_whose_every_group_failed_exits_1_with_its_errors_in_the_table(tmp_path):
    # a 50 m step on the shipped AutoLab symbol 17 (a path of about 1 m) leaves too few samples to align
    done = _lfd("dataset=autolab", "resample.delta=50", *FAST, f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    assert done.returncode == 1, done.stderr[-2000:]
    assert "1 group(s), 1 failed" in done.stdout and "Traceback" not in done.stderr
    table = pd.read_csv(tmp_path / "run" / "metrics.csv", keep_default_na=False)
    assert list(table["group"].astype(str)) == ["17"] and table["error"].iloc[0].startswith("DemoError")


def test_a_single_run_killed_after_some_groups_keeps_them_and_resume_gives_the_uninterrupted_numbers(tmp_path):
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    run = _start("align=euclidean", SHAPES, f"hydra.run.dir={cut}", cwd=tmp_path)  # with its progress bar
    _wait_for(lambda: len(list((cut / "groups").glob("*.json"))) >= 2 or run.poll() is not None)
    run.send_signal(signal.SIGTERM)
    _, stderr = run.communicate(timeout=60)
    assert run.returncode == 128 + signal.SIGTERM, stderr[-2000:]
    assert re.search(r"^lfd: interrupted: ", stderr, re.M), "the line starts a line, not after the bar"
    kept = pd.read_csv(cut / "metrics.csv")
    assert 2 <= len(kept) < N_SHAPES, "the run must be cut after some groups, before the last"
    assert f"interrupted: {len(kept)} of {N_SHAPES} groups complete" in stderr
    resumed = subprocess.run([*LFD, *_resume_command(stderr)], cwd=tmp_path, capture_output=True, text=True,
                             timeout=300)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    complete = _lfd(*FAST, SHAPES, f"hydra.run.dir={whole}", cwd=tmp_path)
    assert complete.returncode == 0, complete.stderr[-2000:]
    assert (cut / "metrics.csv").read_bytes() == (whole / "metrics.csv").read_bytes()
    assert completeness(cut).complete


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_a_signal_to_a_sweep_stops_every_worker_and_leaves_a_resumable_folder(tmp_path, signum):
    sweep = tmp_path / "sweep"
    arguments = ["-m", *FAST, SHAPES, "resample.delta=0.02,0.03", "hydra.launcher.n_jobs=2",
                 f"hydra.sweep.dir={sweep}"]
    run = _start(*arguments, cwd=tmp_path)
    _wait_for(lambda: any(sweep.glob("*/groups/*.json")) or run.poll() is not None)
    workers = [child.pid for child in psutil.Process(run.pid).children(recursive=True)]
    assert workers, "the sweep runs in worker processes"
    run.send_signal(signum)
    sent = time.monotonic()
    _, stderr = run.communicate(timeout=60)
    assert run.returncode == 128 + signum, stderr[-2000:]
    while _alive(workers) and time.monotonic() - sent < 5.0:
        time.sleep(0.1)
    assert not _alive(workers), f"workers alive 5 s after the signal: {_alive(workers)}"
    assert "interrupted: 0 of 2 jobs complete; resume with: lfd -m" in stderr or "of 2 jobs complete" in stderr
    status = completeness(sweep)
    assert not status.complete and len(status.runs) == 2
    if signum == signal.SIGINT:
        return
    # the report of the partial sweep lists what is missing, shows what finished
    text = write_report(sweep, out=tmp_path / "report").read_text()
    assert "**Incomplete:" in text and "missing groups" in text and "SS/EUCLIDEAN" in text
    resumed = subprocess.run([*LFD, *_resume_command(stderr)], cwd=tmp_path, capture_output=True, text=True,
                             timeout=600)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    status = completeness(sweep)
    assert status.complete and [len(run.done) for run in status.runs] == [N_SHAPES, N_SHAPES]
    # a single run is refused in a sweep folder (here: in one of its jobs)
    refused = _lfd(*FAST, f"hydra.run.dir={sweep / '0'}", cwd=tmp_path)
    assert refused.returncode == 2 and "sweep folder" in refused.stderr


def test_a_two_job_sweep_runs_on_the_submitit_local_launcher(tmp_path):
    sweep = tmp_path / "sweep"
    # one submitit folder for every job: submitit's local controller opens its log in .submitit/<its pid>/, which its
    # parent creates only after the start, a race the parent can lose on a loaded machine
    done = _lfd("-m", "hydra/launcher=submitit_local", "hydra.launcher.submitit_folder=${hydra.sweep.dir}/.submitit",
                "dataset.shapes=[Angle,Sshape]", *FAST,
                "resample.delta=0.02,0.03", f"hydra.sweep.dir={sweep}", cwd=tmp_path, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    status = completeness(sweep)
    assert status.complete and len(status.runs) == 2
    deltas = sorted(pd.read_csv(sweep / job / "metrics.csv")["resample.delta"].iloc[0] for job in ("0", "1"))
    assert deltas == [0.02, 0.03]


def test_export_errors_are_one_line_without_traceback(tmp_path):
    target = tmp_path / "mine"
    target.mkdir()
    (target / "keep.txt").write_text("keep")
    done = subprocess.run([sys.executable, "-c", "from lfd.cli import export_main; export_main()", "lasa", str(target),
                           "--shapes", "Angle"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 2 and "Traceback" not in done.stderr and "lfd-export:" in done.stderr, done.stderr
    assert (target / "keep.txt").read_text() == "keep"
