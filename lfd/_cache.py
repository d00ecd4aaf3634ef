"""Where numba keeps lfd's compiled kernels: compiled once per machine, loaded by every later process.

Every lfd kernel is ``numba.njit(cache=True)``. Its compiled code goes to one folder per lfd version, numba version
and kernel sources::

    $NUMBA_CACHE_DIR/lfd-<lfd version>-numba-<numba version>-<stamp>/    when NUMBA_CACHE_DIR is set
    $XDG_CACHE_HOME/lfd/lfd-<lfd version>-numba-<numba version>-<stamp>/  otherwise (~/.cache/lfd/...)

``<stamp>`` is the start of :func:`sources_stamp`, one hash of every lfd source file that defines a kernel. Inside
the folder, one sub-folder per package of lfd (``lfd.sampling``, ...), and in that numba's own files
(``<module>.<function>-<line>.py312.nbi`` the index, ``.N.nbc`` the code). :func:`cache_folder` names it. Two
checkouts of the same sources share one folder (a CI clone uses what set-up compiled for the same commit); two with
different sources use two folders, so neither replaces the other's entries, and ``python -m lfd.warm --if-needed``
(its marker lives in the folder) never takes one checkout's warm-up for the other's.
``scripts/setup.sh`` fills it once after install (:mod:`lfd.warm`).

What this adds to numba's ``cache=True``:

- **Versions.** A cache written by another lfd or numba is never read: the folder names both versions, and numba's
  index records its own. Each index is stamped with :func:`sources_stamp` too (the folder's stamp in full), not
  numba's per-file stamp, so a kernel that calls a kernel of another file (pose SS calls the quaternion angle of
  ``lfd.sampling._kernel``) is compiled again when either changes; numba's per-file stamp would keep the stale one.
- **Stale folders.** Every ``import lfd`` marks its folder used (its modification time, when the folder exists and
  can be written). :func:`prune_stale` (run by ``python -m lfd.warm``) removes, in the same root, the folders of lfd's
  naming (``lfd-*-numba-*``) of other versions or sources that no process has used for :data:`STALE_AFTER` seconds
  (a day): a checkout in use, even beside another one, marks its folder at each process start and keeps it; a
  process that outlives the day and finds its folder gone compiles in memory or fills a new one. Nothing else in
  the root (numba's caches of other packages under ``NUMBA_CACHE_DIR``) is touched.
- **Concurrent writers.** Two processes that compile different signatures of one kernel at once (two sweep workers on
  an empty cache) could otherwise both claim data file ``.1.nbc`` in one index, and one index entry would then point
  at the other's code. Each write here holds an exclusive ``flock`` on the folder's ``.lfd-lock`` file, and writes
  the code before the index entry that names it; numba writes each file under a temporary name and renames it, so a
  reader never sees half a file nor an entry whose code is not there yet.
- **A folder that cannot be written** (read-only, full, missing and impossible to create): a run never fails for
  it. Kernels already cached still load; the others compile in memory, and one warning says so once per process.

numba has no public way to choose a cache class; :func:`install_numba_cache` replaces the name ``FunctionCache`` that
``Dispatcher.enable_caching`` instantiates by a subclass that serves the functions defined in lfd's package and
leaves every other function to numba unchanged. ``NUMBA_CACHE_LOCATOR_CLASSES``, when set, still chooses the folder.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import inspect
import itertools
import os
import re
import shutil
import time
import uuid
import warnings
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: numba's own writes (rename into place) only
    fcntl = None

#: lfd's package folder: the functions defined below it use lfd's cache folder.
PACKAGE = Path(__file__).resolve().parent
#: The lock file of each cache sub-folder, held by every write.
LOCK_NAME = ".lfd-lock"
#: How many hex digits of :func:`sources_stamp` the folder's name holds.
STAMP_DIGITS = 16
#: A cache folder of lfd's naming (any version, any stamp, or none: the names before the stamp), and the name that
#: :func:`prune_stale` gives one while it removes it.
FOLDER_NAME = re.compile(r"lfd-[^/]+-numba-[^/]+")
REMOVING = ".lfd-removing-"
#: Seconds without use after which :func:`prune_stale` removes another version's or other sources' folder.
STALE_AFTER = 24 * 3600.0


class CacheWarning(UserWarning):
    """lfd's kernel cache folder cannot be written: kernels that are not cached compile in memory."""


