"""LeRobot re-export keeps what its features mean: the action and environment-state modes are stored in
meta/info.json, read back, and names that no longer fit are replaced. Oracles: numpy's gradient and the next state of
the written positions, lerobot's own writer for the foreign dataset, and lerobot's merge_datasets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lfd.lerobot import export_lerobot, load_lerobot
from lfd.demos import DemoSet
from test_lerobot import lerobot_dataset


def _features(root):
    return json.loads((root / "meta" / "info.json").read_text())["features"]


def _actions(root):
    import pyarrow.parquet as pq

    table = pq.read_table(next((root / "data").rglob("*.parquet")), columns=["episode_index", "action"])
    return np.asarray(table.column("action").to_pylist())


@pytest.fixture(scope="module")
def demos():
    t = np.arange(40) / 10.0
    xs = [np.column_stack([np.sin(t + phase), np.cos(2 * t)]) for phase in (0.0, 0.3)]
    return DemoSet.from_arrays(xs, [t, t], name="wave", meta={"unit": "m"})


def test_modes_are_stored_and_a_default_re_export_keeps_them(demos, tmp_path):
    first = export_lerobot(demos, tmp_path / "velocity", action="velocity", environment_state="time")
    features = _features(first)
    assert features["action"]["info"] == {"unit": "m/s", "mode": "velocity"}
    assert features["observation.environment_state"]["info"] == {"mode": "time"}
    (read,) = load_lerobot(first)
    assert read.meta["modes"] == {"action": "velocity", "observation.environment_state": "time"}

    again = export_lerobot(read, tmp_path / "again")  # the defaults: the dataset's own action
    assert _features(again)["action"]["names"] == ["velocity.x", "velocity.y"]
    assert _features(again)["action"]["info"]["mode"] == "velocity"
    state = np.concatenate([demo.x for demo in read])
    expected = np.concatenate([np.gradient(demo.x, demo.t, axis=0) for demo in read])
    np.testing.assert_allclose(_actions(again), expected, rtol=1e-5, atol=1e-5)
    assert state.shape == expected.shape

    from lerobot.datasets.dataset_tools import merge_datasets
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    same = export_lerobot(read, tmp_path / "same", environment_state="time")  # the same meanings: merges
    merged = merge_datasets([LeRobotDataset("lfd/velocity", root=first), LeRobotDataset("lfd/same", root=same)],
                            "lfd/merged", output_dir=tmp_path / "merged")
    assert merged.num_episodes == 2 * len(read)

    positions = export_lerobot(read, tmp_path / "positions", action="position")  # another mode: other names
    assert _features(positions)["action"]["names"] == ["position.x", "position.y"]
    assert _features(positions)["action"]["info"]["mode"] == "position"
    expected = np.concatenate([np.concatenate([demo.x[1:], demo.x[-1:]]) for demo in read])
    np.testing.assert_allclose(_actions(positions), expected, rtol=0, atol=1e-6)


def test_a_foreign_action_is_renamed_and_never_merged_with_the_original(tmp_path):
    """A dataset whose action is the commanded target (here: the current state), not lfd's next state."""
    from lerobot.datasets.dataset_tools import merge_datasets
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    joints = ["j1", "j2", "j3"]
    features = {"observation.state": {"dtype": "float32", "shape": (3,), "names": joints},
                "action": {"dtype": "float32", "shape": (3,), "names": [f"{joint}.target" for joint in joints]}}
    rng = np.random.default_rng(1)
    paths = [np.cumsum(rng.normal(size=(20, 3)), axis=0).astype(np.float32) for _ in range(2)]
    original = lerobot_dataset(tmp_path / "foreign", features,
                               [[{"observation.state": row, "action": row, "task": "reach"} for row in path]
                                for path in paths])
    (read,) = load_lerobot(original)
    assert read.meta["modes"] == {"action": None, "observation.environment_state": None}
    again = export_lerobot(read, tmp_path / "again")
    assert _features(again)["action"]["names"] == ["position.j1", "position.j2", "position.j3"]
    assert _features(again)["observation.state"]["names"] == joints
    with pytest.raises(ValueError, match="Same features is expected"):
        merge_datasets([LeRobotDataset("test/foreign", root=original), LeRobotDataset("lfd/again", root=again)],
                       "test/merged", output_dir=tmp_path / "merged")
