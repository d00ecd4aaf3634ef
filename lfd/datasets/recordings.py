"""Demonstrations from a folder of recordings: CSV, NumPy ``.npz`` or Parquet files, one file per demonstration.

Layout: the files directly in ``folder`` form one group (named after the folder); each sub-folder holding files
forms its own group (named after the sub-folder), e.g. ``my_skills/pour/*.csv`` and ``my_skills/wipe/*.csv``.
Within a group, files are read in name order.

Columns: CSV and Parquet columns by name; in an ``.npz`` file, arrays by name (a 2-D array gives all its columns).
Times come from a time column, or, when there is none (``time=None``), from a sampling rate.

Every file is checked (columns present, a time source) before any is read, and each error names the file.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from lfd.demos import Demo, DemoError, DemoSet

__all__ = ["RECORDING_SUFFIXES", "load_recordings"]

#: The file types read, by suffix.
RECORDING_SUFFIXES = (".csv", ".npz", ".parquet")
_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}


def _groups(folder: Path) -> list[tuple[str, list[Path]]]:
    """(group name, files) for the folder's own files and each sub-folder's, in name order."""
    def files(where: Path) -> list[Path]:
        return sorted(p for p in where.iterdir() if p.is_file() and p.suffix.lower() in RECORDING_SUFFIXES)

    groups = [(folder.name, files(folder))] + [(sub.name, files(sub)) for sub in sorted(folder.iterdir())
                                               if sub.is_dir() and not sub.name.startswith(".")]
    groups = [(name, found) for name, found in groups if found]
    if not groups:
        raise DemoError(f"recordings: folder {folder} holds no {', '.join(RECORDING_SUFFIXES)} files (nor sub-folders "
                        "with them)")
    return groups


def _names(file: Path) -> list[str]:
    """The column (or array) names of one file, read without its data."""
    suffix = file.suffix.lower()
    try:
        if suffix == ".csv":
            import pandas as pd

            return [str(name).strip() for name in pd.read_csv(file, nrows=0).columns]  # "t, x, y" names t, x, y
        if suffix == ".parquet":
            import pyarrow.parquet as pq

            return list(pq.read_schema(file).names)
        with np.load(file, allow_pickle=False) as arrays:
            return list(arrays.files)
    except Exception as error:  # noqa: BLE001 - pandas, pyarrow and numpy each raise their own
        raise DemoError(f"recording {file}: cannot be read as {suffix[1:]}: {error}") from None


def _table(file: Path, names: Sequence[str], time: str | None) -> dict[str, np.ndarray]:
    """The named columns (CSV, Parquet: 1-D) or arrays (npz: 1-D or 2-D) of one file as float64; the ``time``
    column as read (an integer clock stays integer, so that its first stamp is subtracted exactly)."""
    suffix = file.suffix.lower()
    if suffix == ".npz":
        with np.load(file, allow_pickle=False) as arrays:
            raw = {name: arrays[name] for name in names}
    else:
        import pandas as pd

        if suffix == ".csv":  # names stripped, as _names gives them
            frame = pd.read_csv(file, usecols=lambda name: name.strip() in names, float_precision="round_trip",
                                skipinitialspace=True)
            frame.columns = [str(name).strip() for name in frame.columns]
        else:
            frame = pd.read_parquet(file, columns=list(names))
        raw = {name: frame[name].to_numpy() for name in names}
    table = {}
    for name, values in raw.items():
        if name == time and np.issubdtype(np.asarray(values).dtype, np.integer):
            table[name] = np.asarray(values, dtype=np.int64)
            continue
        try:
            table[name] = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            raise DemoError(f"recording {file}: column '{name}' is not numeric") from None
    rows = {len(values) for values in table.values()}
    if rows == {0}:
        raise DemoError(f"recording {file}: no rows (only the column names {', '.join(names)}); a demonstration "
                        "needs at least 2 samples")
    return table


def load_recordings(
    folder: str | os.PathLike,
    *,
    columns: Sequence[str] | None = None,
    time: str | None = "t",
    rate: float | None = None,
    time_unit: str = "s",
) -> list[DemoSet]:
    """Read a folder of recordings, one demonstration per file, one group per sub-folder.

    Parameters
    ----------
    folder : path
        The folder; its own files form one group, each sub-folder's files another.
    columns : sequence of str, optional
        The position columns (npz: arrays), in the order of the state, e.g. ``["x", "y", "z"]``; default: every
        column but the time column, in file order.
    time : str or None
        The time column (npz: a 1-D array); ``None`` when the files have none and ``rate`` gives the times.
    rate : float, optional
        Sampling rate in Hz, for files without a time column (``time=None``): ``t = arange(n) / rate``.
    time_unit : {"s", "ms", "us", "ns"}
        The time column's unit; times are returned in seconds from the file's first sample (an integer column, e.g.
        epoch nanoseconds, has its first stamp subtracted exactly, before the conversion to float).

    Returns
    -------
    list of DemoSet
        One per group, demos labelled ``"<group>/<file stem>"``, ``t`` (N_i,) in seconds, ``x`` (N_i, d) in the
        recording's unit; ``meta["sources"]`` lists each demo's file.

    Raises
    ------
    FileNotFoundError
        ``folder`` does not exist.
    DemoError
        Naming the file: an empty folder, named columns or the time column absent, non-numeric values, bad samples
        (NaN, decreasing times), dimensions that differ within a group.
    """
    if (time is None) == (rate is None):
        raise ValueError("load_recordings: give either a time column (time='t') or a sampling rate (time=None, "
                         f"rate=Hz), not {'both' if rate is not None else 'neither'}")
    if rate is not None and not float(rate) > 0:
        raise ValueError(f"load_recordings: rate must be positive (Hz), got {rate!r}")
    if time_unit not in _TIME_UNITS:
        raise ValueError(f"load_recordings: time_unit must be one of {sorted(_TIME_UNITS)}, got {time_unit!r}")
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"recordings: folder {folder} does not exist")
    groups = _groups(folder)

    wanted: dict[Path, list[str]] = {}  # every file checked before any is read
    for _, files in groups:
        for file in files:
            names = _names(file)
            chosen = list(columns) if columns is not None else [name for name in names if name != time]
            missing = [name for name in [*chosen, *([time] if time is not None else [])] if name not in names]
            if missing:
                hint = " (files without times: time=None and rate=Hz)" if missing == [time] else ""
                raise DemoError(f"recording {file}: no column(s) {missing}{hint}; its columns: {', '.join(names)}")
            if not chosen:
                raise DemoError(f"recording {file}: no position columns besides the time '{time}'")
            wanted[file] = chosen

    sets = []
    for group, files in groups:
        demos = []
        for file in files:
            table = _table(file, wanted[file] + ([time] if time is not None else []), time)
            x = np.column_stack([table[name].reshape(len(table[name]), -1) for name in wanted[file]])
            if time is not None:  # the first stamp subtracted before the float conversion (epoch ns keep their digits)
                t = table[time].reshape(-1)
                t = (t - t[0]).astype(np.float64) * _TIME_UNITS[time_unit] if t.size else t.astype(np.float64)
            else:
                t = np.arange(x.shape[0]) / float(rate)
            try:
                demos.append(Demo(t=t, x=x, label=f"{group}/{file.stem}"))
            except DemoError as error:
                raise DemoError(f"recording {file}: {str(error).split(': ', 1)[1]}") from None
        sets.append(DemoSet(tuple(demos), name=group, meta={
            "source": "recordings", "folder": str(folder), "columns": list(wanted[files[0]]),
            "time": time if time is not None else f"{float(rate):g} Hz", "unit": "as recorded",
            "sources": [str(file) for file in files],
        }))
    return sets
