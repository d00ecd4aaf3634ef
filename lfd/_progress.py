"""Progress bars: tqdm's (``tqdm.auto``, a widget in a notebook), each class with a thread lock of its own.

tqdm's default lock holds a multiprocessing lock, created with the first bar of a process (even a disabled one). In
a launcher's worker (loky's start method) that is a named semaphore, which leaks when the sweep ends the worker:
the resource tracker's "leaked semaphore objects" warning at the end of ``scripts/reproduce.py``. lfd's bars are
each written by one process, so a thread lock is all they need; a subclass keeps the lock of anyone else's tqdm bars
in the same process as tqdm made it.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Iterable


def bar(iterable: Iterable, **options):
    """``tqdm.auto.tqdm(iterable, **options)`` with a thread lock (module docstring)."""
    from tqdm.auto import tqdm

    return _locked(tqdm)(iterable, **options)


@functools.cache
def _locked(tqdm: type) -> type:
    return type("Progress", (tqdm,), {"_lock": threading.RLock()})