def cache_folder() -> Path:
    """The folder of this lfd and numba version's compiled kernels (see the module docstring).

    Returns
    -------
    pathlib.Path
        ``<root>/lfd-<lfd version>-numba-<numba version>-<stamp>``, the stamp the first :data:`STAMP_DIGITS` hex
        digits of :func:`sources_stamp`; ``<root>`` is :func:`cache_root`. It may not exist yet.
    """
    import numba

    from lfd import __version__

    return cache_root() / f"lfd-{__version__}-numba-{numba.__version__}-{sources_stamp()[:STAMP_DIGITS]}"


def cache_root() -> Path:
    """The folder that holds :func:`cache_folder`: ``NUMBA_CACHE_DIR`` (numba's ``config.CACHE_DIR``) when set, else
    ``$XDG_CACHE_HOME/lfd`` or ``~/.cache/lfd``."""
    import numba

    root = numba.config.CACHE_DIR or os.path.join(os.environ.get("XDG_CACHE_HOME") or "~/.cache", "lfd")
    return Path(root).expanduser()


def mark_used() -> None:
    """Set the modification time of :func:`cache_folder` to now, when it exists and can be written (else nothing):
    :func:`prune_stale` keeps a folder that a process used within :data:`STALE_AFTER`."""
    with contextlib.suppress(OSError):
        os.utime(cache_folder())


def _last_use(folder: Path) -> float:
    """The latest modification time of a cache folder and its package sub-folders (a write of numba's files changes
    the sub-folder's; :func:`mark_used`, the folder's)."""
    times = [folder.stat().st_mtime]
    with os.scandir(folder) as entries:
        times.extend(entry.stat().st_mtime for entry in entries if entry.is_dir(follow_symlinks=False))
    return max(times)


def prune_stale(now: float | None = None) -> list[Path]:
    """Remove the cache folders of lfd's naming in :func:`cache_root`, other than this process's, that no process
    has used for :data:`STALE_AFTER` seconds, and what an interrupted removal left.

    Each folder is first renamed (atomically) to a ``.lfd-removing-`` name, then deleted, so no process sees it half
    deleted under its own name; a folder that another process renames or removes first is skipped. Errors (a
    read-only root, a folder in use by another user) leave the folder as it is.

    Parameters
    ----------
    now : float, optional
        The time to measure ages from, in seconds since the epoch (default: ``time.time()``).

    Returns
    -------
    list of pathlib.Path
        The folders removed, by their names before removal.
    """
    now = time.time() if now is None else now
    root, current = cache_root(), cache_folder().name
    removed = []
    try:
        entries = sorted(root.iterdir())
    except OSError:
        return removed
    for folder in entries:
        try:
            if folder.name.startswith(REMOVING):  # an interrupted removal, or one that another process runs now
                shutil.rmtree(folder, ignore_errors=True)
                continue
            if (folder.name == current or not FOLDER_NAME.fullmatch(folder.name) or folder.is_symlink()
                    or not folder.is_dir() or now - _last_use(folder) < STALE_AFTER):
                continue
            doomed = root / f"{REMOVING}{os.getpid()}-{uuid.uuid4().hex}"
            folder.rename(doomed)
        except OSError:  # gone already (another process pruned it), or not ours to remove
            continue
        shutil.rmtree(doomed, ignore_errors=True)
        removed.append(folder)
    return removed


#: A line that defines a compiled function: a numba decorator.
KERNEL_LINE = re.compile(rb"^[ \t]*@(numba\.)?(njit|jit|intrinsic|vectorize|guvectorize|cfunc)\b", re.M)


@functools.cache
def kernel_sources() -> tuple[Path, ...]:
    """lfd's source files that define compiled functions (a numba decorator at the start of a line), sorted."""
    return tuple(path for path in sorted(PACKAGE.rglob("*.py")) if KERNEL_LINE.search(path.read_bytes()))


