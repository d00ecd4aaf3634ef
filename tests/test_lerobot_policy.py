"""A stock LeRobot policy trains on an lfd export: lerobot's training entry point (``lerobot-train``'s
``lerobot.scripts.lerobot_train:main``, with its command-line arguments) trains ACT and Diffusion on the CPU, offline,
for a few steps; then the saved checkpoint is loaded and ``select_action`` runs on a frame of the dataset."""

import os

os.environ["HF_HUB_OFFLINE"] = "1"  # before lerobot / huggingface_hub are imported: never go to the network

import logging
import sys

import numpy as np
import pytest
import torch

import lfd
from lfd.datasets import load_lasa
from lfd.lerobot import export_lerobot
from lfd.retime import retime_set

# Small networks and few steps: the test shows that lerobot's own entry point accepts the export, not a good policy.
POLICIES = {
    "act": ["--policy.dim_model=32", "--policy.n_heads=2", "--policy.dim_feedforward=64", "--policy.n_decoder_layers=1",
            "--policy.latent_dim=8", "--policy.chunk_size=8", "--policy.n_action_steps=8"],
    "diffusion": ["--policy.down_dims=[64,128]", "--policy.horizon=8", "--policy.n_action_steps=4",
                  "--policy.num_inference_steps=4", "--policy.diffusion_step_embed_dim=32"],
}


@pytest.fixture(scope="module")
def skill(tmp_path_factory):
    """LASA Angle, spatially sampled and re-timed at 20 Hz, with its arc-length environment state."""
    sets = [retime_set(lfd.sample_set(demos, 0.05), 20) for demos in load_lasa(["Angle"])]
    return export_lerobot(sets, tmp_path_factory.mktemp("policy") / "angle", environment_state="arc_length")


@pytest.mark.parametrize("policy", sorted(POLICIES))
def test_lerobot_train_accepts_the_export(skill, tmp_path, monkeypatch, policy):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors

    from lerobot.scripts import lerobot_train

    output = tmp_path / "train"
    arguments = ["--dataset.repo_id=lfd/angle", f"--dataset.root={skill}", f"--policy.type={policy}",
                 "--policy.device=cpu", "--policy.push_to_hub=false", *POLICIES[policy], "--steps=2", "--batch_size=4",
                 "--num_workers=0", "--save_freq=2", "--log_freq=1", "--wandb.enable=false", f"--output_dir={output}"]
    monkeypatch.setattr(sys, "argv", ["lerobot-train", *arguments])
    monkeypatch.setenv("WANDB_MODE", "disabled")
    root_logger = logging.getLogger()
    handlers, level = root_logger.handlers[:], root_logger.level
    try:
        lerobot_train.main()  # what the ``lerobot-train`` console script runs, in this process (imports paid once)
    finally:  # lerobot's init_logging replaced the root logger's handlers
        root_logger.handlers[:] = handlers
        root_logger.setLevel(level)
    assert (output / "checkpoints" / "000002").is_dir()  # 2 steps, then lerobot saved its checkpoint

    checkpoint = output / "checkpoints" / "last" / "pretrained_model"
    trained = get_policy_class(policy).from_pretrained(checkpoint)
    trained.eval()
    preprocess, postprocess = make_pre_post_processors(trained.config, pretrained_path=str(checkpoint))
    frame = LeRobotDataset("lfd/angle", root=skill, video_backend="pyav")[10]
    observation = {key: frame[key] for key in ("observation.state", "observation.environment_state")}
    with torch.no_grad():
        action = postprocess(trained.select_action(preprocess(observation)))
    assert tuple(action.shape) == (1, 2) and np.all(np.isfinite(action.numpy()))
