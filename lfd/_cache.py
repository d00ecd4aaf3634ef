"""Where numba keeps lfd's compiled kernels: compiled once per machine, loaded by every later process.

Every lfd kernel is ``numba.njit(cache=True)``. Its compiled code goes to one folder per lfd and numba version::

    $NUMBA_CACHE_DIR/lfd-<lfd version>-numba-<numba version>/    when NUMBA_CACHE_DIR is set
    $XDG_CACHE_HOME/lfd/lfd-<lfd version>-numba-<numba version>/  otherwise (~/.cache/lfd/...)

inside it one sub-folder per package of lfd (``lfd.sampling``, ...), and in that numba's own files
(``<module>.<function>-<line>.py312.nbi`` the index, ``.N.nbc`` the code). :func:`cache_folder` names it. Two
checkouts of the same sources share the entries (a CI clone uses what set-up compiled for the same commit); two with
different sources replace each other's (the stamp below tells them apart), never mixing them.
``scripts/setup.sh`` fills it once after install (:mod:`lfd.warm`).

What this adds to numba's ``cache=True``:

- **Versions.** A cache written by another lfd or numba is never read: the folder names both versions, and numba's
  index records its own. Each index is stamped with one hash of every lfd source file that defines a kernel, not
  only the kernel's own file, so a kernel that calls a kernel of another file (pose SS calls the angle of
  :mod:`lfd.metrics.geometry`) is compiled again when either changes; numba's per-file stamp would keep the stale one.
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


class CacheWarning(UserWarning):
    """lfd's kernel cache folder cannot be written: kernels that are not cached compile in memory."""


def cache_folder() -> Path:
    """The folder of this lfd and numba version's compiled kernels (see the module docstring).

    Returns
    -------
    pathlib.Path
        ``<root>/lfd-<lfd version>-numba-<numba version>``; ``<root>`` is ``NUMBA_CACHE_DIR`` (numba's
        ``config.CACHE_DIR``) when set, else ``$XDG_CACHE_HOME/lfd`` or ``~/.cache/lfd``. It may not exist yet.
    """
    import numba

    from lfd import __version__

    root = numba.config.CACHE_DIR or os.path.join(os.environ.get("XDG_CACHE_HOME") or "~/.cache", "lfd")
    return Path(root).expanduser() / f"lfd-{__version__}-numba-{numba.__version__}"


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
def _locked(folder: str):
    """Hold the exclusive lock of a cache sub-folder (created if missing)."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, LOCK_NAME), "a+b") as handle:
        if fcntl is not None:
            fcntl.flock(handle, fcntl.LOCK_EX)
        yield


def install_numba_cache() -> None:
    """Make numba cache lfd's kernels as the module docstring says; call before any lfd kernel is defined."""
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

    class FunctionCache(caching.FunctionCache):
        """numba's cache; for lfd's functions its folder, stamp, lock and tolerance of an unwritable folder."""

        lfd = True

        def __init__(self, py_func):
            self._lfd = _in_package(inspect.getfile(py_func))
            if self._lfd:
                self._impl_class = Impl
            super().__init__(py_func)
            if self._lfd:
                self._cache_file = IndexFile(self._cache_path, self._impl.filename_base, sources_stamp())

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
                with _locked(self._cache_path):
                    super().save_overload(sig, data)
            except OSError as error:  # read-only, full, or not a folder: this kernel stays in memory
                self.disable()
                _warn_once(self._cache_path, error)

    dispatcher.FunctionCache = FunctionCache


__all__ = [
    "KERNEL_LINE", "LOCK_NAME", "PACKAGE", "CacheWarning", "cache_folder", "install_numba_cache", "kernel_sources",
    "sources_stamp",
]
