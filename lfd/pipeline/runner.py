"""The runner: chain load -> resample -> align -> metrics over every group, and write what a run produced.

:class:`Pipeline` knows nothing about Hydra; the CLI builds its stages from ``conf/`` and hands them over. It is as
usable from Python::

    from lfd.align import GMR
    from lfd.pipeline import AlignmentMetrics, LoadLasa, Pipeline, SpatialResample

    rows = Pipeline(load=LoadLasa(["Angle"]), resample=SpatialResample(0.02), align=GMR(),
                    metrics=[AlignmentMetrics()]).run()

A group that fails (a bad demo, an aligner that breaks) records its error in its row and the run goes on.

A run folder survives interruption. Each group is saved as it finishes (``groups/<group>.npz`` and
``groups/<group>.json``, its row), then ``metrics.csv`` (the finished rows, loader order), ``timings.csv`` (the
``seconds_*`` / ``ratio_*`` columns, so that two runs of one config give byte-identical metrics files) and
``run.json`` (state ``running`` until every group is done, then ``complete``; the expected groups; the row count and
SHA-256 of both tables and of every group's two files) are rewritten. Every file is written to a temporary name and
renamed, so a kill leaves the old file or the new one, never half of one; a write that fails (a full disk) removes its
temporary file and names the file it could not write (:class:`WriteError`), and a run's start removes the temporary
files a killed run left. ``run(out_dir, resume=True)`` runs only the groups without a row, and again every group whose
files are missing or do not match their SHA-256 in ``run.json`` (changed after the run).
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
import os
import re
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lfd.demos import DemoSet

__all__ = [
    "GroupResult",
    "OutputExists",
    "Pipeline",
    "RUN_MARKER",
    "RUN_STATE",
    "ResumeMismatch",
    "TIMINGS",
    "WriteError",
    "csv_text",
    "die_with_parent",
    "read_state",
    "refuse_existing_run",
    "sha256",
    "write_atomic",
    "write_state",
]

log = logging.getLogger(__name__)

#: The table of a run: one row per finished group.
RUN_MARKER = "metrics.csv"
#: The run's record: state, expected groups, row counts and checksums of the tables.
RUN_STATE = "run.json"
#: Wall times of each group, kept apart so that metrics files of identical runs are identical.
TIMINGS = "timings.csv"
#: Row columns that are timings (they go to :data:`TIMINGS`, not :data:`RUN_MARKER`).
TIMING_PREFIXES = ("seconds_", "ratio_")


class OutputExists(FileExistsError):
    """The output folder already holds a run; runs are never overwritten."""


class ResumeMismatch(ValueError):
    """A resumed run would not continue the run in its folder (another config, other groups)."""


class WriteError(OSError):
    """A file of a run could not be written (a full disk, a read-only folder); ``filename`` is the file."""

    def __str__(self) -> str:
        return f"cannot write {self.filename}: {self.strerror}"


#: A temporary file of :func:`write_atomic`: ``.<name>.<pid>.tmp``.
_TEMPORARY = re.compile(r"^\..+\.\d+\.tmp$")


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder, then rename it into place.

    Raises
    ------
    WriteError
        The file could not be written (the old one, if any, is left as it was, and the temporary file is removed).
    """
    path = Path(path)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(temporary, "wb") as handle:
            handle.write(data.encode() if isinstance(data, str) else data)
        os.replace(temporary, path)
    except BaseException as error:
        try:
            temporary.unlink()
        except OSError:
            pass
        if isinstance(error, OSError) and not isinstance(error, WriteError):
            raise WriteError(error.errno, error.strerror or str(error), str(path)) from None
        raise


def _remove_temporaries(out: Path) -> None:
    """Remove the temporary files a killed run left in ``out`` (one writer per folder: none of them is live)."""
    for folder in (out, out / "groups", out / "figures"):
        if folder.is_dir():
            for file in folder.iterdir():
                if _TEMPORARY.match(file.name) and file.is_file():
                    log.info("removing %s, left by an interrupted write", file)
                    file.unlink(missing_ok=True)


