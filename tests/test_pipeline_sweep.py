"""A tiny multirun sweep with the joblib launcher, end to end, and its report."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from lfd.cli import report_main


def test_tiny_joblib_sweep_runs_and_reports(tmp_path, capsys):
    sweep = tmp_path / "sweep"
    arguments = [
        "-m", "dataset=synthetic", "dataset.n_sets=2", "dataset.n_demos=3", "dataset.n_samples=300",
        "resample=ss", "resample.delta=0.01", "align=euclidean,gmr", "align.n_points=60", "runner.threads=1",
        "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={sweep}",
    ]
    command = Path(sys.executable).with_name("lfd")  # the installed command, as a user runs it
    done = subprocess.run([str(command), *arguments], cwd=tmp_path, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ))
    assert done.returncode == 0, done.stderr[-3000:]
    assert "interrupted" not in done.stderr  # the sweep's workers, stopped at its end, are not the command
    for job in ("0", "1"):
        assert (sweep / job / ".hydra" / "config.yaml").exists()
        table = pd.read_csv(sweep / job / "metrics.csv", keep_default_na=False)
        assert len(table) == 2 and (table["error"] == "").all(), table["error"].tolist()
        assert {"truth_hausdorff", "hausdorff", "rho"} <= set(table.columns)
    with pytest.raises(SystemExit) as report:  # lfd-report in this process: what it writes is what is checked
        report_main([str(sweep)])
    assert report.value.code == 0, capsys.readouterr().err[-3000:]
    text = (sweep / "report.md").read_text()
    assert "SS/EUCLIDEAN" in text and "SS/GMR" in text
    assert (sweep / "figures").is_dir() and any((sweep / "figures").glob("*.png"))
    again = subprocess.run([sys.executable, "-c", "from lfd.cli import main; main()", *arguments], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)
    assert again.returncode != 0 and "never overwritten" in again.stderr
