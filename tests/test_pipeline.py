"""The runner: stages chained over groups, failures recorded per group, outputs never overwritten, bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from PIL import Image

from lfd.align import Euclidean, GMR
from lfd.demos import DemoSet
from lfd.metrics import hausdorff
from lfd.pipeline import (
    LoadAutolab,
    OutputExists,
    Pipeline,
    SpatialResample,
    TimeResample,
)


def _circle_groups() -> list[DemoSet]:
    """Two groups of quarter circles replayed with different timing laws; a third one that SS cannot sample."""
    rng = np.random.default_rng(0)
    groups = []
    for name, radius in (("small", 0.5), ("large", 1.0)):
        xs, ts = [], []
        for _ in range(4):
            u = np.linspace(0.0, 1.0, 300) ** rng.uniform(0.5, 2.0)  # the same arc, another timing law
            angle = 0.5 * np.pi * u
            xs.append(np.column_stack([radius * np.cos(angle), radius * np.sin(angle)]))
            ts.append(np.linspace(0, 1, 300))
        groups.append(DemoSet.from_arrays(xs, ts, name=name))
    still = [np.zeros((50, 2)), np.zeros((60, 2))]
    groups.append(DemoSet.from_arrays(still, name="still"))
    return groups


def _max_hausdorff(alignment, demos):
    return {"max_hausdorff": max(hausdorff(demo.x, alignment.barycenter) for demo in demos)}


def test_runner_chains_stages_and_records_a_failing_group(tmp_path):
    pipeline = Pipeline(
        load=_circle_groups, resample=SpatialResample(0.01), align=Euclidean(), metrics=[_max_hausdorff],
        tags={"experiment": "unit"}, progress=False,
    )
    results = pipeline.run(tmp_path)
    rows = {result.row["group"]: result.row for result in results}
    assert list(rows) == ["small", "large", "still"]
    for name in ("small", "large"):
        assert rows[name]["error"] == ""
        assert rows[name]["label"] == "SS/EUCLIDEAN" and rows[name]["domain"] == "arc_length"
        assert rows[name]["experiment"] == "unit"
        # arc length removes the timing: the barycenter lies on the circle, within the SS chord error
        assert rows[name]["max_hausdorff"] < 0.02
    assert "still" in rows and rows["still"]["error"], "a demo without motion must fail in its own row"
    table = pd.read_csv(tmp_path / "metrics.csv", keep_default_na=False)
    assert list(table["group"]) == ["small", "large", "still"]
    assert (tmp_path / "groups" / "small.npz").exists()
    with Image.open(tmp_path / "figures" / "barycenters.png") as image:  # a PNG that PIL reads, with curves on it
        assert image.format == "PNG" and min(np.asarray(image.convert("L")).ravel()) < 128


def test_a_run_without_figures_writes_the_same_tables_and_no_figure(tmp_path):
    kwargs = dict(load=lambda: _circle_groups()[:2], resample=SpatialResample(0.01), align=Euclidean(), progress=False)
    Pipeline(**kwargs).run(tmp_path / "drawn")
    Pipeline(**kwargs, figures=False).run(tmp_path / "bare")
    assert (tmp_path / "drawn" / "figures" / "barycenters.png").is_file()
    assert not (tmp_path / "bare" / "figures" / "barycenters.png").exists()
    states = [json.loads((tmp_path / where / "run.json").read_text()) for where in ("drawn", "bare")]
    assert [state["state"] for state in states] == ["complete", "complete"]
    assert [sorted(state["files"]) for state in states] == [sorted(states[0]["files"])] * 2  # the same group files
    drawn, bare = (pd.read_csv(tmp_path / where / "metrics.csv") for where in ("drawn", "bare"))
    timed = [column for column in drawn.columns if column.startswith("seconds")]
    pd.testing.assert_frame_equal(drawn.drop(columns=timed), bare.drop(columns=timed))
    for group in ("small", "large"):
        with np.load(tmp_path / "drawn" / "groups" / f"{group}.npz") as a, \
                np.load(tmp_path / "bare" / "groups" / f"{group}.npz") as b:
            assert sorted(a) == sorted(b) and all(np.array_equal(a[key], b[key]) for key in a)


def test_groups_run_in_parallel_processes_with_the_same_result(tmp_path):
    kwargs = dict(load=lambda: _circle_groups()[:2], resample=TimeResample(50), align=GMR(n_components=3),
                  metrics=[_max_hausdorff], progress=False)
    serial = [result.row["max_hausdorff"] for result in Pipeline(**kwargs).run()]
    parallel = [result.row["max_hausdorff"] for result in Pipeline(**kwargs, n_jobs=2, threads=1).run()]
    assert serial == pytest.approx(parallel, rel=1e-9)


def test_an_output_folder_holding_a_run_is_never_overwritten(tmp_path):
    pipeline = Pipeline(load=lambda: _circle_groups()[:1], resample=SpatialResample(0.01), align=Euclidean(),
                        progress=False)
    pipeline.run(tmp_path)
    before = (tmp_path / "metrics.csv").read_bytes()
    with pytest.raises(OutputExists, match="never overwritten"):
        pipeline.run(tmp_path)
    assert (tmp_path / "metrics.csv").read_bytes() == before


def test_missing_dataset_root_stops_before_any_work(tmp_path):
    from lfd.datasets import DatasetNotFoundError

    missing = tmp_path / "no-such-folder"
    with pytest.raises(DatasetNotFoundError, match=str(missing)):
        LoadAutolab(root=str(missing))


def _lfd(*arguments, cwd, env=None):
    return subprocess.run(
        [sys.executable, "-c", "from lfd.cli import main; main()", *arguments],
        cwd=cwd, capture_output=True, text=True, timeout=300, env={**os.environ, **(env or {})},
    )


def test_unknown_stage_name_lists_the_choices(tmp_path):
    done = _lfd("align=eucledian", cwd=tmp_path)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "align=eucledian: no such align in conf/align/; did you mean 'align=euclidean'?" in done.stderr
    assert "(options: dba, " in done.stderr and "euclidean" in done.stderr


def test_misspelt_key_names_the_keys_there_are(tmp_path):
    done = _lfd("align=gmr", "align.n_component=3", cwd=tmp_path)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "'align' has no key 'n_component'; did you mean 'align.n_components'?" in done.stderr


def test_cli_missing_autolab_root_says_where_to_get_it(tmp_path):
    done = _lfd("dataset=autolab", f"dataset.root={tmp_path / 'nowhere'}", f"hydra.run.dir={tmp_path / 'run'}",
                cwd=tmp_path)
    assert done.returncode != 0
    assert "AutoLab" in done.stderr and str(tmp_path / "nowhere") in done.stderr
    assert not (tmp_path / "run" / "metrics.csv").exists()


def test_run_times_measure_every_method_side_by_side_on_the_chosen_coordinates():
    from lfd.datasets import make_comanipulation
    from lfd.pipeline import RunTimes

    demos = make_comanipulation(n_demos=3, seed=0, n_samples=300)
    row = RunTimes(deltas=[0.01], min_seconds=0.0, dims=[0])(None, demos)
    assert row["signal_dims"] == 1.0 and row["samples_mean"] == pytest.approx(np.mean(demos.lengths))
    # (no check of ratio_dtw: it is DTW's time over itself) every method timed, each ratio finite
    for name in ("dtw", "cdtw", "fastdtw", "ss_0.01"):
        assert row[f"seconds_{name}"] > 0.0 and np.isfinite(row[f"ratio_{name}"])
    # on one coordinate FastDTW's own |a - b| is the Euclidean distance: same cost as with scipy's euclidean
    from fastdtw import fastdtw
    from scipy.spatial.distance import euclidean

    a, b = np.array(demos[0].x[:, :1]), np.array(demos[1].x[:, :1])  # writable, as RunTimes passes them (the
    # compiled fastdtw refuses the read-only arrays a DemoSet holds)
    fast = RunTimes(dims=[0]).methods()["fastdtw"]
    assert fast(None, a, b)[0] == pytest.approx(fastdtw(a, b, radius=1, dist=euclidean)[0], rel=1e-12)
