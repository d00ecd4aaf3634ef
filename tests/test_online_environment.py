"""The run-time environment state (lfd.lerobot.environment) against the exported column, and a closed loop of a stock
LeRobot ACT policy fed that state. Oracle of the replay: the column lerobot's reader returns from the export's
files; of the closed loop: a brute-force projection onto every segment of the skill (numpy, the skill does not cross
itself) and the distance to its last point."""

import os

os.environ["HF_HUB_OFFLINE"] = "1"

import logging
import sys

import numpy as np
import pytest

import lfd
from lfd.datasets import load_lasa
from lfd.lerobot import RuntimeEnvironmentState, export_lerobot
from lfd.online.environment import PhasePolicy
from lfd.retime import retime_set

FPS = 20


@pytest.fixture(scope="module")
def angle():
    """LASA Angle, spatially sampled (0.05) and re-timed at 20 Hz."""
    return retime_set(lfd.sample_set(load_lasa(["Angle"])[0], 0.05), FPS)


def _column(root, repo_id):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    table = LeRobotDataset(repo_id, root=root, video_backend="pyav").hf_dataset.with_format("numpy")[:]
    episodes = np.asarray(table["episode_index"])
    column = np.asarray(table["observation.environment_state"])
    return {int(index): column[episodes == index] for index in np.unique(episodes)}


@pytest.mark.parametrize("kind", ["arc_length", "time"])
def test_replaying_an_exported_episode_gives_the_exported_column(angle, tmp_path, kind):
    target = export_lerobot(angle, tmp_path / kind, environment_state=kind)
    exported = _column(target, f"lfd/{kind}")
    for index, demo in enumerate(angle):
        runtime = RuntimeEnvironmentState(demo, kind=kind)
        replayed = np.array([runtime(demo.x[i], demo.t[i] - demo.t[0]) for i in range(demo.n_samples)])
        assert replayed.dtype == exported[index].dtype == np.float32
        assert np.array_equal(replayed, exported[index]), f"episode {index}"


def _brute_force(path, s, x, low=-np.inf, high=np.inf):
    """The arc length of the point closest to x on the segments whose arc lengths meet [low, high], by numpy over
    all of them (the estimator's definition: the window around the last estimate)."""
    seg = np.diff(path, axis=0)
    u = np.clip(np.einsum("ij,ij->i", x - path[:-1], seg) / np.einsum("ij,ij->i", seg, seg), 0.0, 1.0)
    distance = np.linalg.norm(path[:-1] + u[:, None] * seg - x, axis=1)
    distance[(s[1:] < low) | (s[:-1] > high)] = np.inf
    best = int(np.argmin(distance))
    return (1 - u[best]) * s[best] + u[best] * s[best + 1]


@pytest.fixture(scope="module")
def act(angle, tmp_path_factory):
    """A stock ACT policy trained for 2 steps on the export of Angle with its barycenter (tiny networks, CPU)."""
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors
    from lerobot.scripts import lerobot_train

    from lfd.align import Euclidean
    from lfd.lerobot import barycenter_demo

    barycenter = barycenter_demo(angle, Euclidean(), FPS)
    root = export_lerobot(angle, tmp_path_factory.mktemp("act") / "angle", environment_state="arc_length",
                          barycenters={angle.name: barycenter})
    output = tmp_path_factory.mktemp("act") / "train"
    arguments = ["--dataset.repo_id=lfd/angle", f"--dataset.root={root}", "--policy.type=act", "--policy.device=cpu",
                 "--policy.push_to_hub=false", "--policy.dim_model=32", "--policy.n_heads=2",
                 "--policy.dim_feedforward=64", "--policy.n_decoder_layers=1", "--policy.latent_dim=8",
                 "--policy.chunk_size=4", "--policy.n_action_steps=2", "--steps=2", "--batch_size=4",
                 "--num_workers=0", "--save_freq=2", "--log_freq=1", "--wandb.enable=false", f"--output_dir={output}"]
    root_logger = logging.getLogger()
    handlers, level, argv = root_logger.handlers[:], root_logger.level, sys.argv
    sys.argv = ["lerobot-train", *arguments]
    try:
        lerobot_train.main()
    finally:
        sys.argv = argv
        root_logger.handlers[:] = handlers
        root_logger.setLevel(level)
    checkpoint = output / "checkpoints" / "last" / "pretrained_model"
    policy = get_policy_class("act").from_pretrained(checkpoint)
    policy.eval()
    preprocess, postprocess = make_pre_post_processors(policy.config, pretrained_path=str(checkpoint))
    return policy, preprocess, postprocess, barycenter


def test_closed_loop_act_rollout_is_fed_the_run_time_state(act):
    policy, preprocess, postprocess, barycenter = act
    runtime = RuntimeEnvironmentState(barycenter)
    controller = PhasePolicy(policy, runtime, preprocess, postprocess, fps=FPS)
    length = barycenter.s[-1] - barycenter.s[0]
    x = barycenter.x[0] + np.array([0.02, -0.01])  # a start off the path
    expected_s = _brute_force(barycenter.x, barycenter.s, x)  # the first step searches the whole skill
    for _ in range(12):
        action = controller.select_action(x)
        fed = controller.last_observation["observation.environment_state"].numpy()
        np.testing.assert_allclose(fed, [(expected_s - barycenter.s[0]) / length,
                                         np.linalg.norm(barycenter.x[-1] - x)], rtol=1e-6, atol=1e-7)
        assert action.shape == (2,) and np.all(np.isfinite(action))
        step = action - x  # the point robot moves toward the action (the next position), at most 0.05 a step
        x = x + step * min(1.0, 0.05 / max(np.linalg.norm(step), 1e-12))
        expected_s = _brute_force(barycenter.x, barycenter.s, x, expected_s - 0.1 * length, expected_s + 0.1 * length)
    assert controller.step == 12
