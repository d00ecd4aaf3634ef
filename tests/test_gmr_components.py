"""GMR's n_components means the number fitted; "auto" is BIC's choice; the paper's mixture is a named preset."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf
from sklearn.mixture import GaussianMixture

from lfd.align import GMR, Euclidean
from lfd.align.gmr import AUTO_COMPONENTS, AUTO_ROWS, PAPER
from lfd.cli import conf_dir
from lfd.demos import Demo, DemoError, DemoSet
from lfd.pipeline import instantiate
from lfd.pipeline.instantiate import ConfigError


def _compose(overrides: list[str]):
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return compose("config", overrides=overrides)


def _loops(n_demos: int = 3, n: int = 120, noise: float = 1e-3, seed: int = 0) -> DemoSet:
    """Noisy circles of radius 0.1 m from (0.1, 0), each on its own time grid."""
    rng = np.random.default_rng(seed)
    demos = []
    for k in range(n_demos):
        angle = np.linspace(0.0, 2.0 * np.pi, n + 7 * k)
        x = 0.1 * np.column_stack([np.cos(angle), np.sin(angle)]) + noise * rng.standard_normal((len(angle), 2))
        demos.append(Demo(t=np.linspace(0.0, 2.0, len(angle)), x=x, label=f"loop/{k}"))
    return DemoSet(tuple(demos), name="loop")


def _rows(demos: DemoSet) -> np.ndarray:
    """[normalized time, x] of every demo, stacked: the rows a time-phase GMR fits."""
    return np.concatenate([np.column_stack([(d.t - d.t[0]) / (d.t[-1] - d.t[0]), d.x]) for d in demos])


def test_align_n_components_15_fits_15_components():
    """`lfd align.n_components=15`: a mixture of exactly 15 components, scikit-learn's GaussianMixture(15) itself."""
    config = _compose(["align=gmr", "align.n_components=15", "align.phase=time"])
    demos = _loops()
    alignment = instantiate(config.align, key="align").fit(demos)
    reference = GaussianMixture(n_components=15, covariance_type="full", init_params="kmeans", max_iter=150,
                                random_state=0).fit(_rows(demos))
    assert alignment.learned["n_components"] == 15
    assert alignment.learned["weights"].shape == (15,) and np.all(alignment.learned["weights"] > 1e-3)
    np.testing.assert_allclose(alignment.learned["means"], reference.means_, rtol=0, atol=1e-10)
    np.testing.assert_allclose(alignment.learned["weights"], reference.weights_, rtol=0, atol=1e-10)


def test_auto_is_the_count_of_least_bic():
    demos = _loops(n=500)  # 1521 rows: BIC on every second one (at most AUTO_ROWS)
    alignment = GMR(phase="time").fit(demos)
    rows = _rows(demos)[::2]
    assert len(rows) <= AUTO_ROWS < 2 * len(rows)
    bic = {k: GaussianMixture(n_components=k, covariance_type="full", init_params="kmeans", max_iter=150,
                              random_state=0).fit(rows).bic(rows) for k in AUTO_COMPONENTS}
    assert alignment.learned["n_components"] == min(bic, key=bic.get)
    assert alignment.learned["bic"] == pytest.approx(bic, rel=1e-12)


def test_keep_endpoints_gives_the_demos_mean_start_and_goal():
    demos = _loops()
    alignment = GMR(phase="time", n_components=4, keep_endpoints=True).fit(demos)
    np.testing.assert_allclose(alignment.barycenter[0], np.mean([d.x[0] for d in demos], axis=0), atol=1e-12)
    np.testing.assert_allclose(alignment.barycenter[-1], np.mean([d.x[-1] for d in demos], axis=0), atol=1e-12)
    free = GMR(phase="time", n_components=4, keep_endpoints=False).fit(demos)
    assert np.linalg.norm(free.barycenter[0] - alignment.barycenter[0]) > 1e-3  # GMR alone misses the start


