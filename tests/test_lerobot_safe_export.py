"""A LeRobot export never loses what was there: interrupts, kills, overwrites, two exports at once."""

import os

os.environ["HF_HUB_OFFLINE"] = "1"  # before lerobot / huggingface_hub are imported: never go to the network

import multiprocessing
import signal
import threading
from pathlib import Path

import pytest

from lfd.datasets import make_comanipulation
from lfd.lerobot import export_lerobot, load_lerobot
from lfd.lerobot.command import export_main


def partials(target: Path) -> list[Path]:
    return sorted(target.parent.glob(f".{target.name}.lfd-partial-*"))


def lock_of(target: Path) -> Path:
    return target.parent / f".{target.name}.lfd-lock"


def demos(n_demos: int, seed: int = 0):
    return make_comanipulation(n_demos=n_demos, n_samples=60, seed=seed)


def killed(function) -> None:
    """Run ``function`` in a forked child that it kills with SIGKILL (no clean-up of any kind runs)."""
    child = multiprocessing.get_context("fork").Process(target=function)
    child.start()
    child.join(timeout=300)
    assert child.exitcode == -signal.SIGKILL


def test_interrupted_export_leaves_no_partial_dataset(tmp_path):
    def interrupt(done, total):
        if done == 2:
            raise KeyboardInterrupt

    target = tmp_path / "interrupted"
    with pytest.raises(KeyboardInterrupt):
        export_lerobot(demos(4), target, progress=interrupt)
    assert list(tmp_path.iterdir()) == []  # no target, no partial folder, no lock


@pytest.mark.filterwarnings("ignore:This process .* is multi-threaded:DeprecationWarning")
def test_killed_export_keeps_the_previous_dataset(tmp_path):
    target = tmp_path / "data"
    export_lerobot(demos(2), target)

    def die(done, total):
        os.kill(os.getpid(), signal.SIGKILL)

    killed(lambda: export_lerobot(demos(4), target, overwrite=True, progress=die))
    assert len(load_lerobot(target)[0]) == 2  # the old, complete dataset is untouched
    assert len(partials(target)) == 1 and lock_of(target).is_file()  # what the killed process left
    export_lerobot(demos(3), target, overwrite=True)  # its lock's PID is dead: taken over
    assert len(load_lerobot(target)[0]) == 3 and partials(target) == [] and not lock_of(target).exists()


@pytest.mark.filterwarnings("ignore:This process .* is multi-threaded:DeprecationWarning")
def test_kill_between_the_two_renames_puts_the_previous_dataset_back(tmp_path):
    target = tmp_path / "data"
    export_lerobot(demos(2), target)

    def overwrite_and_die():
        rename = os.rename

        def rename_then_die(source, destination):
            rename(source, destination)
            if Path(destination).name == "previous":  # the old dataset moved aside, the new one not yet in place
                os.kill(os.getpid(), signal.SIGKILL)

        os.rename = rename_then_die  # in the child only
        export_lerobot(demos(4), target, overwrite=True)

    killed(overwrite_and_die)
    assert not target.exists() and len(partials(target)) == 1
    with pytest.raises(FileExistsError, match="exists; pass overwrite=True"):
        export_lerobot(demos(3), target)  # puts the old dataset back first, then refuses to replace it
    assert len(load_lerobot(target)[0]) == 2 and partials(target) == []


def _interrupt_after(monkeypatch, module, name: str, when) -> None:
    """Make ``module.name`` do its work, then raise KeyboardInterrupt (a SIGTERM raised as one, lfd-export's
    handler) when ``when(*arguments)``: the signal landing between that call and the next statement."""
    real = getattr(module, name)

    def then_interrupt(*arguments, **keywords):
        result = real(*arguments, **keywords)
        if when(*arguments):
            raise KeyboardInterrupt
        return result

    monkeypatch.setattr(module, name, then_interrupt)


def test_an_interrupt_just_after_the_partial_folder_is_made_leaves_nothing(tmp_path, monkeypatch):
    import tempfile

    target = tmp_path / "data"
    _interrupt_after(monkeypatch, tempfile, "mkdtemp", lambda *arguments: True)
    with pytest.raises(KeyboardInterrupt):
        export_lerobot(demos(2), target)
    assert list(tmp_path.iterdir()) == []  # no target, no partial folder, no lock


def test_an_interrupt_between_the_two_renames_puts_the_previous_dataset_back(tmp_path, monkeypatch):
    target = tmp_path / "data"
    export_lerobot(demos(2), target)
    _interrupt_after(monkeypatch, os, "rename", lambda source, destination: Path(destination).name == "previous")
    with pytest.raises(KeyboardInterrupt):
        export_lerobot(demos(4), target, overwrite=True)
    monkeypatch.undo()
    assert len(load_lerobot(target)[0]) == 2  # the old dataset, back in place
    assert partials(target) == [] and not lock_of(target).exists()


def test_existing_target_is_refused_unless_overwrite(tmp_path):
    target = tmp_path / "data"
    export_lerobot(demos(2, seed=1), target)
    with pytest.raises(FileExistsError, match="overwrite"):
        export_lerobot(demos(4), target)
    assert len(load_lerobot(target)[0]) == 2
    export_lerobot(demos(4), target, overwrite=True)
    assert len(load_lerobot(target)[0]) == 4 and partials(target) == []


def test_overwrite_keeps_a_folder_that_is_not_a_dataset(tmp_path, monkeypatch):
    folder = tmp_path / "x"
    folder.mkdir()
    (folder / "keep.txt").write_text("keep")
    with pytest.raises(FileExistsError, match="not a LeRobot dataset .* nothing was deleted"):
        export_lerobot(demos(1), folder, overwrite=True)
    monkeypatch.chdir(folder)
    for target in (str(folder), "."):  # the command line, the same folder by two names
        with pytest.raises(FileExistsError, match="--overwrite replaces only those"):
            export_main(["synthetic", target, "--n-demos", "1", "--n-samples", "50", "--overwrite"])
    file = tmp_path / "notes.txt"
    file.write_text("notes")
    with pytest.raises(FileExistsError, match="not a LeRobot dataset"):
        export_lerobot(demos(1), file, overwrite=True)
    assert (folder / "keep.txt").read_text() == "keep" and file.read_text() == "notes"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["notes.txt", "x"]


def test_overwrite_fills_an_empty_folder(tmp_path):
    (tmp_path / "empty").mkdir()
    export_lerobot(demos(2), tmp_path / "empty", overwrite=True)
    assert len(load_lerobot(tmp_path / "empty")[0]) == 2


def test_second_export_to_the_same_target_is_refused_while_one_runs(tmp_path):
    target = tmp_path / "data"
    started, release, errors = threading.Event(), threading.Event(), []

    def hold(done, total):
        if done == 1:
            started.set()
            release.wait(120)

    def first():
        try:
            export_lerobot(demos(2), target, progress=hold)
        except BaseException as error:  # noqa: BLE001 - reported by the assertion below
            errors.append(error)

    thread = threading.Thread(target=first)
    thread.start()
    try:
        assert started.wait(120)
        assert lock_of(target).read_text().split()[0] == str(os.getpid())  # PID, start time
        with pytest.raises(FileExistsError, match=rf"another export \(PID {os.getpid()}\) is writing"):
            export_lerobot(demos(3), target, overwrite=True)
        assert len(partials(target)) == 1  # the first export's work folder is left alone
    finally:
        release.set()
        thread.join()
    assert errors == [] and len(load_lerobot(target)[0]) == 2
    assert partials(target) == [] and not lock_of(target).exists()
