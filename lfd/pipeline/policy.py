"""Metrics stage: does the phase variable make a skill easier to imitate? A stock LeRobot ACT policy, closed loop.

:class:`PolicyRollout` takes a group's spatially sampled demos and its barycenter (the align stage's), re-times the
demos with their own timing (each demo's s(t): both phase variables see the same frames, states and actions) and
exports them with one ``environment_state`` (``phase="arc_length"``: s / S; ``"time"``: t / T). ACT trains on it with
lerobot's own entry point, then runs closed loop from every demo's start: a kinematic point robot goes to the
position the action gives, and :class:`lfd.online.environment.PhasePolicy` feeds it the environment state computed at
run time along the barycenter (arc length) or by the clock (time, over the demos' mean duration). Its row holds,
beside the rollouts' errors, the baselines that tell what an error means: the barycenter itself and the demos (to
the truth and to each other).

Reference: the true path where the set has one (synthetic data), else the demos. Success: the rollout ends within
``tolerance`` (data unit) of the goal (the true path's end, else the demos' mean end).
"""

from __future__ import annotations

import itertools
import logging
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from lfd._arguments import ArgumentError, positive
from lfd.demos import Demo, DemoSet

__all__ = ["ACT_OPTIONS", "PolicyRollout"]

#: A small ACT for a 2-D or 3-D path, replanning at every step.
ACT_OPTIONS = {"dim_model": 64, "n_heads": 4, "dim_feedforward": 256, "n_encoder_layers": 2, "n_decoder_layers": 1,
               "latent_dim": 16, "chunk_size": 10, "n_action_steps": 1, "optimizer_lr": 3e-4}


def _train(dataset: Path, output: Path, steps: int, batch_size: int, seed: int, options: dict) -> None:
    """ACT on ``dataset`` through lerobot's training entry point (``lerobot-train``), on the CPU."""
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("WANDB_MODE", "disabled")
    from lerobot.scripts import lerobot_train

    arguments = [f"--dataset.repo_id=lfd/{dataset.name}", f"--dataset.root={dataset}", "--policy.type=act",
                 "--policy.device=cpu", "--policy.push_to_hub=false",
                 *(f"--policy.{key}={value}" for key, value in options.items()), f"--steps={steps}",
                 f"--batch_size={batch_size}", "--num_workers=0", f"--save_freq={steps}", f"--log_freq={steps}",
                 "--wandb.enable=false", f"--seed={seed}", f"--output_dir={output}"]
    root_logger = logging.getLogger()
    handlers, level, argv = root_logger.handlers[:], root_logger.level, sys.argv
    sys.argv = ["lerobot-train", *arguments]
    try:
        lerobot_train.main()
    finally:  # lerobot's init_logging replaced the root logger's handlers
        sys.argv = argv
        root_logger.handlers[:] = handlers
        root_logger.setLevel(level)


def _success(end: np.ndarray, goal: np.ndarray, tolerance: float) -> float:
    return float(np.linalg.norm(end - goal) <= tolerance)


