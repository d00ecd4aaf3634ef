"""Each method against its reference: tslearn's own functions, a known rigid map, a known curve."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from tslearn.barycenters import dtw_barycenter_averaging, euclidean_barycenter, softdtw_barycenter

import lfd
from lfd.align import DBA, DTWGI, GMR, Euclidean, SoftDTW, dtw_gi
from lfd.align._grid import common_grid
from lfd.align.gmr import PAPER, regress
from lfd.demos import Demo, DemoSet
from lfd.metrics import hausdorff


def _rotation(angle: float) -> np.ndarray:
    return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])


def _angle(rotation: np.ndarray) -> float:
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def _wave(tau: np.ndarray) -> np.ndarray:
    """A gentle open curve, x in [0, 1]."""
    return np.column_stack([tau, 0.25 * np.sin(np.pi * tau) + 0.1 * np.sin(2 * np.pi * tau)])


@pytest.fixture(scope="module")
def ragged() -> DemoSet:
    """Five demos of one path replayed with different timing laws (pauses included) and small noise."""
    rng = np.random.default_rng(3)
    xs, ts = [], []
    for k in range(5):
        n = 80 + 15 * k
        tau = np.linspace(0.0, 1.0, n) ** (0.7 + 0.2 * k)
        stop = rng.integers(10, n - 10)
        tau = np.concatenate([tau[:stop], np.full(12, tau[stop]), tau[stop:]])  # a pause
        xs.append(_wave(tau) + 0.003 * rng.standard_normal((len(tau), 2)))
        ts.append(np.arange(len(tau)) * 0.01)
    return DemoSet.from_arrays(xs, ts, name="wave")


@pytest.fixture(scope="module", params=["time", "arc_length"])
def domain_set(request, ragged) -> DemoSet:
    return ragged if request.param == "time" else lfd.sample_set(ragged, delta=0.02)


# --- tslearn wrappers equal tslearn ---------------------------------------------------------------------------------


def _uniform(demo: Demo, n_points: int) -> np.ndarray:
    """The demo at ``n_points`` uniform in its parameter (s after SS, else t), by np.interp: the test's own grid."""
    knots = demo.s if demo.s is not None else demo.t
    keep = np.concatenate([[True], np.diff(knots) > 0])
    grid = np.linspace(knots[0], knots[-1], n_points)
    return np.column_stack([np.interp(grid, knots[keep], column[keep]) for column in demo.x.T])


def test_euclidean_equals_tslearn(domain_set):
    alignment = Euclidean(n_points=90).fit(domain_set)
    series = np.stack([_uniform(demo, 90) for demo in domain_set])  # not common_grid: that is how EUC builds it
    np.testing.assert_allclose(alignment.barycenter, euclidean_barycenter(series), rtol=0, atol=1e-10)
    np.testing.assert_allclose(alignment.aligned, series, rtol=0, atol=1e-12)


def test_dba_equals_tslearn(domain_set):
    alignment = DBA().fit(domain_set)
    series = common_grid(domain_set)
    np.testing.assert_allclose(alignment.barycenter, dtw_barycenter_averaging(series), rtol=0, atol=1e-10)
    assert alignment.converged and alignment.learned["n_iter"] < 30
    assert np.all(np.diff(alignment.learned["cost"]) <= 1e-12)  # majorize-minimize never goes up


def test_softdtw_equals_tslearn(domain_set):
    alignment = SoftDTW(gamma=0.01, n_points=60).fit(domain_set)
    series = common_grid(domain_set, 60)
    np.testing.assert_allclose(alignment.barycenter, softdtw_barycenter(series, gamma=0.01), rtol=0, atol=1e-10)


def test_dtw_aligned_demos_follow_their_paths(ragged):
    alignment = DBA(n_points=70).fit(ragged)
    series = common_grid(ragged, 70)
    for path, aligned, x in zip(alignment.learned["paths"], alignment.aligned, series, strict=True):
        assert path[0].tolist() == [0, 0] and path[-1].tolist() == [69, 69]
        index = 35
        np.testing.assert_allclose(aligned[index], x[path[path[:, 0] == index, 1]].mean(axis=0))


def test_iteration_limit_is_flagged_and_logged_not_raised(ragged, caplog):
    for aligner in (DBA(max_iter=1), SoftDTW(gamma=0.01, max_iter=1), DTWGI(max_iter=1), GMR(max_iter=2)):
        caplog.clear()
        with caplog.at_level(logging.WARNING, logger="lfd.align.base"):
            alignment = aligner.fit(ragged)
        assert alignment.converged is False, aligner.name
        assert f"{aligner.name} did not converge" in caplog.text


