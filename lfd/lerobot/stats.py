"""Exact statistics of an exported dataset, where lerobot averages per-episode quantiles.

``meta/stats.json`` as lerobot writes it (its ``write_stats``), over all frames of the data tables: min, max, mean,
std (population), count and lerobot's quantile keys ``q01`` ... ``q99``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

__all__ = ["write_exact_stats"]

_NUMERIC = ("float16", "float32", "float64", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "bool")


def write_exact_stats(root: Path, features: Mapping[str, dict]) -> None:
    """Rewrite ``meta/stats.json`` with statistics over all frames of each numeric feature.

    min, max, mean, std (population), count and lerobot's quantile keys (``q01`` ... ``q99``, linear interpolation,
    ``numpy.quantile``), each a list over the feature's dimensions, as lerobot writes them.

    Parameters
    ----------
    root : Path
        The finalized dataset's folder (its ``data/*/*.parquet`` tables are read).
    features : mapping of str to dict
        The dataset's features, lerobot's own (``timestamp``, ``frame_index``, ...) included; the numeric ones get
        statistics.
    """
    import pyarrow.parquet as pq
    from lerobot.datasets.compute_stats import DEFAULT_QUANTILES
    from lerobot.datasets.io_utils import write_stats

    keys = [key for key, feature in features.items() if feature["dtype"] in _NUMERIC]
    tables = [pq.read_table(path, columns=keys) for path in sorted((root / "data").glob("*/*.parquet"))]
    stats = {}
    for key in keys:
        values = np.concatenate([_numeric_column(table.column(key)) for table in tables])
        quantiles = np.quantile(values, DEFAULT_QUANTILES, axis=0)
        stats[key] = {"min": values.min(axis=0), "max": values.max(axis=0), "mean": values.mean(axis=0),
                      "std": values.std(axis=0), "count": np.array([len(values)]),
                      **{f"q{round(q * 100):02d}": quantile for q, quantile in zip(DEFAULT_QUANTILES, quantiles)}}
    write_stats(stats, root)


def _numeric_column(column) -> np.ndarray:
    """A parquet column of scalars or fixed-length lists as float64 (n_frames, size)."""
    column = column.combine_chunks()
    flat = column.flatten() if hasattr(column, "flatten") else column
    return np.asarray(flat, dtype=np.float64).reshape(len(column), -1)

