"""Folders of recordings (CSV, .npz, Parquet), one file per demonstration, one group per sub-folder.

Oracle: the arrays the test writes with pandas and numpy themselves.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from lfd.datasets import load_recordings
from lfd.demos import DemoError
from lfd.pipeline import LoadRecordings


def _path(n: int, phase: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.sort(np.random.default_rng(n).uniform(0.0, 2.0, n))
    return t, np.column_stack([np.cos(t + phase), np.sin(t + phase), 0.1 * t])


@pytest.fixture()
def skills(tmp_path):
    """skills/pour: 2 CSV (t in s, extra column), skills/wipe: 2 .npz (pos (n, 3), t in ms), skills/lift: Parquet."""
    written = {}
    (tmp_path / "pour").mkdir()
    for k, n in enumerate((40, 55)):
        t, x = _path(n, k)
        pd.DataFrame({"t": t, "x": x[:, 0], "y": x[:, 1], "z": x[:, 2], "gripper": 1.0}).to_csv(
            tmp_path / "pour" / f"demo{k}.csv", index=False)
        written[f"pour/demo{k}"] = (t - t[0], x)
    (tmp_path / "wipe").mkdir()
    for k, n in enumerate((30, 35)):
        t, x = _path(n, 2 + k)
        np.savez(tmp_path / "wipe" / f"demo{k}.npz", t=t * 1e3, pos=x)
        written[f"wipe/demo{k}"] = (t - t[0], x)
    (tmp_path / "lift").mkdir()
    t, x = _path(25, 5)
    pd.DataFrame({"t": t, "x": x[:, 0], "y": x[:, 1], "z": x[:, 2]}).to_parquet(tmp_path / "lift" / "only.parquet")
    written["lift/only"] = (t - t[0], x)
    return tmp_path, written


def _check(sets, written):
    for demos in sets:
        for demo, source in zip(demos, demos.meta["sources"], strict=True):
            t, x = written[demo.label]
            assert source.endswith(demo.label.split("/")[1] + source[source.rfind("."):])
            np.testing.assert_allclose(demo.t, t, rtol=0, atol=1e-12)
            np.testing.assert_array_equal(demo.x, x)


def test_csv_and_parquet_by_column_names(skills):
    folder, written = skills
    with pytest.raises(DemoError, match=r"pour/demo0.csv: no column\(s\) \['w'\]; its columns: t, x, y, z, gripper"):
        load_recordings(folder / "pour", columns=["x", "y", "w"])
    with pytest.raises(DemoError, match=r"demo0.npz: no column\(s\) \['x', 'y', 'z'\]; its columns: t, pos"):
        load_recordings(folder, columns=["x", "y", "z"])
    (folder / "wipe" / "demo0.npz").unlink()
    (folder / "wipe" / "demo1.npz").unlink()
    (folder / "wipe").rmdir()
    sets = load_recordings(folder, columns=["x", "y", "z"])
    assert [s.name for s in sets] == ["lift", "pour"] and [len(s) for s in sets] == [1, 2]
    _check(sets, written)
    assert sets[1].meta["columns"] == ["x", "y", "z"]
    default = load_recordings(folder / "pour")  # files directly in the folder: one group, every column but t
    assert default[0].name == "pour" and default[0].n_dims == 4


def test_npz_arrays_with_times_in_milliseconds(skills):
    folder, written = skills
    sets = load_recordings(folder / "wipe", columns=["pos"], time_unit="ms")
    _check(sets, written)
    stage = LoadRecordings(str(folder / "wipe"), columns=["pos"], time="t", time_unit="ms")
    _check(stage(), written)


def test_sampling_rate_when_there_is_no_time_column(tmp_path):
    x = np.random.default_rng(0).normal(size=(20, 2)).cumsum(axis=0)
    pd.DataFrame({"a": x[:, 0], "b": x[:, 1]}).to_csv(tmp_path / "one.csv", index=False)
    demos = load_recordings(tmp_path, time=None, rate=50)[0]
    np.testing.assert_allclose(demos[0].t, np.arange(20) / 50)  # closed form: n / rate
    np.testing.assert_array_equal(demos[0].x, x)
    with pytest.raises(DemoError, match=r"one.csv: no column\(s\) \['t'\] \(files without times: time=None and "
                                        r"rate=Hz\); its columns: a, b"):
        load_recordings(tmp_path)
    with pytest.raises(ValueError, match="either a time column"):
        load_recordings(tmp_path, time="t", rate=50)


def test_bad_folders_and_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere does not exist"):
        load_recordings(tmp_path / "nowhere")
    (tmp_path / "notes.txt").write_text("nothing to read")
    with pytest.raises(DemoError, match=r"holds no \.csv, \.npz, \.parquet files"):
        load_recordings(tmp_path)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        LoadRecordings(str(tmp_path / "nowhere"))
    with pytest.raises(ValueError, match="name the folder, dataset.folder="):
        LoadRecordings()()
    t = np.linspace(0, 1, 10)
    pd.DataFrame({"t": t[::-1], "x": t}).to_csv(tmp_path / "backwards.csv", index=False)
    with pytest.raises(DemoError, match=r"recording .*backwards.csv: times are not non-decreasing"):
        load_recordings(tmp_path)
    (tmp_path / "backwards.csv").unlink()
    pd.DataFrame({"t": t, "x": ["a"] * 10}).to_csv(tmp_path / "words.csv", index=False)
    with pytest.raises(DemoError, match=r"words.csv: column 'x' is not numeric"):
        load_recordings(tmp_path)


def test_lfd_export_recordings(skills, tmp_path):
    """``lfd-export recordings FOLDER OUT`` after spatial sampling: one episode per file, every group a task."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from lfd.lerobot.command import export_main

    folder, _ = skills
    target = tmp_path / "out"
    export_main(["recordings", str(folder / "pour"), str(target), "--columns", "x", "y", "z", "--ss", "0.05",
                 "--timing", "constant", "--speed", "0.5", "--fps", "50"])
    dataset = LeRobotDataset("lfd/out", root=target, video_backend="pyav")
    assert dataset.meta.total_episodes == 2 and list(dataset.meta.tasks.index) == ["pour"]