# --- DTW-GI ---------------------------------------------------------------------------------------------------------


def test_dtw_gi_recovers_rotation_and_offset_through_pauses():
    tau = np.linspace(0.0, 1.0, 200)
    curve = _wave(tau)
    rng = np.random.default_rng(0)
    replay = np.sort(np.concatenate([np.arange(200), rng.integers(0, 200, 120)]))  # repeated samples: pauses
    angle, offset = 0.8, np.array([2.0, -1.5])
    moved = curve[replay] @ _rotation(angle).T + offset
    match = dtw_gi(curve, moved)
    assert match.converged and match.n_rounds > 1
    assert abs(_angle(match.rotation) + angle) < 1e-6
    np.testing.assert_allclose(match.apply(moved), curve[replay], atol=1e-9)
    assert match.cost < 1e-12


def test_dtw_gi_finds_a_mirror_only_when_allowed():
    curve = _wave(np.linspace(0.0, 1.0, 150))
    mirrored = curve * np.array([1.0, -1.0]) + 0.3
    improper = dtw_gi(curve, mirrored, reflections=True)
    assert np.linalg.det(improper.rotation) == pytest.approx(-1.0) and improper.cost < 1e-12
    proper = dtw_gi(curve, mirrored)
    assert np.linalg.det(proper.rotation) == pytest.approx(1.0) and proper.cost > 1e-3


def test_dtwgi_starts_from_the_euclidean_mean(domain_set):
    """The start is tslearn's Euclidean barycenter of the common grid (the reference code's ``_init_avg``).

    Oracle for the first step: one DBA-under-rigid-maps update from that mean, transcribed here with the public
    pairwise :func:`dtw_gi` (each barycenter sample = mean of the mapped demo samples its path matches to it).
    """
    series = common_grid(domain_set, 70)
    mean = euclidean_barycenter(series)
    alignment = DTWGI(n_points=70, max_iter=1).fit(domain_set)
    np.testing.assert_allclose(alignment.learned["initial"], mean, rtol=0, atol=1e-12)
    assert alignment.learned["start"] == "euclidean_mean"
    sums, counts = np.zeros_like(mean), np.zeros(len(mean))
    for x in series:
        match = dtw_gi(mean, x)
        for i, j in match.path:
            sums[i] += match.apply(x)[j]
            counts[i] += 1
    np.testing.assert_allclose(alignment.barycenter, sums / counts[:, None], rtol=0, atol=1e-10)
    assert not np.allclose(alignment.barycenter, common_grid(domain_set, 70)[0], atol=1e-3)  # not demo 0's start


def test_dtwgi_keeps_the_start_with_the_lowest_cost(ragged):
    """n_init = 3 runs the mean start and demos 0 and 1; the kept run is the cheapest, the mean start equals n_init=1."""
    one = DTWGI(n_points=70).fit(ragged)
    three = DTWGI(n_points=70, n_init=3).fit(ragged)
    costs = three.learned["start_costs"]
    assert costs.shape == (3,) and costs[0] == pytest.approx(one.learned["cost"][-1], rel=1e-12)
    assert three.learned["cost"][-1] == pytest.approx(costs.min(), rel=1e-12)
    assert three.learned["start"] == ("euclidean_mean", "demo 0", "demo 1")[int(np.argmin(costs))]
    with pytest.raises(ValueError, match="n_init must be an integer from 1 to n_demos \\+ 1 = 6"):
        DTWGI(n_init=7).fit(ragged)


