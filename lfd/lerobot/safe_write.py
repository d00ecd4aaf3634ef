"""Safe writing of a dataset folder: a lock per target, a hidden partial folder, and an overwrite that loses nothing.

An export writes into a hidden sibling folder ``.<target>.lfd-partial-*`` and renames it into place once it is
complete (:func:`staged`); a failure or an interrupt removes that folder. ``overwrite=True`` replaces only a LeRobot
dataset (a folder holding ``meta/info.json``) or an empty folder (:func:`replaceable`), and the old dataset is
replaced only by a complete one. A lock file ``.<target>.lfd-lock`` holding the writer's PID and start time
(:mod:`lfd.lock`) refuses a second export to the same target while one runs. A process killed outright (SIGKILL) may
leave a partial folder and its lock behind, never a partial target: the next export to that target removes them and
puts back a previous dataset that the kill left inside it (:func:`recover`).
"""

from __future__ import annotations

import contextlib
import logging
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from lfd.lock import Locked, acquire, release

__all__ = ["recover", "replaceable", "staged"]

log = logging.getLogger(__name__)

_PARTIAL = ".lfd-partial-"
_LOCK = ".lfd-lock"



def replaceable(target: Path, overwrite: bool, flag: str = "overwrite=True", who: str = "export_lerobot") -> None:
    """Refuse ``target`` unless it is free, or ``overwrite`` and a LeRobot dataset or an empty folder."""
    if not os.path.lexists(target):
        return
    prefix = f"{who}: " if who else ""  # the command line's own prefix comes from lfd.cli
    if not overwrite:
        raise FileExistsError(f"{prefix}{target} exists; pass {flag} to replace it")
    if target.is_dir() and ((target / "meta" / "info.json").is_file() or not any(target.iterdir())):
        return
    raise FileExistsError(
        f"{prefix}{target} is not a LeRobot dataset (no meta/info.json) nor an empty folder; {flag} replaces only "
        "those, so nothing was deleted: choose another target"
    )


def _lock_file(target: Path) -> Path:
    return target.parent / f".{target.name}{_LOCK}"


@contextlib.contextmanager
def _lock(target: Path, who: str) -> Iterator[None]:
    """Hold ``.<target>.lfd-lock`` (see :mod:`lfd.lock`) while exporting: a live holder refuses, a dead one's lock
    (its PID gone, or reused by a process started at another time) is taken over."""
    lock = _lock_file(target)
    try:
        acquire(lock, f"{who}: another export (PID {{pid}}) is writing {target}; wait until it ends (its lock is "
                      f"{lock})")
    except Locked:
        raise
    except OSError as error:
        raise OSError(f"{who}: {error}") from None
    try:
        yield
    finally:
        release(lock)


def recover(target: str | os.PathLike, who: str = "export_lerobot") -> None:
    """Clear what an export killed outright (SIGKILL) left at ``target``: its stale lock and partial folders.

    A previous dataset inside a partial folder (a kill between the two renames of an overwrite) goes back to
    ``target``. Done before ``target`` is checked, so that a refused export also leaves no debris.

    Raises
    ------
    FileExistsError
        A live export holds the lock.
    """
    target = Path(target).absolute()
    if not target.parent.is_dir():
        return
    if not os.path.lexists(_lock_file(target)) and not any(target.parent.glob(f".{target.name}{_PARTIAL}*")):
        return
    with _lock(target, who):
        _recover_partials(target)


def _recover_partials(target: Path, stale: bool = True) -> None:
    """Clear the partial folders next to ``target`` (the lock is held): those that exports killed outright left
    (``stale``, each removal logged), or this export's own after an error or an interrupt (``stale=False``).

    A previous dataset inside one (a kill or an interrupt between the two renames of an overwrite) goes back to
    ``target`` when ``target`` is missing; the rest is removed.
    """
    for partial in sorted(target.parent.glob(f".{target.name}{_PARTIAL}*")):
        previous = partial / "previous"
        if not os.path.lexists(target) and (previous / "meta" / "info.json").is_file():
            os.rename(previous, target)
            log.warning("restored %s from %s, left by an export interrupted while replacing it", target, partial)
        if stale:
            log.warning("removing %s, left by an interrupted export", partial)
        shutil.rmtree(partial, ignore_errors=True)


@contextlib.contextmanager
def staged(target: Path, overwrite: bool, who: str = "export_lerobot") -> Iterator[Path]:
    """The folder to write the new dataset in, put in place of ``target`` when the block ends without an error.

    The lock of ``target`` is held throughout. An error or an interrupt in the block, or in the renames, removes the
    partial folder and leaves ``target`` as it was.

    Parameters
    ----------
    target : Path
        The absolute path of the dataset folder; its parent exists.
    overwrite : bool
        Whether an existing ``target`` may be replaced (:func:`replaceable`).
    who : str
        The name that opens the messages.

    Yields
    ------
    Path
        A folder path that does not exist yet, inside the hidden partial folder next to ``target``.
    """
    with _lock(target, who):
        _recover_partials(target)
        replaceable(target, overwrite)  # a dataset put back just now counts
        # Everything from the folder's creation on is inside the try: an interrupt (a SIGTERM raised as one) can land
        # between any two statements, even just after mkdtemp made the folder or between the two renames, and the
        # clean-up then finds the folder by its prefix (the lock makes every partial folder of target this export's)
        # and puts a previous dataset moved aside back.
        try:
            staging = Path(tempfile.mkdtemp(prefix=f".{target.name}{_PARTIAL}", dir=target.parent))
            root, previous = staging / "dataset", staging / "previous"
            yield root
            if os.path.lexists(target):
                os.rename(target, previous)
            os.rename(root, target)
            shutil.rmtree(staging, ignore_errors=True)
        except BaseException:
            _recover_partials(target, stale=False)
            raise