def die_with_parent(parent: int) -> None:
    """In a worker process: end this process with SIGKILL when its parent ``parent`` ends (even by SIGKILL).

    Linux only (``prctl(PR_SET_PDEATHSIG)``); elsewhere nothing is done. The kernel sends the signal when the thread
    that started the worker ends: loky starts its workers from the thread that submits to the pool (the one running
    ``Parallel``) or, to replace a dead one, from the pool's manager thread; both live as long as the pool.
    """
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # pragma: no cover - no prctl in this libc
        return
    if os.getppid() != parent:  # the parent ended before the signal was asked for
        os._exit(128 + signal.SIGKILL)


def sha256(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_state(folder: str | Path) -> dict | None:
    """The run record (``run.json``) of ``folder``; None when there is none.

    Raises
    ------
    ValueError
        When the record exists but cannot be read (truncated, edited); the message names the file.
    """
    file = Path(folder) / RUN_STATE
    if not file.is_file():
        return None
    try:
        state = json.loads(file.read_text())
    except (OSError, ValueError) as error:
        raise ValueError(f"{file}: unreadable run record ({error})") from None
    if not isinstance(state, dict) or "state" not in state:
        raise ValueError(f"{file}: not an lfd run record")
    return state


def write_state(folder: str | Path, **fields: Any) -> None:
    """Write the run record of ``folder`` (atomically); ``state`` is ``running``, ``complete`` or ``refused``."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    write_atomic(Path(folder) / RUN_STATE, json.dumps({"lfd_run": 1, **fields}, indent=1, default=_plain) + "\n")


@contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT / SIGTERM while a finished group is written: a signal finds its files all written or none."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = {number: signal.signal(number, lambda received, frame: pending.append(received))
                for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler if handler is not None else signal.SIG_DFL)
        if pending:
            signal.raise_signal(pending[0])


def refuse_existing_run(folder: str | Path, markers: Sequence[str] = (RUN_MARKER, RUN_STATE)) -> None:
    """Raise :class:`OutputExists` when ``folder`` holds a run (one of ``markers``).

    A folder whose record says ``refused`` (a start that failed before any work) holds no run: it does not block
    the corrected rerun.
    """
    folder = Path(folder)
    for marker in markers:
        if not (folder / marker).exists():
            continue
        if marker == RUN_STATE:
            try:
                if (read_state(folder) or {}).get("state") == "refused":
                    continue
            except ValueError:
                pass
        raise OutputExists(
            f"output folder {folder} already holds a run ({marker} exists); runs are never overwritten: "
            f"finish it with resume=true, or choose another hydra.run.dir / hydra.sweep.dir"
        )


@dataclass(frozen=True, eq=False)
class GroupResult:
    """What one group gave: its metrics row, the raw and resampled demos, and the alignment (None if it failed).

    A group a resumed run found already done has its saved row, and ``demos`` and ``alignment`` None.
    """

    row: dict
    raw: DemoSet
    demos: DemoSet | None
    alignment: Any
    traceback: str = ""


def _json(value: Any) -> Any:
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    return value


def _plain(value: Any) -> Any:
    """JSON fallback for numpy scalars and arrays."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} to JSON")