@functools.cache
def sources_stamp() -> str:
    """One hash of every file of :func:`kernel_sources` (its path in the package and its bytes)."""
    digest = hashlib.sha256()
    for path in kernel_sources():
        digest.update(path.relative_to(PACKAGE).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def _in_package(py_file: str) -> bool:
    return Path(os.path.realpath(py_file)).is_relative_to(PACKAGE)


_warned = False


def _warn_once(folder: str, error: OSError) -> None:
    global _warned
    if not _warned:
        _warned = True
        warnings.warn(f"lfd: cannot write compiled kernels to {folder} ({error.strerror or error}); kernels not "
                      "cached there compile in memory in this process (set NUMBA_CACHE_DIR to a writable folder)",
                      CacheWarning, stacklevel=2)


@contextlib.contextmanager
def write_lock(folder: str):
    """Hold the exclusive lock of a cache sub-folder (created if missing): every write of an entry holds it."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, LOCK_NAME), "a+b") as handle:
        if fcntl is not None:
            fcntl.flock(handle, fcntl.LOCK_EX)
        yield


@functools.cache
def ordered_index_file():
    """numba's ``IndexDataCacheFile`` (index and data files of one function) that writes a new entry's code before
    the index entry that names it; built on first use (numba's caching module loads with it)."""
    from numba.core import caching

    class IndexFile(caching.IndexDataCacheFile):
        """numba's index and data files; a new entry's code is written before the index that names it."""

        def save(self, key, data):
            overloads = self._load_index()
            name = overloads.get(key)
            if name is None:
                taken = set(overloads.values())
                name = next(self._data_name(i) for i in itertools.count(1) if self._data_name(i) not in taken)
            self._save_data(name, data)
            if overloads.get(key) != name:
                self._save_index({**overloads, key: name})

    return IndexFile


def install_numba_cache() -> None:
    """Make numba cache lfd's kernels as the module docstring says, and mark the folder used (:func:`mark_used`);
    call before any lfd kernel is defined."""
    from numba.core import caching, dispatcher

    if getattr(dispatcher.FunctionCache, "lfd", False):
        return

    class Locator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
        """lfd's functions: :func:`cache_folder`, one sub-folder per package, stamped by :func:`sources_stamp`."""

        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            package = Path(os.path.realpath(py_file)).parent.relative_to(PACKAGE.parent)
            self._cache_path = str(cache_folder() / ".".join(package.parts))

        def get_cache_path(self):
            return self._cache_path

        def get_source_stamp(self):
            return sources_stamp()

        @classmethod
        def from_function(cls, py_func, py_file):
            return cls(py_func, py_file) if os.path.exists(py_file) else None

    class Impl(caching.CompileResultCacheImpl):
        _locator_classes = [Locator]

    class FunctionCache(caching.FunctionCache):
        """numba's cache; for lfd's functions its folder, stamp, lock and tolerance of an unwritable folder."""

        lfd = True

        def __init__(self, py_func):
            self._lfd = _in_package(inspect.getfile(py_func))
            if self._lfd:
                self._impl_class = Impl
            super().__init__(py_func)
            if self._lfd:
                self._cache_file = ordered_index_file()(self._cache_path, self._impl.filename_base, sources_stamp())

        def load_overload(self, sig, target_context):
            if not self._lfd:
                return super().load_overload(sig, target_context)
            try:
                return super().load_overload(sig, target_context)
            except OSError:  # a cache path that cannot be read (not a folder, no permission): compile instead
                return None

        def save_overload(self, sig, data):
            if not self._lfd:
                return super().save_overload(sig, data)
            try:
                with write_lock(self._cache_path):
                    super().save_overload(sig, data)
            except OSError as error:  # read-only, full, or not a folder: this kernel stays in memory
                self.disable()
                _warn_once(self._cache_path, error)

    dispatcher.FunctionCache = FunctionCache
    mark_used()


__all__ = [
    "FOLDER_NAME", "KERNEL_LINE", "LOCK_NAME", "PACKAGE", "STALE_AFTER", "STAMP_DIGITS", "CacheWarning", "cache_folder",
    "cache_root", "install_numba_cache", "kernel_sources", "mark_used", "ordered_index_file", "prune_stale",
    "sources_stamp", "write_lock",
]