def test_dtwgi_barycenter_recovers_the_transforms_after_spatial_sampling():
    """Rotated, shifted copies of one path with different timing: on arc length they coincide up to the rigid map."""
    tau = np.linspace(0.0, 1.0, 120)
    curve = lfd.resample_arc_length(Demo(t=tau, x=_wave(tau)), 120)
    angles, offsets = [0.0, 0.6, -1.1, 2.5], [np.zeros(2), np.array([1.0, 2.0]), np.array([-3.0, 0.5]), np.ones(2)]
    demos = [
        Demo(t=np.linspace(0.0, 1.0, 120) ** (1 + k), x=curve.x @ _rotation(a).T + b, label=f"r{k}", s=curve.s)
        for k, (a, b) in enumerate(zip(angles, offsets, strict=True))
    ]
    alignment = DTWGI(n_init=2).fit(DemoSet(tuple(demos), name="rigid"))
    # The Euclidean mean of copies turned by up to 2.5 rad is a blur, and the descent from it stops at a worse
    # optimum; the second start (demo 0) reaches zero cost and is kept. Demo 0 is the curve itself, so the
    # barycenter's frame is the curve's: demo k maps back by the inverse map.
    assert alignment.learned["start"] == "demo 0"
    assert alignment.learned["start_costs"][1] < 1e-12 < alignment.learned["start_costs"][0]
    for rotation, offset, angle, shift in zip(
        alignment.learned["rotations"], alignment.learned["offsets"], angles, offsets, strict=True
    ):
        assert abs(_angle(rotation) + angle) < 1e-6
        np.testing.assert_allclose(offset, -_rotation(-angle) @ shift, atol=1e-6)
    np.testing.assert_allclose(alignment.barycenter, curve.x, atol=1e-9)


def test_dtwgi_barycenter_matches_the_curve_up_to_the_rigid_map_in_time(ragged):
    """Time domain, timing laws and pauses differ: relative angles come back and the barycenter is the path."""
    angles = [0.0, 0.5, -1.0, 2.0, 0.3]
    moved = ragged.replace_demos(
        [demo.with_data(t=demo.t, x=demo.x @ _rotation(a).T + a) for demo, a in zip(ragged, angles, strict=True)]
    )
    alignment = DTWGI(n_init=2).fit(moved)  # turned by up to 2 rad: the mean start is a blur, demo 0 is kept
    assert alignment.learned["start"] == "demo 0"
    found = np.array([_angle(rotation) for rotation in alignment.learned["rotations"]])
    relative = np.angle(np.exp(1j * (found - found[0] + np.array(angles))))
    assert np.abs(relative).max() < 0.02
    path = _wave(np.linspace(0.0, 1.0, 400))
    back = dtw_gi(path, alignment.barycenter)  # the barycenter lives in demo 0's frame, up to a small rigid map
    length = np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
    assert hausdorff(back.apply(alignment.barycenter), path) < 0.02 * length


# --- GMR ------------------------------------------------------------------------------------------------------------


def test_gmr_on_demos_on_one_curve_returns_that_curve():
    """Demos that all lie on one curve, after spatial sampling: the SS/GMR barycenter is that curve.

    With the authors' mixture settings the Bayesian prior (the data's global covariance) pulls each component's
    slope toward the global one, which shows at the ends when the component holds few rows: about 600 samples per
    demo here (delta 0.002 on a path of length 1.2) give 0.7 %, 120 samples (delta 0.01) give 2.2 %.
    """
    fine = _wave(np.linspace(0.0, 1.0, 2000))
    length = np.linalg.norm(np.diff(fine, axis=0), axis=1).sum()
    demos = []
    for k in range(6):
        tau = np.linspace(0.0, 1.0, 1500 + 40 * k) ** (0.6 + 0.15 * k)
        demos.append(Demo(t=np.linspace(0.0, 3.0, len(tau)), x=_wave(tau), label=f"c{k}"))
    sampled = lfd.sample_set(DemoSet(tuple(demos), name="curve"), delta=0.002)
    alignment = GMR().fit(sampled)
    assert alignment.learned["phase"] == "arc_length"
    assert hausdorff(alignment.barycenter, fine) < 0.01 * length


def test_gmr_variance_is_the_noise_of_a_linear_skill():
    """x = 2 p + 1 with noise 0.05: regression gives the line and the noise variance back."""
    rng = np.random.default_rng(0)
    xs, ts = [], []
    for _ in range(5):
        t = np.linspace(0.0, 1.0, 300)
        xs.append(np.column_stack([2 * t + 1, -t]) + 0.05 * rng.standard_normal((300, 2)))
        ts.append(t)
    alignment = GMR(phase="time", **PAPER).fit(DemoSet.from_arrays(xs, ts, name="line"))
    grid = alignment.learned["phase_grid"]
    inner = (grid > 0.05) & (grid < 0.95)
    np.testing.assert_allclose(alignment.barycenter[inner], np.column_stack([2 * grid + 1, -grid])[inner], atol=0.02)
    covariance = alignment.learned["covariance"]
    assert covariance.shape == (150, 2, 2)
    np.testing.assert_allclose(covariance, np.transpose(covariance, (0, 2, 1)), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(covariance) > 0)
    np.testing.assert_allclose(covariance[inner][:, [0, 1], [0, 1]], 0.05**2, rtol=0.25)