class Pipeline:
    """Chain the stages over every group a load stage returns.

    Parameters
    ----------
    load : callable
        ``load() -> list[DemoSet]``, one set per group (shape, symbol).
    resample : callable, optional
        ``resample(demos) -> DemoSet`` with attributes ``name`` and ``domain``; the raw recordings when omitted.
    align : Aligner, optional
        Anything with ``fit(demos) -> Alignment`` and a ``name``; no alignment when omitted (e.g. run-time runs).
    metrics : sequence of callables
        Each ``metric(alignment, demos) -> dict`` adds its columns to the group's row.
    label : str, optional
        The pipeline's name in tables, e.g. ``"SS/GMR"``; ``"TIME/<METHOD>"`` or ``"SS/<METHOD>"`` (by the
        resample stage's domain) when omitted.
    method : str, optional
        The method's name in rows (e.g. the config choice ``"dtw_gmr"``); the aligner's ``name`` when omitted.
    tags : mapping, optional
        Extra columns for every row (experiment id, sweep parameters).
    n_jobs : int
        Groups run in parallel processes when > 1 (joblib); 1 runs them in this process.
    threads : int, optional
        Cap on BLAS / OpenMP / torch threads per process (1 avoids oversubscription when jobs run in parallel).
    progress : bool
        Show a tqdm progress bar over the groups.
    figures : bool
        Draw every group's barycenter over its demos into ``figures/barycenters.png`` at the end of a run with an
        output folder (matplotlib, about 0.4 s of CPU in a process the first time); False writes no figure (the
        report draws its own from ``groups/``).
    """

    def __init__(
        self,
        load: Callable[[], Sequence[DemoSet]],
        resample: Callable[[DemoSet], DemoSet] | None = None,
        align: Any = None,
        metrics: Sequence[Callable] = (),
        label: str | None = None,
        method: str | None = None,
        tags: Mapping[str, Any] | None = None,
        n_jobs: int = 1,
        threads: int | None = None,
        progress: bool = True,
        figures: bool = True,
    ) -> None:
        self.load = load
        self.resample = resample
        self.align = align
        self.metrics = list(metrics.values()) if isinstance(metrics, Mapping) else list(metrics)
        self.method = method or (getattr(align, "name", "aligner") if align is not None else "none")
        self.label = label or f"{'SS' if self.domain == 'arc_length' else 'TIME'}/{self.method.upper()}"
        self.tags = dict(tags or {})
        self.n_jobs = _count(n_jobs, "n_jobs")
        self.threads = None if threads is None else _count(threads, "threads")
        self.progress = bool(progress)
        self.figures = bool(figures)

    @property
    def resample_name(self) -> str:
        return getattr(self.resample, "name", "none") if self.resample is not None else "none"

    @property
    def domain(self) -> str:
        return getattr(self.resample, "domain", "time") if self.resample is not None else "time"

    def run_group(self, raw: DemoSet) -> GroupResult:
        """Run resample -> align -> metrics on one group; an error is recorded in the row, not raised."""
        row: dict[str, Any] = {
            **self.tags,
            "label": self.label,
            "group": raw.name,
            "resample": self.resample_name,
            "domain": self.domain,
            "method": self.method,
            "n_demos": len(raw),
            "error": "",
        }
        demos, alignment, trace = None, None, ""
        try:
            start = time.perf_counter()
            demos = self.resample(raw) if self.resample is not None else raw
            row["seconds_resample"] = time.perf_counter() - start
            row["points_mean"] = float(np.mean(demos.lengths))
            start = time.perf_counter()
            if self.align is not None:
                alignment = self.align.fit(demos)
                row["converged"] = bool(alignment.converged)
            row["seconds_align"] = time.perf_counter() - start
            start = time.perf_counter()
            for metric in self.metrics:
                row.update(metric(alignment, demos))
            row["seconds_metrics"] = time.perf_counter() - start
            resample_facts = demos.meta.get("resample", {})
            for key in ("delta", "hausdorff", "history", "ss_points"):
                if key in resample_facts:
                    row[f"resample_{key}"] = json.dumps(_json(resample_facts[key]))
        except Exception as error:  # noqa: BLE001 - a failing group is recorded and the run goes on
            row["error"] = f"{type(error).__name__}: {error}"
            trace = traceback.format_exc()  # kept in groups/<group>.json; on screen only with debug logging
            log.error("group '%s' failed: %s", raw.name, row["error"])
            log.debug("%s", trace)
        row = json.loads(json.dumps(row, default=_plain))  # the values as they are written and read back
        return GroupResult(row=row, raw=raw, demos=demos, alignment=alignment, traceback=trace)

    def _limit_threads(self):
        from contextlib import nullcontext

        if self.threads is None:
            return nullcontext()
        from threadpoolctl import threadpool_limits

        torch = sys.modules.get("torch")  # loaded by a stage that uses it (DTAN, the policy metric) when it was built;
        if torch is not None:  # importing it here cost every run 2.6 s of CPU
            torch.set_num_threads(self.threads)
        return threadpool_limits(self.threads)

    def run(
        self, out_dir: str | Path | None = None, resume: bool = False, signature: str | None = None
    ) -> list[GroupResult]:
        """Load every group (a loader error stops the run here, before any work), run them, save each as it ends.

        Parameters
        ----------
        out_dir : str or Path, optional
            Where to write ``metrics.csv``, ``timings.csv``, ``run.json``, ``groups/`` and ``figures/``; it must not
            hold a run already, unless ``resume``.
        resume : bool
            Continue the run in ``out_dir``: groups with a saved row are not run again (a folder without a run
            record starts afresh).
        signature : str, optional
            A digest of the configuration, kept in ``run.json``; a resume with another signature is refused.

        Returns
        -------
        list of GroupResult
            In the loader's order.

        Raises
        ------
        OutputExists
            ``out_dir`` holds a run and ``resume`` is false.
        ResumeMismatch
            ``resume`` onto a run of another configuration or other groups.
        ValueError
            The load stage gave no group, or two groups of one name.
        """
        out = None if out_dir is None else Path(out_dir)
        state = None
        if out is not None:
            state = read_state(out) if resume else None
            if state is not None and state.get("state") == "refused":
                state = None
            if not resume:
                refuse_existing_run(out)
            elif state is not None and signature is not None and state.get("signature") not in (None, signature):
                raise ResumeMismatch(
                    f"{out} holds a run of another configuration; resume it with the overrides it was started with"
                )
        groups = list(self.load())
        if not groups:
            raise ValueError("the dataset gave no groups: nothing to run (check dataset.shapes / symbols / root)")
        names = [str(group.name) for group in groups]
        files = [_safe(name) for name in names]
        if len(set(files)) < len(files):
            raise ValueError(f"two groups share a name (file names {files}); every group needs its own")
        done: dict[int, GroupResult] = {}
        digests: dict[int, dict[str, str]] = {}  # per finished group: its two files and their SHA-256
        if out is not None:
            if state is not None and state.get("groups") not in (None, names):
                raise ResumeMismatch(f"{out} was run on the groups {state.get('groups')}, not {names}")
            _remove_temporaries(out)
            if resume:
                done, digests = self._saved(out, groups, files, state)
            (out / "groups").mkdir(parents=True, exist_ok=True)
            self._write_tables(out, names, done, signature, digests)
        todo = [(index, group) for index, group in enumerate(groups) if index not in done]
        with self._limit_threads():
            if self.n_jobs > 1 and len(todo) > 1:
                from joblib import Parallel, delayed

                finished = Parallel(n_jobs=self.n_jobs, backend="loky", return_as="generator_unordered")(
                    delayed(self._indexed_group)(index, group, os.getpid()) for index, group in todo
                )
            else:
                finished = (self._indexed_group(index, group) for index, group in todo)
            for index, result in self._bar(finished, len(todo)):
                done[index] = result
                if out is not None:
                    with _signals_held():
                        digests[index] = self._save_group(out, files[index], result)
                        self._write_tables(out, names, done, signature, digests)
        if out is not None:
            if self.figures:
                self._draw(out, names, files)
            self._write_tables(out, names, done, signature, digests, complete=True)
        return [done[index] for index in range(len(groups))]

    def _indexed_group(self, index: int, group: DemoSet, parent: int | None = None) -> tuple[int, GroupResult]:
        if parent is not None and parent != os.getpid():  # in a worker: it ends with the process that started it
            die_with_parent(parent)
        return index, self.run_group(group)

    @staticmethod
    def _saved(out: Path, groups: Sequence[DemoSet], files: Sequence[str],
               state: Mapping | None) -> tuple[dict[int, GroupResult], dict[int, dict[str, str]]]:
        """The groups of ``out`` whose row and arrays were saved, with their files' SHA-256.

        A group is run again when a file is missing or unreadable, or (with a record that holds the checksums) when a
        file does not match its SHA-256 in ``run.json`` or was written after the record (a kill in between).
        """
        recorded = (state or {}).get("files")
        saved, digests = {}, {}
        for index, (group, file) in enumerate(zip(groups, files, strict=True)):
            paths = {f"groups/{file}.{kind}": out / "groups" / f"{file}.{kind}" for kind in ("npz", "json")}
            if not all(path.is_file() for path in paths.values()):
                lost = [name for name, path in paths.items() if not path.is_file() and name in (recorded or {})]
                if lost:
                    log.warning("group '%s': %s is missing; running it again", group.name, out / lost[0])
                continue
            digest = {name: sha256(path) for name, path in paths.items()}
            if recorded is not None:
                changed = [name for name in digest if recorded.get(name) != digest[name]]
                if changed:
                    if any(name in recorded for name in changed):
                        log.warning("group '%s': %s does not match run.json (changed after the run); running it "
                                    "again", group.name, out / changed[0])
                    continue
            try:
                row = json.loads(paths[f"groups/{file}.json"].read_text())["row"]
            except (OSError, ValueError, KeyError):
                log.warning("group '%s': unreadable %s, running it again", group.name, paths[f"groups/{file}.json"])
                continue
            saved[index] = GroupResult(row=row, raw=group, demos=None, alignment=None)
            digests[index] = digest
        return saved, digests

    def _bar(self, results, total: int):
        if not self.progress:
            return results
        from lfd._progress import bar

        return bar(results, total=total, desc=self.label, unit="group")

    @staticmethod
    def _save_group(out: Path, file: str, result: GroupResult) -> dict[str, str]:
        """The group's arrays, then its row (whose presence marks the group done); the SHA-256 of both files.

        The arrays are stored, not compressed: sampled curves compress by 12 % (a reproduction's 224 MB to 197 MB),
        and zlib took 8 s of its CPU."""
        buffer = io.BytesIO()
        np.savez(buffer, **_arrays(result))
        record = {"row": result.row, "traceback": result.traceback}
        digests = {}
        for kind, data in (("npz", buffer.getvalue()),
                           ("json", (json.dumps(record, indent=1, default=_plain) + "\n").encode())):
            write_atomic(out / "groups" / f"{file}.{kind}", data)
            digests[f"groups/{file}.{kind}"] = hashlib.sha256(data).hexdigest()
        return digests

    @staticmethod
    def _write_tables(out: Path, names: Sequence[str], done: Mapping[int, GroupResult], signature: str | None,
                      digests: Mapping[int, Mapping[str, str]], complete: bool = False) -> None:
        """Rewrite ``metrics.csv`` and ``timings.csv`` from the finished rows (loader order), then ``run.json``."""
        rows = [done[index].row for index in sorted(done)]
        metrics = [{key: value for key, value in row.items() if not key.startswith(TIMING_PREFIXES)} for row in rows]
        timings = [{"group": row["group"], **{key: row[key] for key in row if key.startswith(TIMING_PREFIXES)}}
                   for row in rows]
        for name, table in ((RUN_MARKER, metrics), (TIMINGS, timings)):
            write_atomic(out / name, csv_text(table) if table else "")
        write_state(
            out,
            state="complete" if complete else "running",
            signature=signature,
            groups=list(names),
            done=[names[index] for index in sorted(done)],
            failed=[row["group"] for row in rows if row.get("error")],
            rows=len(rows),
            metrics_sha256=sha256(out / RUN_MARKER),
            timings_sha256=sha256(out / TIMINGS),
            files={name: digest for index in sorted(digests) for name, digest in digests[index].items()},
        )

    def _draw(self, out: Path, names: Sequence[str], files: Sequence[str]) -> None:
        """The overlay figure of every group, from the saved arrays."""
        from lfd.figures import barycenter_overlays, png

        groups = {}
        for name, file in zip(names, files, strict=True):
            with np.load(out / "groups" / f"{file}.npz") as arrays:
                groups[name] = dict(arrays)
        figure = barycenter_overlays(groups, title=self.label)
        (out / "figures").mkdir(exist_ok=True)
        write_atomic(out / "figures" / "barycenters.png", png(figure, dpi=110))


