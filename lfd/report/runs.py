"""Run loading for reports: every row a folder holds, and what it does not hold (missing jobs, groups, bad files).

A folder is a single run (``run.json``, ``metrics.csv``, ``.hydra/``), a sweep (``multirun.yaml`` and one folder per
job) or a folder holding several of them. The sweep's ``multirun.yaml`` says which jobs there should be (the basic
sweeper's cross product of its parameters); each run's ``run.json`` says which groups there should be, which are done
and the row count and SHA-256 of its tables and of each group's files. :func:`read_runs` gives the rows that can be
trusted, with a :class:`Completeness` that lists the rest; a truncated or changed file is named and left out, never
read. A run folder of lfd (with ``groups/``) whose ``run.json`` is gone is named too, and its tables are not read.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from lfd.report.format import markdown_table

__all__ = ["Completeness", "RunStatus", "completeness", "job_key", "read_runs", "status_section", "sweep_jobs"]

#: Columns every table has, also when no row could be read.
BASE_COLUMNS = ["run", "experiment", "label", "group", "method", "domain", "error"]


@dataclass(frozen=True)
class RunStatus:
    """What one run (a single run, or one job of a sweep) holds.

    Attributes
    ----------
    run : str
        Its folder, relative to the folder reported on (``"."`` for that folder itself).
    state : str
        ``complete``; ``incomplete`` (started, not every group done: interrupted or crashed); ``missing`` (a job of
        the sweep with no folder); ``refused`` (stopped before any work by a config or input error); ``unrecorded``
        (a ``metrics.csv`` without ``run.json``: written by hand or another version, read as it is).
    overrides : str
        The job's overrides (``""`` when unknown).
    groups : tuple of str, optional
        The groups the run should have (None when unknown).
    done : tuple of str
        The groups with a row.
    failed : tuple of str
        The groups whose row records an error.
    note : str
        Why the run stopped, or what was wrong with its files.
    """

    run: str
    state: str
    overrides: str = ""
    groups: tuple[str, ...] | None = None
    done: tuple[str, ...] = ()
    failed: tuple[str, ...] = ()
    note: str = ""

    @property
    def missing(self) -> tuple[str, ...]:
        """The expected groups without a row."""
        return tuple(name for name in (self.groups or ()) if name not in self.done)


@dataclass(frozen=True)
class Completeness:
    """Every run under a folder, the jobs its sweeps expect, and the files that could not be trusted."""

    runs: tuple[RunStatus, ...]
    problems: tuple[str, ...] = field(default=())

    def __deepcopy__(self, memo: dict) -> Completeness:
        """Itself: it cannot change. A table carries it in ``attrs``, which pandas deep-copies at every operation
        (the report's 10^4 operations spent 10 s copying it)."""
        return self

    def count(self, state: str) -> int:
        return sum(run.state == state for run in self.runs)

    @property
    def complete(self) -> bool:
        """True when every run is complete (or unrecorded) and every file could be read."""
        return not self.problems and all(run.state in ("complete", "unrecorded") for run in self.runs)

    @property
    def failed_groups(self) -> int:
        return sum(len(run.failed) for run in self.runs)


def _strip_resume(overrides: Sequence[str]) -> list[str]:
    return [item for item in overrides if item.lstrip("+~").split("=", 1)[0] != "resume"]


def job_key(overrides: Sequence[str]) -> tuple[str, ...]:
    """What a job computes, as its sorted overrides without ``resume`` and ``runner.*`` (how it is run)."""
    keys = [(str(item), str(item).lstrip("+~").split("=", 1)[0]) for item in overrides]
    return tuple(sorted(item for item, key in keys if key != "resume" and not key.startswith("runner.")))


def sweep_jobs(config) -> list[list[str]] | None:
    """The override list of every job of a basic-sweeper sweep, in job-number order (None for another sweeper).

    Parameters
    ----------
    config : DictConfig
        A sweep's full config (``multirun.yaml``, or the config a multirun starts with).
    """
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from omegaconf import OmegaConf

    sweeper = OmegaConf.to_container(config.hydra.get("sweeper") or OmegaConf.create(), resolve=False)
    if not str(sweeper.get("_target_", "")).endswith("BasicSweeper"):
        return None
    arguments = [f"{key}={value}" for key, value in (sweeper.get("params") or {}).items()]
    arguments += _strip_resume([str(item) for item in config.hydra.overrides.task])
    overrides = OverridesParser.create().parse_overrides(arguments)
    batches = BasicSweeper.split_arguments(overrides, None)
    return [list(job) for batch in batches for job in batch]


def _job_overrides(folder: Path) -> list[str] | None:
    from omegaconf import OmegaConf

    file = folder / ".hydra" / "overrides.yaml"
    if not file.is_file():
        return None
    try:
        return _strip_resume([str(item) for item in OmegaConf.load(file)])
    except Exception:  # noqa: BLE001 - an unreadable record only loses the job's overrides
        return None


def _run_folders(root: Path) -> list[Path]:
    """Folders under ``root`` (itself included) that hold a run or the start of one."""
    found = set()
    for marker in ("run.json", "metrics.csv", ".hydra/overrides.yaml"):
        for file in root.rglob(marker):
            folder = file.parent.parent if marker.startswith(".hydra") else file.parent
            if not any(part in (".hydra", "groups", "figures") for part in folder.relative_to(root).parts):
                found.add(folder)
    return sorted(found, key=lambda folder: [int(p) if p.isdigit() else p for p in folder.relative_to(root).parts])


def _name(folder: Path, root: Path) -> str:
    return str(folder.relative_to(root)) if folder != root else "."


def _status(folder: Path, root: Path, problems: list[str]) -> RunStatus:
    from lfd.pipeline.runner import read_state

    name, overrides = _name(folder, root), " ".join(_job_overrides(folder) or [])
    try:
        state = read_state(folder)
    except ValueError as error:
        problems.append(str(error.args[0]).replace(str(root) + "/", ""))
        return RunStatus(name, "incomplete", overrides, note="unreadable run.json")
    if state is None:
        if (folder / "metrics.csv").is_file() and (folder / "groups").is_dir():
            problems.append(f"{_name(folder / 'run.json', root)}: missing (deleted?); the run's tables cannot be "
                            "checked without it: not read")
            return RunStatus(name, "incomplete", overrides, note="run.json missing")
        if (folder / "metrics.csv").is_file():
            return RunStatus(name, "unrecorded", overrides, note="no run.json: read as it is")
        return RunStatus(name, "incomplete", overrides, note="started, no group finished")
    _check_group_files(folder, state, root, problems)
    kind = {"complete": "complete", "refused": "refused"}.get(state.get("state"), "incomplete")
    return RunStatus(
        name, kind, overrides, groups=tuple(state.get("groups") or ()) or None, done=tuple(state.get("done") or ()),
        failed=tuple(state.get("failed") or ()), note=str(state.get("error", "")),
    )


def _check_group_files(folder: Path, state: dict, root: Path, problems: list[str]) -> None:
    """Name every group file (``groups/<g>.json`` / ``.npz``) that is missing or does not match its SHA-256."""
    from lfd.pipeline.runner import sha256

    for relative, digest in (state.get("files") or {}).items():
        file = folder / relative
        where = _name(file, root)
        if not file.is_file():
            problems.append(f"{where}: missing (deleted after the run); its group's arrays are left out")
        elif sha256(file) != digest:
            problems.append(f"{where}: does not match run.json (changed after the run); the row in metrics.csv is "
                            "the one the run wrote")


def completeness(path: str | Path) -> Completeness:
    """The status of every run and expected job under ``path``, without reading any table."""
    return _scan(Path(path))[0]


def _scan(root: Path) -> tuple[Completeness, list[Path], list[str]]:
    from omegaconf import OmegaConf

    if not root.exists():
        raise FileNotFoundError(f"{root} does not exist")
    problems: list[str] = []
    folders = _run_folders(root)
    statuses = {folder: _status(folder, root, problems) for folder in folders}
    missing: list[RunStatus] = []
    for sweep_file in sorted(root.rglob("multirun.yaml")):
        sweep = sweep_file.parent
        try:
            jobs = sweep_jobs(OmegaConf.load(sweep_file))
        except Exception as error:  # noqa: BLE001 - a bad record is named, the runs are still read
            where = f"{_name(sweep, root)}/multirun.yaml"
            problems.append(f"{where}: cannot list its jobs ({type(error).__name__}: {error})")
            continue
        if jobs is None:
            continue
        present = {job_key(_job_overrides(folder) or []) for folder in folders if folder.parent == sweep}
        for number, job in enumerate(jobs):
            if job_key(job) not in present:
                where = f"{_name(sweep, root)}/{number}".removeprefix("./")
                missing.append(RunStatus(where, "missing", " ".join(job), note="not started"))
    runs = tuple(statuses[folder] for folder in folders) + tuple(missing)
    return Completeness(runs=runs, problems=tuple(problems)), folders, problems


def _table(file: Path, recorded: dict | None, key: str, root: Path, problems: list[str]):
    """One table of a run, or None when it is missing, does not match its record, or cannot be parsed."""
    import pandas as pd

    from lfd.pipeline.runner import sha256

    if not file.is_file():
        return None
    where = _name(file, root)
    if recorded is not None and recorded.get(key) and sha256(file) != recorded[key]:
        problems.append(f"{where}: does not match run.json ({recorded.get('rows')} rows recorded, checksum differs): "
                        "truncated or changed after the run; not read")
        return None
    if recorded is not None and recorded.get("rows") == 0:
        return None
    try:
        frame = pd.read_csv(file, keep_default_na=False, na_values=[""])
    except Exception as error:  # noqa: BLE001 - a broken file is named and the others are read
        problems.append(f"{where}: cannot be read ({type(error).__name__}: {str(error).strip()}); not read")
        return None
    if recorded is not None and recorded.get("rows") is not None and len(frame) != recorded["rows"]:
        problems.append(f"{where}: {len(frame)} rows, run.json records {recorded['rows']}; not read")
        return None
    return frame


def read_runs(path: str | Path):
    """Every trusted metrics row under ``path`` (a run, a sweep, or a folder of them, searched recursively).

    Returns
    -------
    DataFrame
        The rows of every readable ``metrics.csv`` with their ``timings.csv`` columns, and a ``run`` column (the
        folder, relative to ``path``). ``table.attrs["completeness"]`` is the :class:`Completeness` of ``path``:
        missing and incomplete jobs and groups, and every file left out (named, with the reason).

    Raises
    ------
    FileNotFoundError
        When ``path`` does not exist or holds no run at all.
    """
    import numpy as np
    import pandas as pd

    from lfd.pipeline.runner import read_state

    root = Path(path)
    status, folders, problems = _scan(root)
    if not status.runs:
        raise FileNotFoundError(f"no metrics.csv under {root}: not a run or multirun folder of lfd")
    frames = []
    for folder in folders:
        try:
            recorded = read_state(folder)
        except ValueError:
            continue  # named by the scan; its tables cannot be checked
        if recorded is None and (folder / "groups").is_dir():
            continue  # an lfd run whose run.json is gone: named by the scan
        frame = _table(folder / "metrics.csv", recorded, "metrics_sha256", root, problems)
        if frame is None or frame.empty:
            continue
        timings = _table(folder / "timings.csv", recorded, "timings_sha256", root, problems)
        if timings is not None and "group" in timings and "group" in frame:
            frame = frame.merge(timings, on="group", how="left", suffixes=("", "_timings"))
        frame["run"] = _name(folder, root)
        frames.append(frame)
    table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=BASE_COLUMNS)
    for column in BASE_COLUMNS:
        if column not in table:
            table[column] = np.nan
    table["error"] = table["error"].fillna("").astype(str)
    table.attrs["completeness"] = Completeness(runs=status.runs, problems=tuple(problems))
    return table