def test_regress_one_gaussian_is_the_conditional_gaussian():
    mean = np.array([0.5, 1.0, -2.0])
    a = np.array([[0.1, 0.05, 0.02], [0.0, 0.3, 0.1], [0.0, 0.0, 0.2]])
    covariance = a @ a.T + 0.01 * np.eye(3)
    phases = np.linspace(0.0, 1.0, 7)
    got_mean, got_cov = regress(np.array([1.0]), mean[None], covariance[None], phases)
    # the conditional of a joint Gaussian, written with the precision matrix instead of the covariance blocks
    precision = np.linalg.inv(covariance)
    cond_cov = np.linalg.inv(precision[1:, 1:])
    cond_mean = mean[1:] - (cond_cov @ precision[1:, :1] @ (phases - mean[0])[None]).T
    np.testing.assert_allclose(got_mean, cond_mean, atol=1e-12)
    np.testing.assert_allclose(got_cov, np.broadcast_to(cond_cov, got_cov.shape), atol=1e-12)


def _dtw_gmr_rows(demos, reference):
    """Transcription of the authors' dtw_gmr.py: one row [u, demo[i]] per pair (i, j) of dtw_path(demo, reference)."""
    from tslearn.metrics import dtw_path

    ref = demos[reference].x
    rows = []
    for demo in demos:
        path, _ = dtw_path(demo.x, ref)
        pos_dtw = np.array([demo.x[j[0]] for j in path])
        t = np.linspace(0, 1, len(pos_dtw))
        rows.append(np.hstack((t.reshape(-1, 1), pos_dtw)))
    return rows


def test_dtw_gmr_rows_and_phase_are_the_authors_construction(ragged):
    """Oracle: the rows transcribed above, fitted with scikit-learn's mixture in the authors' settings, here."""
    reference = 3  # not demo 0, so that the reference is really the one chosen
    from sklearn.mixture import BayesianGaussianMixture
    from tslearn.metrics import dtw_path

    rows = _dtw_gmr_rows(ragged, reference)
    mixture = BayesianGaussianMixture(n_components=5, covariance_type="full", init_params="kmeans", max_iter=150,
                                      weight_concentration_prior=0.01, random_state=0).fit(np.vstack(rows))
    alignment = GMR(phase="dtw", reference=reference, **PAPER).fit(ragged)
    assert alignment.learned["phase"] == "dtw"
    np.testing.assert_allclose(alignment.learned["means"], mixture.means_, rtol=0, atol=1e-10)
    np.testing.assert_allclose(alignment.learned["weights"], mixture.weights_, rtol=0, atol=1e-10)
    np.testing.assert_allclose(alignment.learned["covariances"], mixture.covariances_, rtol=0, atol=1e-10)
    grid = np.linspace(0.0, 1.0, 150)
    for k, (demo, row) in enumerate(zip(ragged, rows, strict=True)):
        path = alignment.learned["paths"][k]  # (reference index, demo index), every pair of the demo's path
        assert path[:, ::-1].tolist() == [list(pair) for pair in dtw_path(demo.x, ragged[reference].x)[0]]
        assert len(path) >= max(demo.n_samples, ragged[reference].n_samples)  # no pair averaged away
        expected = np.column_stack([np.interp(grid, row[:, 0], row[:, 1 + d]) for d in range(2)])
        np.testing.assert_allclose(alignment.aligned[k], expected, rtol=0, atol=1e-12)
    # the reference-averaging variant is another construction: one row per reference index, another mixture
    average = GMR(phase="dtw_average", reference=reference, **PAPER).fit(ragged)
    assert average.learned["phase"] == "dtw_average"
    assert not np.allclose(average.learned["means"], mixture.means_, atol=1e-6)


def test_dtw_phase_warps_onto_the_chosen_reference(ragged):
    first, third = GMR(phase="dtw_average", reference=0).fit(ragged), GMR(phase="dtw", reference=2).fit(ragged)
    assert len(first.learned["paths"]) == len(ragged)
    assert first.learned["paths"][0].tolist() == [[i, i] for i in range(ragged[0].n_samples)]
    assert not np.allclose(first.barycenter, third.barycenter)
    with pytest.raises(lfd.DemoError, match="gmr: .*reference 9 does not exist"):
        GMR(phase="dtw", reference=9).fit(ragged)
