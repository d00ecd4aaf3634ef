"""A run's files under kills, failing writes and damage: what a resume and a reader may trust.

Oracles from outside the runner: a real process SIGKILLed at random moments while it writes (the file must be one of
the payloads the test wrote, byte for byte), a write that raises after it started, and an undamaged run of the same
pipeline (its tables byte for byte, its arrays value for value), against which a resumed, damaged run is compared.
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from lfd.align import Euclidean
from lfd.demos import Demo, DemoSet
from lfd.pipeline import Pipeline
from lfd.pipeline.runner import write_atomic

GROUPS = ("a", "b", "c")
TABLES = ("metrics.csv", "timings.csv", "run.json")

# A writer that a test kills: it imports lfd once, then forks, round after round, a child that rewrites one file in a
# loop with lfd's write_atomic, alternating two payloads; the driver SIGKILLs the child after a random moment and
# reports what the file holds then.
_DRIVER = textwrap.dedent("""
    import json, os, random, signal, sys, time
    from lfd.pipeline.runner import write_atomic

    path, size, rounds, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    payloads = [bytes([ord("A") + k]) * size for k in range(2)]
    rng = random.Random(seed)
    seen = []
    for _ in range(rounds):
        write_atomic(path, payloads[0])
        child = os.fork()
        if child == 0:
            k = 1
            while True:
                write_atomic(path, payloads[k % 2])
                k += 1
        time.sleep(rng.uniform(0.002, 0.03))
        os.kill(child, signal.SIGKILL)
        os.waitpid(child, 0)
        with open(path, "rb") as handle:
            data = handle.read()
        seen.append({"size": len(data), "whole": data in payloads})
    print(json.dumps(seen))
""")


def test_a_writer_killed_at_random_moments_leaves_one_payload_whole(tmp_path):
    """12 SIGKILLs of a process rewriting a 4 MB file: each time the file is one of the two payloads, whole (a write
    in place, with no temporary file, leaves a cut file after most kills: 18 of 20 when this was written)."""
    size, rounds = 4 * 2**20, 12
    done = subprocess.run([sys.executable, "-c", _DRIVER, str(tmp_path / "big.bin"), str(size), str(rounds), "0"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    assert len(seen) == rounds
    broken = [state for state in seen if not state["whole"]]
    assert not broken, f"{len(broken)} of {rounds} kills left a partial file: {broken[:3]}"


def test_a_write_that_raises_after_it_started_leaves_the_old_file(tmp_path):
    """The text cannot be encoded (a lone surrogate): the write fails, and the old bytes are still there, whole."""
    target = tmp_path / "table.csv"
    target.write_bytes(b"group,rho\na,0.5\n")
    with pytest.raises(UnicodeEncodeError):
        write_atomic(target, "group,rho\na,\udc80\n")
    assert target.read_bytes() == b"group,rho\na,0.5\n"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["table.csv"]  # no temporary file left behind
    write_atomic(target, "group,rho\nb,0.25\n")  # and a good write replaces it
    assert target.read_bytes() == b"group,rho\nb,0.25\n"


# ---------------------------------------------------------------------------------------------------- resume


def _groups() -> list[DemoSet]:
    """Three tiny groups of two noisy arcs each (20 samples)."""
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 1.0, 20)
    sets = []
    for k, name in enumerate(GROUPS):
        demos = [Demo(t=t, x=np.column_stack([np.cos(t + k), np.sin(t + k)]) + 0.01 * rng.normal(size=(20, 2)),
                      label=f"{name}/{i}") for i in range(2)]
        sets.append(DemoSet(tuple(demos), name=name))
    return sets


def _pipeline() -> Pipeline:
    groups = _groups()
    return Pipeline(load=lambda: groups, align=Euclidean(n_points=12), progress=False)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An undamaged run: its folder."""
    folder = tmp_path_factory.mktemp("reference") / "run"
    _pipeline().run(folder)
    return folder


def _arrays(path) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(path.read_bytes())) as arrays:
        return dict(arrays)


def _copy(reference, target):
    import shutil

    shutil.copytree(reference, target)
    return target


def _untimed(row: dict) -> dict:
    return {key: value for key, value in row.items() if not key.startswith(("seconds_", "ratio_"))}


