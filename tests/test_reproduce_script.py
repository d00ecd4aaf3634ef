"""``scripts/reproduce.py`` runs every experiment's jobs through one pool of workers (its own queue in front of the
joblib launcher): its job folders must hold what ``lfd -m`` writes for the same sweep.

The oracle is ``lfd -m experiment=f7b`` itself (with the script's ``JOB_SETTINGS``: no figure per job), a real
process, run into another folder: every job's ``metrics.csv`` must be the same bytes, each folder complete, and the
script's ``wall_times.json`` must list every job once. The script ends without multiprocessing's warning of leaked
semaphores (tqdm's lock in the workers, once).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

from test_reliability_cli import _lfd

from lfd.report.runs import completeness

ROOT = Path(__file__).resolve().parents[1]


def _job_settings() -> list[str]:
    spec = importlib.util.spec_from_file_location("reproduce", ROOT / "scripts" / "reproduce.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return list(module.JOB_SETTINGS)


def test_the_pooled_reproduction_writes_what_lfd_m_writes(tmp_path):
    out = tmp_path / "reproduction"
    script = subprocess.run([sys.executable, str(ROOT / "scripts" / "reproduce.py"), str(out), "--only", "f7b"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=600,
                            env={**os.environ, "HF_HUB_OFFLINE": "1"})
    assert script.returncode == 0, script.stderr[-2000:]
    assert "leaked semaphore" not in script.stderr  # the resource tracker's warning when a worker's lock leaks
    direct = _lfd("-m", "experiment=f7b", *_job_settings(), f"hydra.sweep.dir={tmp_path / 'direct'}", cwd=tmp_path)
    assert direct.returncode == 0, direct.stderr[-2000:]

    jobs = sorted(path.name for path in (tmp_path / "direct").iterdir() if path.name.isdigit())
    assert jobs == ["0", "1"]
    assert sorted(path.name for path in (out / "f7b").iterdir() if path.name.isdigit()) == jobs
    pooled, alone = out / "f7b", tmp_path / "direct"
    for job in jobs:
        assert completeness(pooled / job).complete
        assert (pooled / job / "metrics.csv").read_bytes() == (alone / job / "metrics.csv").read_bytes()
        overrides = [(folder / job / ".hydra" / "overrides.yaml").read_text() for folder in (pooled, alone)]
        assert overrides[0] == overrides[1]
        assert not (pooled / job / "figures" / "barycenters.png").exists()  # runner.figures=false: the report draws
    timing = json.loads((out / "wall_times.json").read_text())
    assert sorted((job["folder"], job["job"]) for job in timing["jobs"]) == [("f7b", 0), ("f7b", 1)]
    assert (out / "report.md").is_file() and "f7b" in timing["walls"]
