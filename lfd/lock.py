"""One lock file per folder being written: a second writer is refused while the first runs, a dead one's is taken over.

The lock holds the writer's PID and the start time of that process (seconds since the epoch, as the operating system
reports it). A lock whose PID is not running, or runs a process that started at another time (the PID was reused
after the writer died), is stale: the next writer takes it over with a warning. Used by ``lfd`` (a run or sweep
folder) and by the LeRobot export (its target).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator
from pathlib import Path

__all__ = ["Locked", "acquire", "held", "release"]

log = logging.getLogger(__name__)

_SAME_START = 0.05  # seconds: two readings of one process's start time agree to the clock tick (10 ms)


class Locked(FileExistsError):
    """The lock is held by a live process (its PID is ``holder``)."""

    def __init__(self, message: str, holder: int) -> None:
        super().__init__(message)
        self.holder = holder


def _started(pid: int) -> float | None:
    """The start time of process ``pid`` (epoch seconds); None when no such process runs."""
    import psutil

    try:
        return psutil.Process(pid).create_time()
    except psutil.NoSuchProcess:
        return None
    except psutil.Error:  # another user's process: it runs, its start time is unknown
        return float("nan")


def _holder(lock: Path) -> tuple[int, float | None]:
    """PID and start time written in ``lock`` (0 when unreadable; start None in a lock written with the PID only)."""
    try:
        words = lock.read_text().split()
        return int(words[0]), float(words[1]) if len(words) > 1 else None
    except (OSError, ValueError, IndexError):
        return 0, None


def _live(pid: int, start: float | None) -> bool:
    if pid <= 0:
        return False
    running = _started(pid)
    if running is None:
        return False
    if start is None or running != running:  # no recorded start time, or unknown: the PID alone decides
        return True
    return abs(running - start) < _SAME_START


def acquire(lock: str | os.PathLike, refusal: str) -> None:
    """Take ``lock`` for this process.

    Parameters
    ----------
    lock : path
        The lock file; its folder must exist.
    refusal : str
        The message when a live process holds it; ``{pid}`` is replaced by the holder's PID.

    Raises
    ------
    Locked
        Another live process holds the lock.
    OSError
        The lock cannot be written (the message names it).
    """
    lock = Path(lock)
    me = os.getpid()
    mine = lock.with_name(f"{lock.name}.{me}")
    try:
        mine.write_text(f"{me} {_started(me)!r}\n")
    except OSError as error:
        with contextlib.suppress(OSError):
            mine.unlink()
        raise OSError(f"cannot write the lock {lock}: {error.strerror or error}") from None
    try:
        for _ in range(3):
            try:
                os.link(mine, lock)  # atomic: the lock appears with its PID in it, or not at all
                return
            except FileExistsError:
                pid, start = _holder(lock)
                if _live(pid, start):
                    raise Locked(refusal.format(pid=pid), pid) from None
                log.warning("taking over %s, left by a process that is no longer running (PID %s)", lock, pid)
                with contextlib.suppress(FileNotFoundError):
                    lock.unlink()
        raise Locked(f"cannot take the lock {lock}: it keeps coming back", 0)
    finally:
        with contextlib.suppress(FileNotFoundError):
            mine.unlink()


def release(lock: str | os.PathLike) -> None:
    """Remove ``lock`` if this process holds it (a lock taken over by another process is left to it)."""
    lock = Path(lock)
    if _holder(lock)[0] == os.getpid():
        with contextlib.suppress(FileNotFoundError):
            lock.unlink()


@contextlib.contextmanager
def held(lock: str | os.PathLike, refusal: str) -> Iterator[None]:
    """Hold ``lock`` for the ``with`` block (see :func:`acquire`); it is removed however the block ends."""
    acquire(lock, refusal)
    try:
        yield
    finally:
        release(lock)
