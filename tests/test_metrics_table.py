"""A run's tables (``metrics.csv``, ``timings.csv``) are written without pandas, as pandas writes them.

The oracle is pandas itself: ``pandas.DataFrame(rows).to_csv(index=False)`` on the same rows, for rows of every kind
of value a row holds (numbers of Python and numpy types, NaN and infinities, booleans, None, text that needs quoting,
lists and dicts) and rows that lack some keys (a failed group's row), and on the rows of a real run with a failed
group.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
from hypothesis import example, given
from hypothesis import strategies as st

from lfd.demos import DemoSet
from lfd.pipeline import Pipeline, SpatialResample
from lfd.pipeline.runner import csv_text

KEYS = ["group", "n_demos", "rho", "error", "converged", "per_demo", "a,b", 'say "x"']

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)
VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.booleans().map(np.bool_),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.integers(min_value=-(2**31), max_value=2**31 - 1).map(np.int64),
    st.integers(min_value=-100, max_value=100).map(np.int32),
    FLOATS,
    FLOATS.map(np.float64),
    st.floats(width=32, allow_nan=False).map(np.float32),
    st.text(alphabet=st.sampled_from('ab ,"\n\r\t1.-é'), max_size=6),
    st.lists(st.integers(-3, 3), max_size=3),
    st.dictionaries(st.sampled_from(["k", "v"]), st.integers(0, 2), max_size=2),
)
ROWS = st.lists(st.dictionaries(st.sampled_from(KEYS), VALUES, min_size=1), min_size=1, max_size=5)


def _one_kind_columns(draw_values):
    return st.lists(st.fixed_dictionaries({"x": draw_values}), min_size=1, max_size=5)


@given(ROWS)
@example([{"rho": 0.5}, {"rho": float("nan")}, {"rho": np.float64("nan"), "group": "a"}])  # NaN: a gap
@example([{"rho": "x"}, {"rho": float("nan")}, {"rho": None}])  # gaps in text
@example([{"n_demos": 3}, {"n_demos": float("inf")}, {"n_demos": -0.0}, {"group": "g"}])
@example([{"converged": True}, {"converged": 1}, {"converged": 2.5}])  # booleans among numbers: text
def test_any_rows_are_written_as_pandas_writes_them(rows):
    assert csv_text(rows) == pd.DataFrame(rows).to_csv(index=False)


@given(st.one_of(
    _one_kind_columns(st.integers(-(2**62), 2**62)),
    _one_kind_columns(st.booleans()),
    _one_kind_columns(st.floats(width=32, allow_nan=False).map(np.float32)),
    _one_kind_columns(st.one_of(st.none(), st.integers(-5, 5), FLOATS)),
    _one_kind_columns(st.one_of(st.none(), st.booleans())),
))
def test_columns_of_one_kind_are_typed_as_pandas_types_them(rows):
    assert csv_text(rows) == pd.DataFrame(rows).to_csv(index=False)


def test_a_real_run_with_a_failed_group_writes_the_table_pandas_would(tmp_path):
    """A group too short for SS at this step fails: its row lacks the metrics, so pandas types those columns with
    gaps (n_demos stays whole: every row has it)."""
    rng = np.random.default_rng(0)
    arcs = [np.column_stack([np.cos(u), np.sin(u)]) for u in (np.sort(rng.uniform(0, 1, 60)) for _ in range(3))]
    good = DemoSet.from_arrays(arcs, name="arc")
    short = DemoSet.from_arrays([arc[:2] * 1e-6 for arc in arcs], name="dot")
    Pipeline(load=lambda: [good, short], resample=SpatialResample(0.05), align=None).run(tmp_path / "run")
    rows = [json.loads((tmp_path / "run" / "groups" / f"{name}.json").read_text())["row"] for name in ("arc", "dot")]
    assert rows[1].get("error") and set(rows[0]) != set(rows[1])
    table = (tmp_path / "run" / "metrics.csv").read_text()
    assert table == pd.DataFrame([{key: value for key, value in row.items() if not key.startswith("seconds_")}
                                  for row in rows]).to_csv(index=False)