def status_section(status: Completeness) -> str:
    """Markdown: whether every job and group finished; what is missing, incomplete or unreadable."""
    if status.complete:
        jobs = len(status.runs)
        return f"All {jobs} run(s) complete: every group of every job has its row; {status.failed_groups} failed.\n"
    counts = ", ".join(f"{status.count(state)} {state}" for state in ("complete", "incomplete", "missing", "refused")
                       if status.count(state))
    advice = []
    if any(run.state in ("incomplete", "missing") for run in status.runs):
        advice.append("Finish the incomplete and missing runs with `resume=true` and the same overrides.")
    if status.count("refused"):
        advice.append("A refused run did no work: run the corrected command on its folder, without `resume`.")
    lines = [f"**Incomplete: {counts} (of {len(status.runs)} runs).** The tables below use only the rows that "
             f"finished; nothing is claimed about what is missing. {' '.join(advice)} (README, \"When things go "
             "wrong\").", ""]
    rows = []
    for run in status.runs:
        if run.state in ("complete", "unrecorded") and not run.failed:
            continue
        groups = f"{len(run.done)} of {len(run.groups)}" if run.groups else ("-" if run.state == "missing" else "0")
        missing = ", ".join(run.missing[:12]) + (f" (+{len(run.missing) - 12})" if len(run.missing) > 12 else "")
        rows.append([run.run, run.state, run.overrides.replace("|", "/") or "-", groups, missing or "-",
                     textwrap.shorten(run.note.replace("|", "/"), 200, placeholder=" ...") or "-"])
    if rows:
        lines += [markdown_table(["run", "state", "overrides", "groups done", "missing groups", "note"], rows), ""]
    if status.problems:
        lines += ["Files left out:", ""] + [f"- `{problem}`" for problem in status.problems] + [""]
    return "\n".join(lines)
