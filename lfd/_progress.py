"""Progress bars, and lfd's lines beside them on a terminal.

The bars are tqdm's (``tqdm.auto``, a widget in a notebook), each class with a thread lock of its own.

tqdm's default lock holds a multiprocessing lock, created with the first bar of a process (even a disabled one). In
a launcher's worker (loky's start method) that is a named semaphore, which leaks when the sweep ends the worker:
the resource tracker's "leaked semaphore objects" warning at the end of ``scripts/reproduce.py``. lfd's bars are
each written by one process, so a thread lock is all they need; a subclass keeps the lock of anyone else's tqdm bars
in the same process as tqdm made it.

A sweep's workers draw their bars on one terminal, each the terminal's full width, and a bar's line stays open
until its next redraw (a carriage return). Text written after it, from the bar's process or another, is split over
two lines or overwritten by that redraw: lfd's own lines (:func:`say`) and its runs' log lines (:class:`LineHandler`,
the console handler of ``conf/hydra/job_logging/lfd.yaml``) clear the line first when they go to a terminal; the bar
draws itself again at its next update. To a file or a pipe they are the text alone.
"""

from __future__ import annotations

import functools
import logging
import sys
import threading
from collections.abc import Iterable


def bar(iterable: Iterable, **options):
    """``tqdm.auto.tqdm(iterable, **options)`` with a thread lock (module docstring)."""
    from tqdm.auto import tqdm

    return _locked(tqdm)(iterable, **options)


@functools.cache
def _locked(tqdm: type) -> type:
    return type("Progress", (tqdm,), {"_lock": threading.RLock()})


def line_start(stream) -> str:
    """What a line written to ``stream`` starts with: on a terminal, a carriage return and the erasure of the line
    (a bar left there is cleared), else nothing."""
    try:
        terminal = stream.isatty()
    except (AttributeError, ValueError):  # a stream without a descriptor, or closed
        terminal = False
    return "\r\033[K" if terminal else ""


def say(text: str, file=None) -> None:
    """Print one of lfd's own lines whole, flushed, to ``file`` (default: stdout): see the module docstring."""
    file = sys.stdout if file is None else file
    print(line_start(file) + text, file=file, flush=True)


class LineHandler(logging.StreamHandler):
    """logging's ``StreamHandler``, each record whole on a terminal (:func:`line_start`); a file handler beside it
    keeps its own format."""

    def format(self, record: logging.LogRecord) -> str:
        return line_start(self.stream) + super().format(record)