class PolicyRollout:
    """Train ACT on the group with one phase variable and roll it out closed loop (a metrics stage).

    Parameters
    ----------
    phase : {"arc_length", "time"}
        The environment state's phase variable (the only difference between the arms).
    fps : int
        The dataset's rate, Hz.
    steps, batch_size : int
        ACT training steps and batch size.
    seed : int
        lerobot's training seed.
    tolerance : float
        Success radius around the goal, data unit (m for synthetic data).
    rollout_factor : float
        A rollout lasts this many times the demos' mean number of frames.
    threads : int
        torch CPU threads.
    act : dict, optional
        ACT options over :data:`ACT_OPTIONS`.
    """

    name = "policy"

    def __init__(self, phase: str = "arc_length", fps: int = 30, steps: int = 300, batch_size: int = 16, seed: int = 0,
                 tolerance: float = 0.01, rollout_factor: float = 1.25, threads: int = 1,
                 act: dict | None = None) -> None:
        from lfd.lerobot import ENVIRONMENT_STATES

        if phase not in ENVIRONMENT_STATES:
            raise ArgumentError("phase", phase, f"must be one of {ENVIRONMENT_STATES}")
        self.phase, self.fps, self.steps, self.batch_size = phase, int(fps), int(steps), int(batch_size)
        self.seed, self.rollout_factor = int(seed), float(rollout_factor)
        self.tolerance = positive("tolerance", tolerance)
        self.threads = int(threads)
        self.act = {**ACT_OPTIONS, **dict(act or {})}

    def __call__(self, alignment, demos: DemoSet) -> dict[str, Any]:
        import torch
        from lerobot.policies.factory import get_policy_class, make_pre_post_processors

        from lfd.lerobot import RuntimeEnvironmentState, export_lerobot
        from lfd.metrics import hausdorff
        from lfd.online.environment import PhasePolicy
        from lfd.retime import retime_set

        if alignment is None or any(demo.s is None for demo in demos):
            raise ValueError("metrics.policy needs spatially sampled demos (resample=ss) and a barycenter (align=...)")
        torch.set_num_threads(self.threads)
        timed = retime_set(demos, self.fps)  # each demo's own timing law: the same frames for both phase variables
        duration = float(np.mean([demo.duration for demo in timed]))
        skill = Demo(t=np.linspace(0.0, duration, alignment.barycenter.shape[0]), x=alignment.barycenter,
                     label=f"{demos.name}/barycenter")
        reference = demos.truth if demos.truth is not None else None
        goal = reference[-1] if reference is not None else np.mean([demo.x[-1] for demo in demos], axis=0)
        n_steps = int(round(self.rollout_factor * np.mean(timed.lengths)))
        scratch = Path(tempfile.mkdtemp(prefix="lfd-policy-"))
        try:
            dataset = export_lerobot(timed, scratch / "skill", environment_state=self.phase)
            start = time.process_time()
            _train(dataset, scratch / "train", self.steps, self.batch_size, self.seed, self.act)
            train_seconds = time.process_time() - start
            checkpoint = scratch / "train" / "checkpoints" / "last" / "pretrained_model"
            policy = get_policy_class("act").from_pretrained(checkpoint)
            policy.eval()
            preprocess, postprocess = make_pre_post_processors(policy.config, pretrained_path=str(checkpoint))
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
        controller = PhasePolicy(policy, RuntimeEnvironmentState(skill, kind=self.phase), preprocess, postprocess,
                                 fps=self.fps)
        start, rollouts = time.process_time(), []
        for demo in demos:
            controller.reset()
            path = [np.asarray(demo.x[0], dtype=np.float64)]
            for _ in range(n_steps):
                path.append(controller.select_action(path[-1]))  # the point robot goes where the action says
            rollouts.append(np.stack(path))
        rollout_seconds = time.process_time() - start
        truth = reference if reference is not None else None
        row = {
            "policy_phase": self.phase,
            "policy_seed": self.seed,
            "policy_steps": self.steps,
            "policy_frames": int(sum(timed.lengths)),
            "policy_hausdorff_own_demo": float(np.mean([hausdorff(path, demo.x)
                                                        for path, demo in zip(rollouts, demos, strict=True)])),
            "policy_success": float(np.mean([_success(path[-1], goal, self.tolerance) for path in rollouts])),
            "barycenter_success": _success(alignment.barycenter[-1], goal, self.tolerance),
            "demos_success": float(np.mean([_success(demo.x[-1], goal, self.tolerance) for demo in demos])),
            "demo_to_demo_hausdorff": float(np.mean([hausdorff(a.x, b.x)
                                                     for a, b in itertools.combinations(demos, 2)])),
            "policy_train_seconds": train_seconds,
            "policy_rollout_seconds": rollout_seconds,
        }
        if truth is not None:
            row["policy_hausdorff_truth"] = float(np.mean([hausdorff(path, truth) for path in rollouts]))
            row["barycenter_hausdorff_truth"] = hausdorff(alignment.barycenter, truth)
            row["demos_hausdorff_truth"] = float(np.mean([hausdorff(demo.x, truth) for demo in demos]))
        return row
