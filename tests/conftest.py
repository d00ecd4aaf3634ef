"""Shared fixtures: AutoLab symbol 17 (the copy shipped in lfd), offline Hugging Face, a non-interactive matplotlib."""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("LFD_REPORT_STRICT", "1")  # a report section that raises fails the tests (lfd.report.markdown)

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

# The suite's property tests are derandomized: the same examples on every machine, so a counterexample stored in one
# machine's database cannot turn CI red. The randomized search is a separate run:
# `HYPOTHESIS_PROFILE=explore bash scripts/test.sh` (README, Testing).
settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", derandomize=False, max_examples=500)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture(scope="session")
def autolab_root() -> Path:
    """The folder holding ``Panda_CoManipulation_Data/17/symbol_data.mat``: the copy shipped inside lfd."""
    from lfd.datasets.autolab import SHIPPED_AUTOLAB_ROOT

    if not (SHIPPED_AUTOLAB_ROOT / "Panda_CoManipulation_Data/17/symbol_data.mat").is_file():
        pytest.fail(f"AutoLab symbol 17 not found at {SHIPPED_AUTOLAB_ROOT}: it ships with lfd (lfd/datasets/data/autolab)")
    return SHIPPED_AUTOLAB_ROOT


@pytest.fixture(scope="session")
def autolab_recordings(autolab_root) -> list[np.ndarray]:
    """The six position recordings of symbol 17, each (T_i, 3) in metres."""
    from scipy.io import loadmat

    data = loadmat(autolab_root / "Panda_CoManipulation_Data/17/symbol_data.mat")["symbol_data"]
    return [np.asarray(data[0, i]["pos"], dtype=float).T for i in range(data.shape[1])]