def csv_text(rows: Sequence[Mapping[str, Any]]) -> str:
    """``pandas.DataFrame(rows).to_csv(index=False)``, the same text, without loading pandas (0.4 s of CPU in every
    run's process).

    The columns are the rows' keys in the order they first appear; a row without a key has no value there. Each
    column is written as pandas types it: integers alone as integers; numbers with gaps (a missing key, None, NaN) or
    with fractions as float64 (``3`` is ``3.0``; a gap is empty); booleans alone as ``True`` / ``False``; anything
    else as text (``str``), a gap empty. Quoted as the csv module does by default (pandas writes with it), one line
    a row. A numpy float of another width than 64 bits (float32, float16) has pandas' own rules: pandas writes those
    rows.
    """
    import csv

    if any(isinstance(value, np.floating) and not isinstance(value, np.float64)
           for row in rows for value in row.values()):
        import pandas as pd

        return pd.DataFrame(rows).to_csv(index=False)
    columns = list(dict.fromkeys(key for row in rows for key in row))
    cells = [_csv_column([row.get(key) for row in rows]) for key in columns]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows(zip(*cells, strict=True))
    return buffer.getvalue()


def _csv_kind(value: Any) -> str:
    if value is None:
        return "gap"
    if isinstance(value, bool | np.bool_):
        return "bool"
    if isinstance(value, int | np.integer):
        return "int" if -(2**63) <= value < 2**63 else "text"  # beyond int64: pandas keeps the objects
    if isinstance(value, float):  # numpy's float64 too
        return "gap" if value != value else "float"
    return "text"


