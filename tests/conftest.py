"""Shared fixtures: the AutoLab data from shared/, offline Hugging Face, a non-interactive matplotlib."""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

AUTOLAB_ROOT = Path(os.environ.get("LFD_TEST_AUTOLAB", Path(__file__).resolve().parents[2] / "shared/datasets/autolab"))


@pytest.fixture(scope="session")
def autolab_root() -> Path:
    """The folder holding ``Panda_CoManipulation_Data/17/symbol_data.mat`` (shared/, beside the repository)."""
    if not (AUTOLAB_ROOT / "Panda_CoManipulation_Data").is_dir():
        pytest.fail(f"AutoLab test data not found at {AUTOLAB_ROOT}; set LFD_TEST_AUTOLAB to its folder")
    return AUTOLAB_ROOT


@pytest.fixture(scope="session")
def autolab_recordings(autolab_root) -> list[np.ndarray]:
    """The six position recordings of symbol 17, each (T_i, 3) in metres."""
    from scipy.io import loadmat

    data = loadmat(autolab_root / "Panda_CoManipulation_Data/17/symbol_data.mat")["symbol_data"]
    return [np.asarray(data[0, i]["pos"], dtype=float).T for i in range(data.shape[1])]
