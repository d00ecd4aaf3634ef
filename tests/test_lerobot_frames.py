"""Every frame of every LeRobot export, last frame included, read back with lerobot's own reader.

Oracles written here from the export's contract (lfd.lerobot.export's docstring, LeRobot v3.0): state is the
position; ``action="position"`` is the next position and the last frame its own; ``action="velocity"`` is the
central difference ``(x[i+1] - x[i-1]) / (t[i+1] - t[i-1])``, one-sided at both ends; ``timestamp = frame / fps``.
"""

from __future__ import annotations

import os

os.environ.setdefault("HF_HUB_OFFLINE", "1")  # before lerobot / huggingface_hub are imported

import numpy as np
import pytest

import lfd
from lfd.align import Euclidean
from lfd.datasets import make_comanipulation
from lfd.lerobot import barycenter_demo, export_lerobot
from lfd.retime import retime_set

FPS = 100


def _next_position(x: np.ndarray) -> np.ndarray:
    return np.array([x[i + 1] if i + 1 < len(x) else x[i] for i in range(len(x))])


def _central_difference(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    out = np.empty_like(x)
    for i in range(len(x)):
        lo, hi = max(i - 1, 0), min(i + 1, len(x) - 1)
        out[i] = (x[hi] - x[lo]) / (t[hi] - t[lo])
    return out


@pytest.fixture(scope="module")
def episodes():
    """Two groups re-timed at 100 Hz (arc length known) and one barycenter episode: (task, demo) in writing order."""
    sets = [retime_set(lfd.sample_set(make_comanipulation(n_demos=2, n_samples=300, seed=k), 0.01), FPS)
            for k in range(2)]
    sets = [demos.replace_demos(demos.demos, name=f"skill{k}") for k, demos in enumerate(sets)]
    sampled = lfd.sample_set(make_comanipulation(n_demos=2, n_samples=300, seed=0), 0.01)
    barycenter = barycenter_demo(sampled.replace_demos(sampled.demos, name="skill0"), Euclidean(n_points=50), FPS)
    order = [("skill0", demo) for demo in sets[0]] + [("skill0/barycenter", barycenter)]
    order += [("skill1", demo) for demo in sets[1]]
    return sets, {"skill0": barycenter}, order


@pytest.mark.parametrize("action", ["position", "velocity"])
def test_every_frame_of_the_export_is_what_was_written(action, episodes, tmp_path):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    sets, barycenters, order = episodes
    target = export_lerobot(sets, tmp_path / "export", action=action, barycenters=barycenters)
    dataset = LeRobotDataset(f"lfd/{target.name}", root=target, video_backend="pyav")
    assert dataset.fps == FPS and dataset.num_episodes == len(order)
    assert dataset.num_frames == sum(demo.n_samples for _, demo in order)
    table = dataset.hf_dataset.with_format("numpy")[:]
    np.testing.assert_array_equal(table["index"], np.arange(dataset.num_frames))
    tasks = {int(index): name for name, index in zip(dataset.meta.tasks.index, dataset.meta.tasks["task_index"],
                                                      strict=True)}
    start = 0
    for episode, (task, demo) in enumerate(order):
        rows = slice(start, start + demo.n_samples)
        start += demo.n_samples
        assert (table["episode_index"][rows] == episode).all()
        assert {tasks[int(i)] for i in table["task_index"][rows]} == {task}
        np.testing.assert_array_equal(table["frame_index"][rows], np.arange(demo.n_samples))
        np.testing.assert_allclose(table["timestamp"][rows], np.arange(demo.n_samples) / FPS, rtol=0, atol=1e-6)
        np.testing.assert_array_equal(table["observation.state"][rows], demo.x.astype(np.float32))
        np.testing.assert_array_equal(table["observation.arc_length"][rows].ravel(), demo.s.astype(np.float32))
        expected = _next_position(demo.x) if action == "position" else _central_difference(demo.t, demo.x)
        np.testing.assert_allclose(table["action"][rows], expected.astype(np.float32), rtol=1e-6, atol=1e-7)
        # the last frame through the item reader too: the frame most easily got wrong
        last = dataset[start - 1]
        assert int(last["frame_index"]) == demo.n_samples - 1 and last["task"] == task
        np.testing.assert_allclose(last["action"].numpy(), expected[-1].astype(np.float32), rtol=1e-6, atol=1e-7)
        np.testing.assert_array_equal(last["observation.state"].numpy(), demo.x[-1].astype(np.float32))
    assert start == len(table["index"])