def _resumed_equals_reference(folder, reference, damaged=None):
    """Resume ``folder``: it must end as the undamaged run did; with ``damaged`` (a file cut short), it may instead
    refuse with a message naming that file."""
    try:
        results = _pipeline().run(folder, resume=True)
    except Exception as error:  # noqa: BLE001 - a refusal is allowed, if it names the damaged file
        if damaged is None:
            raise
        assert damaged.name in str(error), f"resume failed without naming {damaged.name}: {error!r}"
        return None
    assert (folder / "metrics.csv").read_bytes() == (reference / "metrics.csv").read_bytes()
    state = json.loads((folder / "run.json").read_text())
    assert state["state"] == "complete" and state["done"] == list(GROUPS) and state["rows"] == len(GROUPS)
    for group in GROUPS:
        got, expected = _arrays(folder / "groups" / f"{group}.npz"), _arrays(reference / "groups" / f"{group}.npz")
        assert sorted(got) == sorted(expected)
        for key in expected:
            np.testing.assert_array_equal(got[key], expected[key], err_msg=f"{group}.npz {key}")
        rows = [json.loads((where / "groups" / f"{group}.json").read_text())["row"] for where in (folder, reference)]
        assert [_untimed(row) for row in rows] == [_untimed(rows[1])] * 2
    assert (folder / "figures" / "barycenters.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return results


@pytest.mark.parametrize("suffix", [".npz", ".json"])
def test_a_deleted_group_file_makes_resume_run_that_group_again(tmp_path, reference, suffix):
    folder = _copy(reference, tmp_path / "run")
    (folder / "groups" / f"b{suffix}").unlink()
    results = _resumed_equals_reference(folder, reference)  # a group without its files is not done: it runs again
    assert [result.demos is None for result in results] == [True, False, True]


@pytest.mark.parametrize("suffix", [".npz", ".json"])
def test_a_truncated_group_file_is_run_again_or_named(tmp_path, reference, suffix):
    folder = _copy(reference, tmp_path / "run")
    damaged = folder / "groups" / f"b{suffix}"
    damaged.write_bytes(damaged.read_bytes()[: damaged.stat().st_size // 2])
    _resumed_equals_reference(folder, reference, damaged)


def test_a_group_row_edited_after_the_run_is_run_again_or_named(tmp_path, reference):
    """A valid row file with another value (as a hand edit leaves it): the resume must not carry that value on."""
    folder = _copy(reference, tmp_path / "run")
    damaged = folder / "groups" / "b.json"
    record = json.loads(damaged.read_text())
    record["row"]["points_mean"] = record["row"]["points_mean"] + 1.0
    damaged.write_text(json.dumps(record, indent=1) + "\n")
    _resumed_equals_reference(folder, reference, damaged)


@pytest.mark.parametrize("name", [*TABLES, "figures/barycenters.png"])
@pytest.mark.parametrize("damage", ["deleted", "truncated"])
def test_every_file_of_the_run_folder_is_rebuilt_by_resume_or_named(tmp_path, reference, name, damage):
    folder = _copy(reference, tmp_path / "run")
    damaged = folder / name
    if damage == "deleted":  # a file the run writes again: the resume rebuilds it
        damaged.unlink()
        _resumed_equals_reference(folder, reference)
    else:
        damaged.write_bytes(damaged.read_bytes()[: damaged.stat().st_size // 2])
        _resumed_equals_reference(folder, reference, damaged)


def test_run_json_of_a_complete_run_records_its_tables(reference):
    """Every field of the record, against the folder's own files (hashlib, pandas)."""
    import hashlib

    import pandas as pd

    state = json.loads((reference / "run.json").read_text())
    assert state["state"] == "complete" and state["groups"] == list(GROUPS) and state["done"] == list(GROUPS)
    assert state["failed"] == [] and state["rows"] == len(pd.read_csv(reference / "metrics.csv")) == len(GROUPS)
    for table in ("metrics", "timings"):
        digest = hashlib.sha256((reference / f"{table}.csv").read_bytes()).hexdigest()
        assert state[f"{table}_sha256"] == digest


class _Interrupt:
    """A metric that stops the run as Ctrl-C would at its ``n``-th group."""

    def __init__(self, n: int) -> None:
        self.n, self.seen = n, 0

    def __call__(self, alignment, demos):
        self.seen += 1
        if self.seen == self.n:
            raise KeyboardInterrupt
        return {}


def test_an_interrupted_run_records_running_with_the_groups_done_and_a_failed_one(tmp_path):
    """run.json's ``running`` state and its ``failed`` list, from rows the test knows: one group failed, one ran."""
    groups = _groups()
    bad = DemoSet((Demo(t=[0.0, 1.0], x=[[0.0, 0.0], [1.0, 1.0]], label="bad/0"),), name="bad")

    class FailsOnBad(Euclidean):
        def fit(self, demos):
            if demos.name == "bad":
                raise RuntimeError("this group cannot be aligned")
            return super().fit(demos)

    pipeline = Pipeline(load=lambda: [bad, *groups], align=FailsOnBad(n_points=12), metrics=[_Interrupt(2)],
                        progress=False)
    with pytest.raises(KeyboardInterrupt):
        pipeline.run(tmp_path / "cut")
    state = json.loads((tmp_path / "cut" / "run.json").read_text())
    assert state["state"] == "running" and state["groups"] == ["bad", *GROUPS]
    assert state["done"] == ["bad", "a"] and state["failed"] == ["bad"] and state["rows"] == 2

