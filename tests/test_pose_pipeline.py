"""Pose skills through the pipeline and the report: ss_pose, orientation metrics, the saved arrays, the verdict.

Oracles: scipy's ``Rotation`` (brute-force angles between every pair) for the metrics; hand-made tables for the
verdict, whose answers are counted by hand.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from lfd.align import GMR
from lfd.pipeline import LoadSynthetic, OrientationMetrics, Pipeline, SpatialResample
from lfd.report import write_report
from lfd.report.sections.pose import angle_verdict

LAM = 0.1


@pytest.fixture(scope="module")
def pose_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("pose") / "run"
    load = LoadSynthetic(n_sets=2, n_demos=3, n_samples=300, orientation="sweep")
    results = Pipeline(load=load, resample=SpatialResample(0.01, lam=LAM), align=GMR(),
                       metrics=[OrientationMetrics(LAM)], tags={"experiment": "pose"}, progress=False).run(out)
    return out, results


def _pairwise(a, b):
    return np.array([(Rotation.from_quat(a[i]).inv() * Rotation.from_quat(b)).magnitude() for i in range(len(a))])


def test_pose_pipeline_rows_and_arrays(pose_run):
    out, results = pose_run
    result = results[0]
    assert result.row["error"] == "" and result.row["resample"] == "ss_pose"
    angles = _pairwise(result.alignment.barycenter_q, result.raw.truth_q)
    assert result.row["truth_angle_hausdorff"] == pytest.approx(max(angles.min(0).max(), angles.min(1).max()), abs=1e-9)
    mean = 0.5 * (angles.min(0).mean() + angles.min(1).mean())
    assert result.row["truth_angle_mean"] == pytest.approx(mean, abs=1e-9)
    if angles.min(0).max() >= angles.min(1).max():  # attained from the truth's side: at that truth sample
        assert result.row["truth_angle_worst_at"] == pytest.approx(np.argmax(angles.min(0)) / (angles.shape[1] - 1))
    per_demo = [_pairwise(result.alignment.barycenter_q, demo.q) for demo in result.demos]
    assert result.row["angle_hausdorff"] == pytest.approx(
        np.mean([max(a.min(0).max(), a.min(1).max()) for a in per_demo]), abs=1e-9)
    with np.load(out / "groups" / f"{result.row['group']}.npz") as arrays:
        assert arrays["raw_q"].shape == (sum(result.raw.lengths), 4)
        np.testing.assert_array_equal(arrays["barycenter_q"], result.alignment.barycenter_q)
        np.testing.assert_array_equal(arrays["truth_q"], result.raw.truth_q)


def test_report_has_the_pose_section_and_figure(pose_run, tmp_path):
    out, _ = pose_run
    text = write_report(out, out=tmp_path).read_text()
    assert "## Pose skills" in text and "angle d_H to truth (rad)" in text
    # one pipeline only: the claim needs TIME/GMR and SS/GMR on 10 seeds, and says so
    assert "**not testable here**: 0 group(s) with both SS/GMR and TIME/GMR rows; 10 are needed" in text
    assert (tmp_path / "figures" / "pose_frames.png").stat().st_size > 10_000


def _table(better: list[float], than: list[float], metric: str = "truth_angle_hausdorff") -> pd.DataFrame:
    rows = [{"label": "SS/GMR", "group": f"g{i}", "error": "", metric: value} for i, value in enumerate(better)]
    rows += [{"label": "TIME/GMR", "group": f"g{i}", "error": "", metric: value} for i, value in enumerate(than)]
    return pd.DataFrame(rows)


def test_verdict_counts_seeds_from_the_rows():
    kept = angle_verdict(_table([0.1] * 9 + [0.3], [0.2] * 10))
    assert (kept["verdict"], kept["wins"], kept["losses"]) == ("kept", 9, [("g9", 0.3, 0.2)])
    tie = angle_verdict(_table([0.1] * 8 + [0.2, 0.3], [0.2] * 10))  # a tie is not "below"
    assert (tie["verdict"], tie["wins"]) == ("not kept", 8)
    few = angle_verdict(_table([0.1] * 5, [0.2] * 5))
    assert few["verdict"] == "not testable here" and "5 group(s)" in few["reason"]
    assert angle_verdict(_table([0.1] * 10, [0.2] * 10), metric="other")["verdict"] == "not testable here"
    failed = _table([0.1] * 10, [0.2] * 10)
    failed.loc[0, "error"] = "DemoError: broken"
    assert angle_verdict(failed)["verdict"] == "not testable here"
