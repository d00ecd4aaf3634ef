"""Exit codes and messages under real conditions (issue 26): bad values, typos, signals at any moment, SIGKILL,
a full disk (a real small tmpfs), and the export's signals, kills and locks.

Every ``lfd`` here is a real process; the documented codes are 0 all ok, 1 some failed, 2 nothing was run, 3 a bug,
130 / 143 interrupted. A refusal is one line (two at most for a typo) naming the key, the file or the folder.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest
from test_reliability_cli import FAST, LFD, _alive, _lfd, _start, _wait_for

from lfd.pipeline.instantiate import ConfigError, check_runner, instantiate

EXPORT = [sys.executable, "-c", "from lfd.cli import export_main; export_main()"]


@pytest.mark.parametrize("value, message", [
    ("abc", "resample.delta=abc: must be a number > 0, not str"),
    ("", "resample.delta=(empty): must be a number > 0, not str"),
    ([0.1], "resample.delta=[0.1]: must be a number > 0, not list"),
    (True, "resample.delta=True: must be a number > 0, not bool"),
])
def test_a_value_that_is_not_a_number_is_refused_by_its_key(value, message):
    with pytest.raises(ConfigError) as refused:
        instantiate({"_target_": "lfd.pipeline.SpatialResample", "delta": value}, key="resample")
    assert str(refused.value) == message


@pytest.mark.parametrize("runner, message", [
    ({"n_jobs": "abc"}, "runner.n_jobs=abc: must be an integer >= 1"),
    ({"n_jobs": 0}, "runner.n_jobs=0: must be an integer >= 1"),
    ({"n_jobs": -1}, "runner.n_jobs=-1: must be an integer >= 1"),
    ({"n_jobs": 1, "threads": 0}, "runner.threads=0: must be an integer >= 1 or null"),
    ({"n_jobs": 1, "progress": "yes"}, "runner.progress=yes: must be true or false"),
    ({"n_jobs": 1, "figures": 1}, "runner.figures=1: must be true or false"),
])
def test_runner_values_no_run_could_use_are_refused_by_their_key(runner, message):
    with pytest.raises(ConfigError) as refused:
        check_runner(runner)
    assert str(refused.value) == message


@pytest.mark.parametrize("arguments, expected", [
    (["runner.threads=0", "dataset.shapes=[Angle]"], "lfd: runner.threads=0: must be an integer >= 1 or null"),
    (["-m", "resample.delta=-1,0.02", "dataset.shapes=[Angle]"],
     "lfd: job 0 (align=euclidean dataset.shapes=[Angle] resample.delta=-1): resample.delta=-1: must be > 0; "
     "nothing was run"),
    (["-m", "hydra.launcher.n_jobs=0", "dataset.shapes=[Angle]"], "lfd: hydra.launcher.n_jobs=0: must be an "
     "integer >= 1 (or negative: all cores but |n_jobs| - 1); nothing was run"),
    (["align=eucledian"], "lfd: align=eucledian: no such align in conf/align/; did you mean 'align=euclidean'?"),
    (["runner.n_job=2"], "lfd: 'runner' has no key 'n_job'; did you mean 'runner.n_jobs'?"),
], ids=["threads-0", "sweep-delta", "launcher-n_jobs-0", "group-typo", "key-typo"])
def test_a_refused_command_exits_2_in_one_line_before_anything_is_written(tmp_path, arguments, expected):
    folder = tmp_path / "out"
    dir_key = "hydra.sweep.dir" if "-m" in arguments else "hydra.run.dir"
    flags = [argument for argument in arguments if argument == "-m"]
    overrides = [argument for argument in arguments if argument != "-m"]
    done = _lfd(*flags, *FAST, *overrides, f"{dir_key}={folder}", cwd=tmp_path)  # the test's own after FAST
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1 and lines[0].startswith(expected), done.stderr[-2000:]
    assert not folder.exists()  # no run.json left at running: the corrected command runs in this folder


def _caught(pid: int) -> int:
    """The signals process ``pid`` has a handler for (the SigCgt mask of /proc/<pid>/status)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return 0
    return int(re.search(r"^SigCgt:\s*([0-9a-f]+)$", status, re.M).group(1), 16)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc")
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_a_signal_as_soon_as_lfd_handles_it_gives_its_line_and_code(tmp_path, signum):
    """Sent the moment the handlers are in (during the imports and the config), not after the run started."""
    run = _start("dataset.shapes=[Angle]", *FAST, f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    _wait_for(lambda: _caught(run.pid) & (1 << (signal.SIGTERM - 1)) or run.poll() is not None, timeout=60)
    run.send_signal(signum)
    _, stderr = run.communicate(timeout=60)
    assert run.returncode == 128 + signum, stderr[-2000:]
    assert re.search(r"^lfd: interrupted", stderr, re.M) and "Traceback" not in stderr, stderr[-2000:]


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc")
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_a_signal_while_the_lfd_command_loads_numba_gives_its_line_and_code(tmp_path, signum):
    """The installed ``lfd`` command, signalled as soon as it has a handler: before numba is mapped into the process
    (its memory map, read just before the signal), so inside ``import lfd``, where a signal used to give a traceback
    (SIGINT) or a silent exit (SIGTERM)."""
    command = Path(sys.executable).with_name("lfd")
    run = subprocess.Popen([str(command), "dataset.shapes=[Angle]", *FAST, f"hydra.run.dir={tmp_path / 'run'}"],
                           cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not _caught(run.pid) & (1 << (signal.SIGTERM - 1)) and run.poll() is None and time.monotonic() < deadline:
        time.sleep(0.001)
    loaded = "numba" in Path(f"/proc/{run.pid}/maps").read_text()
    run.send_signal(signum)
    _, stderr = run.communicate(timeout=60)
    assert not loaded, "the handler came only after numba had loaded"
    assert run.returncode == 128 + signum, stderr[-2000:]
    assert re.search(r"^lfd: interrupted", stderr, re.M) and "Traceback" not in stderr, stderr[-2000:]
    assert not (tmp_path / "run").exists()


def test_a_signal_after_the_run_ended_gives_the_runs_code_or_the_interrupt_code_never_a_bare_signal(tmp_path):
    run = subprocess.Popen([*LFD, "dataset.shapes=[Angle]", "align=euclidean", f"hydra.run.dir={tmp_path / 'run'}"],
                           cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           env={**os.environ, "PYTHONUNBUFFERED": "1"})
    for line in run.stdout:  # up to the run's last line: what follows is the exit
        if "1 group(s), 0 failed" in line:
            break
    run.send_signal(signal.SIGTERM)
    _, stderr = run.communicate(timeout=60)
    assert run.returncode in (0, 128 + signal.SIGTERM), (run.returncode, stderr[-2000:])
    if run.returncode:
        assert re.search(r"^lfd: interrupted: 1 of 1 groups complete", stderr, re.M), stderr[-2000:]


@pytest.mark.parametrize("arguments", [
    ["-m", "resample.delta=0.02,0.03", "hydra.launcher.n_jobs=2"],  # the launcher's workers
    ["runner.n_jobs=2"],  # the pipeline's own workers
], ids=["sweep", "runner-n_jobs"])
def test_no_process_of_a_run_outlives_a_sigkill_of_its_main_by_5_s(tmp_path, arguments):
    folder = tmp_path / "out"
    dir_key = "hydra.sweep.dir" if "-m" in arguments else "hydra.run.dir"
    run = _start(*arguments, *FAST, f"{dir_key}={folder}", cwd=tmp_path)
    _wait_for(lambda: any(folder.rglob("groups/*.json")) or run.poll() is not None)
    tree = [child.pid for child in psutil.Process(run.pid).children(recursive=True)]
    assert tree and run.poll() is None, "the run works in worker processes"
    run.kill()
    run.wait(timeout=30)
    killed = time.monotonic()
    while _alive(tree) and time.monotonic() - killed < 5.0:
        time.sleep(0.1)
    assert not _alive(tree), f"alive 5 s after the main's SIGKILL: {_alive(tree)}"


@pytest.fixture
def small_disk(tmp_path):
    """A real 16 MiB tmpfs (needs root), unmounted afterwards."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16m", "tmpfs", str(disk)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.decode().strip()}")
    try:
        yield disk
    finally:
        subprocess.run(["umount", "-l", str(disk)], check=False)


def _fill(disk: Path) -> Path:
    filler = disk / "filler"
    with open(filler, "wb") as handle:
        try:
            while True:
                handle.write(b"\0" * 65536)
                handle.flush()
        except OSError:
            pass
    return filler


def _done(folder: Path) -> list[str]:
    from lfd.pipeline.runner import read_state

    try:
        return (read_state(folder) or {}).get("done", [])
    except ValueError:
        return []


def test_a_full_disk_names_the_file_exits_1_leaves_no_temporary_and_the_resume_completes(tmp_path, small_disk):
    run_dir = small_disk / "run"
    arguments = ["dataset.shapes=[Angle,CShape,GShape,Sshape]", *FAST, f"hydra.run.dir={run_dir}"]
    run = _start(*arguments, cwd=tmp_path)
    _wait_for(lambda: "Angle" in _done(run_dir) or run.poll() is not None)  # a group saved and recorded
    run.send_signal(signal.SIGSTOP)  # the disk fills up between two of its writes
    filler = _fill(small_disk)
    run.send_signal(signal.SIGCONT)
    _, stderr = run.communicate(timeout=120)
    line = next((line for line in stderr.splitlines() if line.startswith("lfd: cannot write ")), "")
    assert run.returncode == 1, stderr[-2000:]
    assert line.startswith(f"lfd: cannot write {run_dir}/") and line.endswith(": No space left on device"), stderr
    assert not list(run_dir.rglob("*.tmp"))
    filler.unlink()
    resumed = _lfd(*arguments, "resume=true", cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert not list(run_dir.rglob("*.tmp"))
    from lfd.report.runs import completeness

    assert completeness(run_dir).complete


# ----------------------------------------------------------------------------------------------------- export


def _partials(target: Path) -> list[Path]:
    return sorted(target.parent.glob(f".{target.name}.lfd-partial-*"))


def _lock(target: Path) -> Path:
    return target.parent / f".{target.name}.lfd-lock"


def _export_started(target: Path, *flags: str) -> subprocess.Popen:
    process = subprocess.Popen([*EXPORT, "synthetic", str(target), "--n-demos", "40", "--n-samples", "400", *flags],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env={**os.environ, "HF_HUB_OFFLINE": "1"})
    _wait_for(lambda: any(_partials(target)) or process.poll() is not None, timeout=120)
    assert process.poll() is None, process.communicate()[1][-2000:]
    return process


def test_sigterm_to_lfd_export_prints_its_line_and_leaves_no_lock_nor_partial_folder(tmp_path):
    target = tmp_path / "data"
    export = _export_started(target)
    export.send_signal(signal.SIGTERM)
    _, stderr = export.communicate(timeout=120)
    assert export.returncode == 128 + signal.SIGTERM and "lfd-export: interrupted" in stderr, stderr[-2000:]
    assert list(tmp_path.iterdir()) == []


def test_after_a_sigkill_during_overwrite_a_refused_export_still_clears_lock_and_partial(tmp_path):
    from lfd.datasets import make_comanipulation
    from lfd.lerobot import export_lerobot
    from lfd.lerobot.command import export_main

    target = tmp_path / "data"
    export_lerobot(make_comanipulation(n_demos=2, n_samples=60, seed=0), target)
    export = _export_started(target, "--overwrite")
    export.kill()
    export.wait(timeout=30)
    assert _partials(target) and _lock(target).exists()  # what the kill left
    with pytest.raises(FileExistsError, match="exists; pass --overwrite to replace it"):
        export_main(["synthetic", str(target), "--n-demos", "1", "--n-samples", "50"])
    assert _partials(target) == [] and not _lock(target).exists()
    assert (target / "meta" / "info.json").is_file()  # the old dataset, untouched
    # a kill between the two renames of an overwrite: the old dataset lies in the partial folder, no target
    partial = tmp_path / ".data.lfd-partial-killed"
    partial.mkdir()
    os.rename(target, partial / "previous")
    with pytest.raises(FileExistsError, match="exists; pass --overwrite to replace it"):
        export_main(["synthetic", str(target), "--n-demos", "1", "--n-samples", "50"])  # restored, then refused
    assert (target / "meta" / "info.json").is_file() and _partials(target) == []


def test_an_export_lock_of_a_live_but_unrelated_pid_is_stale(tmp_path):
    from lfd.datasets import make_comanipulation
    from lfd.lerobot import export_lerobot

    target = tmp_path / "data"
    _lock(target).write_text(f"{os.getppid()} 1.0\n")  # a live PID, started at another time than the lock says
    export_lerobot(make_comanipulation(n_demos=2, n_samples=60, seed=0), target)
    assert (target / "meta" / "info.json").is_file() and not _lock(target).exists()