def test_the_paper_preset_is_what_every_reproduction_uses():
    """The paper's GMR (Sec. IV-C; the authors' ss_gmr.py): BayesianGaussianMixture, 5 components, prior 0.01."""
    paper = {"mixture": "bayesian", "n_components": 5, "weight_concentration_prior": 0.01, "keep_endpoints": False}
    for pipeline in ("ss_gmr", "time_gmr", "dtw_gmr", "dtw_gmr_average", "ss_optimal_gmr", "ss_pose_gmr"):
        node = OmegaConf.to_container(_compose([f"pipeline={pipeline}"]).align)
        assert {key: node[key] for key in paper} == paper, pipeline
    t2 = _compose(["experiment=t2", "align=gmr_paper"]).align
    assert {key: t2[key] for key in paper} == paper
    assert {key: PAPER[key] for key in ("mixture", "n_components", "weight_concentration_prior")} == {
        key: paper[key] for key in ("mixture", "n_components", "weight_concentration_prior")}


@pytest.mark.parametrize("value", [0, -3, 2.5, True, "many"])
def test_n_components_below_one_or_not_a_count_is_refused_naming_the_key(value):
    with pytest.raises(ValueError, match=r"^n_components=.*: must be an integer >= 1 or 'auto'$"):
        GMR(n_components=value)
    config = _compose(["align=gmr"]).align
    config.n_components = value
    with pytest.raises(ConfigError) as refused:
        instantiate(config, key="align")
    assert str(refused.value).startswith("align.n_components=") and "\n" not in str(refused.value)


def test_more_components_than_points_is_refused_naming_the_key():
    demos = _loops(n_demos=2, n=30)
    n_rows = sum(d.n_samples for d in demos)
    with pytest.raises(DemoError, match=rf"^gmr: n_components={n_rows + 1}: more than the {n_rows} points"):
        GMR(phase="time", n_components=n_rows + 1).fit(demos)


def test_a_demo_drawn_backwards_is_named_in_a_warning(caplog):
    demos = list(_loops(n_demos=4, noise=5e-4))
    curve = np.column_stack([np.linspace(0.0, 0.2, 150), 0.05 * np.sin(np.linspace(0.0, 3.0, 150))])
    open_demos = [Demo(t=np.linspace(0, 1, 150), x=curve + 1e-4 * k, label=f"wave/{k}") for k in range(4)]
    open_demos[2] = Demo(t=open_demos[2].t, x=open_demos[2].x[::-1].copy(), label="wave/2")
    with caplog.at_level(logging.WARNING, logger="lfd"):
        Euclidean().fit(DemoSet(tuple(open_demos), name="wave"))
    assert len(caplog.records) == 1 and "'wave/2'" in caplog.text and "wave/1" not in caplog.text
    caplog.clear()
    demos[1] = Demo(t=demos[1].t, x=demos[1].x[::-1].copy(), label="loop/1")  # the circle drawn clockwise
    with caplog.at_level(logging.WARNING, logger="lfd"):
        Euclidean().fit(DemoSet(tuple(demos), name="loop"))
    assert "'loop/1'" in caplog.text and "loop/0" not in caplog.text


def test_demos_that_agree_in_direction_give_no_warning(caplog):
    """Closed loops, and a path that goes out and comes back on itself, drawn the same way: no warning."""
    s = np.linspace(0.0, 1.0, 200)
    out_back = np.column_stack([0.1 * (1.0 - np.abs(2.0 * s - 1.0)), np.zeros_like(s)])
    back = DemoSet(tuple(Demo(t=s, x=out_back + 1e-3 * np.random.default_rng(k).standard_normal((200, 2)),
                              label=f"back/{k}") for k in range(3)), name="back")
    with caplog.at_level(logging.WARNING, logger="lfd"):
        Euclidean().fit(_loops(noise=2e-3))
        Euclidean().fit(back)
    assert caplog.text == ""
