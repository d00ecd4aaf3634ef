"""The metrics rows the report reads: values per demo, every pipeline scored against the same reference sets, the
T2 reading as a Hydra choice, and the T3 section built from them."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import MissingConfigException
from scipy.spatial.distance import directed_hausdorff
from tslearn.metrics import dtw as tslearn_dtw

from lfd.align import Euclidean
from lfd.cli import conf_dir
from lfd.demos import DemoSet
from lfd.pipeline import AlignmentMetrics, NoResample, SpatialResample
from lfd.report import write_report
from lfd.report.claims import T3_ORDER
from lfd.sampling import sample_set


@pytest.fixture(scope="module")
def arcs() -> DemoSet:
    """Three replays of a quarter circle with different timing laws, one with a pause."""
    rng = np.random.default_rng(4)
    xs = []
    for power in (0.6, 1.0, 1.8):
        u = np.linspace(0.0, 1.0, 300) ** power
        u = np.concatenate([u[:100], np.full(40, u[100]), u[100:]])  # a pause
        xs.append(np.column_stack([np.cos(1.5 * u), np.sin(1.5 * u)]) + rng.normal(0, 1e-4, (len(u), 2)))
    return DemoSet.from_arrays(xs, name="arc")


def _hausdorff(a, b):
    return max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])


def test_rows_hold_every_demo_value_and_score_against_the_recordings_and_their_ss_samples(arcs):
    sampled = SpatialResample(0.02)(arcs)
    alignment = Euclidean(n_points=80).fit(sampled)
    stage = AlignmentMetrics(references=["recordings", "ss"], ss_delta=0.05, ss_tolerance_factor=1e-2, n_points=200)
    row = stage(alignment, sampled)
    per_demo = json.loads(row["per_demo"])
    barycenter = alignment.barycenter
    # against the recordings as loaded (not the SS samples the aligner saw): scipy and tslearn as oracles
    assert per_demo["hausdorff_recordings"] == pytest.approx([_hausdorff(barycenter, d.x) for d in arcs])
    assert per_demo["dtw_recordings"] == pytest.approx([tslearn_dtw(barycenter, d.x) for d in arcs])
    assert per_demo["dtw_squared_recordings"] == pytest.approx([tslearn_dtw(barycenter, d.x) ** 2 for d in arcs])
    reference = sample_set(arcs, 0.05, 5e-4)
    assert per_demo["hausdorff_ss"] == pytest.approx([_hausdorff(barycenter, d.x) for d in reference])
    assert per_demo["dtw_ss"] == pytest.approx([tslearn_dtw(barycenter, d.x) for d in reference])
    # one value per demo for every metric, and the row's columns are their means
    assert {len(values) for values in per_demo.values()} == {3}
    for metric in ("rho", "entropy", "sncsd", "l2", "hausdorff_ss", "dtw_recordings"):
        assert row[metric] == pytest.approx(np.mean(per_demo[metric]))


def test_the_same_reference_set_for_a_time_and_an_arc_length_pipeline(arcs):
    stage = AlignmentMetrics(references=["recordings"], n_points=None)
    in_time = NoResample()(arcs)
    sampled = SpatialResample(0.02)(arcs)
    time_row = stage(Euclidean(n_points=80).fit(in_time), in_time)
    arc_alignment = Euclidean(n_points=80).fit(sampled)
    arc_row = stage(arc_alignment, sampled)
    assert time_row["hausdorff_recordings"] == pytest.approx(time_row["hausdorff"])  # time: the demos are the recordings
    expected = np.mean([_hausdorff(arc_alignment.barycenter, demo.x) for demo in arcs])
    assert arc_row["hausdorff_recordings"] == pytest.approx(expected)
    assert arc_row["hausdorff_recordings"] != pytest.approx(arc_row["hausdorff"])  # not the SS samples


def test_an_ss_reference_without_a_step_is_refused():
    with pytest.raises(ValueError, match="needs ss_delta"):
        AlignmentMetrics(references=["ss"])
    with pytest.raises(ValueError, match="choose from"):
        AlignmentMetrics(references=["raw"])


def _compose(overrides):
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return compose("config", overrides=overrides)


def test_t2_reads_the_26_single_pattern_shapes_by_default_and_refuses_an_unknown_reading():
    shapes = _compose(["experiment=t2"]).dataset.shapes
    assert len(shapes) == 26 and not any(name.startswith("Multi_Models") for name in shapes)
    assert _compose(["experiment=t2", "t2_reading=all_shapes"]).dataset.shapes is None
    with pytest.raises(MissingConfigException) as refused:
        _compose(["experiment=t2", "t2_reading=shape_means"])
    assert "Available options in 't2_reading'" in str(refused.value)
    assert "all_shapes" in str(refused.value) and "paper" in str(refused.value)


def test_t3_experiments_score_against_both_reference_sets_with_the_authors_gamma():
    for experiment, own in (("t3", ["own"]), ("t3_synthetic", [])):
        alignment = _compose([f"experiment={experiment}"]).metrics.alignment
        assert list(alignment.references) == ["recordings", "ss", *own]
        assert alignment.ss_tolerance_factor == pytest.approx(1e-2)


def test_t2_inputs_per_method_in_the_paper_reading_and_one_for_all_in_the_common_one():
    def points(*overrides):
        return _compose(["experiment=t2", *overrides]).resample.n_points
    assert points("align=gmr_paper", "resample=ss") == 1000
    assert points("align=dba", "resample=time") == 1000
    assert points("align=gmr_paper", "resample=time") == 200
    assert points("align=dba", "resample=ss") is None
    assert points("align=dtwgi", "resample=time") == 200
    assert points("align=gmr_paper", "resample=ss", "t2_inputs=common") is None
    assert points("align=dba", "resample=time", "t2_inputs=common") == 200
    assert _compose(["align=gmr_paper", "resample=ss"]).resample.n_points is None  # outside T2: as configured


def test_the_own_reference_is_the_set_each_pipeline_built_its_barycenter_from(arcs):
    from tslearn.metrics import dtw_path

    from lfd.align import GMR, DTAN
    from lfd.align.gmr import PAPER
    from lfd.pipeline.measure import processed_set

    stage = AlignmentMetrics(references=["recordings", "own"], n_points=200)
    # TIME/GMR: the recordings as the aligner saw them
    time_gmr = GMR(**{**PAPER, "phase": "time"}).fit(arcs)
    assert [d.x.tolist() for d in processed_set(time_gmr, arcs)] == [d.x.tolist() for d in arcs]
    # DTW/GMR: each recording's sample at every step of its DTW path onto demo 0 (tslearn's path)
    dtw_gmr = GMR(**{**PAPER, "phase": "dtw"}).fit(arcs)
    own = processed_set(dtw_gmr, arcs)
    for demo, carried in zip(arcs, own, strict=True):
        path = np.asarray(dtw_path(demo.x, arcs[0].x)[0])
        np.testing.assert_array_equal(carried.x, demo.x[path[:, 0]])
    row = stage(dtw_gmr, arcs)
    per_demo = json.loads(row["per_demo"])
    assert per_demo["dtw_own"] == pytest.approx([tslearn_dtw(dtw_gmr.barycenter, d.x) for d in own])
    assert per_demo["hausdorff_own"] == pytest.approx([_hausdorff(dtw_gmr.barycenter, d.x) for d in own])
    # SS/DTAN: the demos as DTAN warped them (here 64 points), whose mean is the barycenter
    sampled = SpatialResample(0.02)(arcs)
    dtan = DTAN(n_points=64, epochs=1, progress=False).fit(sampled)
    own = np.stack([d.x for d in processed_set(dtan, sampled)])
    assert own.shape == (3, 64, arcs[0].x.shape[1])
    np.testing.assert_allclose(own.mean(axis=0), dtan.barycenter, rtol=0, atol=1e-12)
    prepared = dtan.learned["prepared"]  # the warped curves are the prepared ones read at the learned warps
    for curve, source, warp in zip(own, prepared, dtan.learned["warps"], strict=True):
        grid = np.linspace(0.0, 1.0, len(source))
        expected = np.stack([np.interp(warp, grid, source[:, k]) for k in range(source.shape[1])], axis=1)
        np.testing.assert_allclose(curve, expected, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="'own' reference set needs the alignment"):
        stage.reference_sets(arcs)


def _t3_rows(hausdorff: dict[str, float], dtw: dict[str, float], references=("recordings", "ss")) -> pd.DataFrame:
    rows = []
    for label in T3_ORDER:
        per_demo = {}
        for reference in references:
            per_demo[f"hausdorff_{reference}"] = [hausdorff[label] * f for f in (0.9, 1.0, 1.1)]
            per_demo[f"dtw_{reference}"] = [dtw[label] * f for f in (0.9, 1.0, 1.1)]
        row = {"experiment": "t3", "label": label, "group": "17", "error": "", "run": label.replace("/", "_"),
               "per_demo": json.dumps(per_demo), **{key: float(np.mean(v)) for key, v in per_demo.items()}}
        rows.append(row)
    return pd.DataFrame(rows)


def test_t3_section_states_each_order_separately_and_writes_its_comparison(tmp_path):
    rows = _t3_rows({"TIME/GMR": 0.024, "DTW/GMR": 0.021, "SS/GMR": 0.020, "SS/DTAN": 0.009},
                    {"TIME/GMR": 1.3, "DTW/GMR": 0.5, "SS/GMR": 0.9, "SS/DTAN": 0.06})
    rows.to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    assert "T3 order on hausdorff_recordings: TIME/GMR > DTW/GMR > SS/GMR > SS/DTAN: **kept**" in text
    assert "T3 order on dtw_recordings: TIME/GMR > DTW/GMR > SS/GMR > SS/DTAN: **not kept**" in text
    assert "2.4 ± 0.2 (paper 2.4 ± 0.81)" in text  # d_H in 1e-2, std over the demos
    assert (tmp_path / "figures" / "t3_boxes.png").exists()
    table = pd.read_csv(tmp_path / "t3_paper_comparison.csv", keep_default_na=False)
    assert set(table["domain"]) == {"recordings", "ss"}
    row = table[(table["method"] == "TIME/GMR") & (table["domain"] == "recordings") & (table["metric"] == "hausdorff")]
    assert row["mean"].item() == pytest.approx(2.4) and row["paper_mean"].item() == 2.4
    assert str(row["within_tolerance"].item()) == "True"


def test_t3_paper_reading_is_shown_beside_the_same_reference_one_with_its_d_dtw_ratios(tmp_path):
    """Each pipeline against its own processed set: a column 'reading', and d_DTW over TIME/GMR's beside the paper's
    (1.34, 0.96, 0.09, 0.06 in its Table III: ratios 1, 0.716, 0.0672, 0.0448)."""
    rows = _t3_rows({"TIME/GMR": 0.024, "DTW/GMR": 0.021, "SS/GMR": 0.020, "SS/DTAN": 0.009},
                    {"TIME/GMR": 1.0, "DTW/GMR": 0.9, "SS/GMR": 0.05, "SS/DTAN": 0.1},
                    references=("recordings", "own"))
    rows.to_csv(tmp_path / "metrics.csv", index=False)
    text = write_report(tmp_path).read_text()
    table = pd.read_csv(tmp_path / "t3_paper_comparison.csv", keep_default_na=False)
    assert list(table.columns[:2]) == ["reading", "method"]
    assert set(zip(table["reading"], table["domain"], strict=True)) == {("same reference", "recordings"),
                                                                         ("paper", "own")}
    dtw = table[(table["reading"] == "paper") & (table["metric"] == "dtw")].set_index("method")
    assert dtw["ratio_to_time_gmr"].to_dict() == pytest.approx({"TIME/GMR": 1.0, "DTW/GMR": 0.9, "SS/GMR": 0.05,
                                                                "SS/DTAN": 0.1})
    assert dtw["paper_ratio_to_time_gmr"].to_dict() == pytest.approx(
        {"TIME/GMR": 1.0, "DTW/GMR": 0.96 / 1.34, "SS/GMR": 0.09 / 1.34, "SS/DTAN": 0.06 / 1.34})
    # within 1.5: TIME/GMR, DTW/GMR (x1.26), SS/GMR (x0.74); not SS/DTAN (x2.23)
    assert "within a factor 1.5 of the paper's for 3 of 4 pipelines" in text
    assert "SS/DTAN 0.1 (paper 0.0448, x2.23) ✗" in text
    assert "**The paper's reading** (not a fair comparison, no verdict)" in text
    assert "T3 order on dtw_own" not in text  # the verdicts stay on the same reference sets
