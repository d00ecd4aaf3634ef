"""The exported environment state in both of its modes, on episodes where the two phases differ.

The episodes speed up along a straight line: the position at frame i is u(t) = c t^2 along one direction, so the arc
length is s = u and the arc-length phase s / S = (t / T)^2, while the time phase is t / T. Oracles: these closed
forms, and the distance to the last position written by numpy; the dataset is read back with lerobot's own reader.
"""

from __future__ import annotations

import os

os.environ.setdefault("HF_HUB_OFFLINE", "1")  # before lerobot / huggingface_hub are imported

import numpy as np
import pytest

from lfd.lerobot import export_lerobot
from lfd.demos import Demo, DemoSet

FPS = 20


def _accelerating(n_frames: int, label: str) -> tuple[Demo, np.ndarray]:
    t = np.arange(n_frames) / FPS
    u = 0.5 * t**2
    direction = np.array([0.6, -0.8, 0.0])
    return Demo(t=t, x=u[:, None] * direction, s=u, label=label), u


@pytest.fixture(scope="module")
def episodes():
    pairs = [_accelerating(n, f"demo{n}") for n in (25, 31)]
    return DemoSet(tuple(demo for demo, _ in pairs), name="push"), [u for _, u in pairs]


@pytest.mark.parametrize("mode", ["time", "arc_length"])
def test_environment_state_holds_the_phase_of_its_mode_and_the_distance_to_the_goal(episodes, mode, tmp_path):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    demos, arcs = episodes
    target = export_lerobot(demos, tmp_path / mode, environment_state=mode)
    dataset = LeRobotDataset(f"lfd/{mode}", root=target, video_backend="pyav")
    names = dataset.meta.features["observation.environment_state"]["names"]
    assert names == [f"{mode}_phase", "distance_to_goal"]
    table = dataset.hf_dataset.with_format("numpy")[:]
    state, episode = np.asarray(table["observation.environment_state"]), np.asarray(table["episode_index"])
    for index, (demo, u) in enumerate(zip(demos, arcs, strict=True)):
        rows = state[episode == index]
        frames = np.arange(demo.n_samples)
        time_phase = frames / frames[-1]
        arc_phase = u / u[-1]
        expected = time_phase if mode == "time" else arc_phase
        np.testing.assert_allclose(rows[:, 0], expected, rtol=0, atol=1e-6)
        assert np.abs(time_phase - arc_phase).max() > 0.2  # the two modes differ by far more than the tolerance
        np.testing.assert_allclose(rows[:, 1], np.linalg.norm(demo.x[-1] - demo.x, axis=1), rtol=0, atol=1e-6)