def _csv_column(values: list[Any]) -> list[str]:
    """A column's cells as pandas writes them (:func:`csv_text`); None is a gap (a row without the key, too)."""
    kinds = [_csv_kind(value) for value in values]
    present = set(kinds)
    if present == {"int"}:
        return [str(int(value)) for value in values]
    if present == {"bool"}:
        return [str(bool(value)) for value in values]
    if present <= {"int", "float", "gap"} and present != {"gap"}:
        return ["" if kind == "gap" else str(np.float64(value)) for value, kind in zip(values, kinds, strict=True)]
    return ["" if kind == "gap" else str(value) for value, kind in zip(values, kinds, strict=True)]


def _count(value: Any, name: str) -> int:
    """``value`` as a count >= 1 (an int, not a bool); a ValueError naming ``name`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def _safe(name: str) -> str:
    return "".join(char if char.isalnum() or char in "-_." else "_" for char in str(name))


def _ragged(demos: DemoSet | None, prefix: str) -> dict[str, np.ndarray]:
    if demos is None:
        return {}
    arrays = {
        f"{prefix}_x": np.concatenate([demo.x for demo in demos]),
        f"{prefix}_offsets": np.cumsum([0] + demos.lengths),
    }
    if demos.has_orientation:  # pose demos: their quaternions (x, y, z, w), on the same offsets
        arrays[f"{prefix}_q"] = np.concatenate([demo.q for demo in demos])
    return arrays


def _arrays(result: GroupResult) -> dict[str, np.ndarray]:
    """The arrays the report draws from: raw and resampled demos (ragged, concatenated) and the barycenter."""
    arrays = {**_ragged(result.raw, "raw"), **_ragged(result.demos, "demos")}
    if result.alignment is not None:
        arrays["barycenter"] = np.asarray(result.alignment.barycenter)
    if result.raw.truth is not None:
        arrays["truth"] = np.asarray(result.raw.truth)
    if result.alignment is not None and result.alignment.barycenter_q is not None:
        arrays["barycenter_q"] = np.asarray(result.alignment.barycenter_q)
    if result.raw.truth_q is not None:
        arrays["truth_q"] = np.asarray(result.raw.truth_q)
    return arrays
