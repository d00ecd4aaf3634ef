"""Every numeric function against an oracle that does not share its code: scipy, multiSyncPy, np.interp,
scikit-learn's fitted mixture with the conditioning formula written out here, a known rigid map, and the plain-Python
transcription of Algorithm 1 in ``tests/oracles/spatial_sampling.py`` (written from SPEC §2).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from multiSyncPy import synchrony_metrics
from scipy.signal import hilbert
from scipy.spatial.distance import directed_hausdorff
from scipy.stats import multivariate_normal
from sklearn.mixture import BayesianGaussianMixture

import lfd
from lfd.align import DTWGI, GMR, dtw_gi
from lfd.align._grid import common_grid
from lfd.align.gmr import PAPER
from lfd.demos import Demo, DemoSet
from lfd.metrics import entropy, hausdorff, rho, sncsd, synchrony
from oracles import spatial_sampling as oracle

# --- spatial sampling -----------------------------------------------------------------------------------------------

#: AutoLab symbol 17 at delta = 1e-3 m, gamma = 1e-6 m, t = linspace(0, 0.001 T, T): the point counts that the
#: transcription of Algorithm 1 (tests/oracles/spatial_sampling.py) gives for the six recordings.
AUTOLAB_COUNTS = [218, 240, 255, 216, 216, 241]


def test_golden_counts_come_from_the_transcription_of_algorithm_1(autolab_recordings):
    """The oracle's counts are the golden ones, and lfd's outputs are the oracle's points, times and arc lengths."""
    delta, gamma = 1e-3, 1e-6
    counts = []
    for x in autolab_recordings:
        t = np.linspace(0, 0.001 * len(x), len(x))
        times, points = oracle.spatial_sampling(t, x, delta, gamma)
        counts.append(len(points))
        out = lfd.spatial_sampling(t, x, delta, tolerance=gamma)
        assert len(out) == len(points)
        np.testing.assert_allclose(out.x, points, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.t, times, rtol=0, atol=1e-12)
        # s_k is the arc length of the output curve: each step is the chord, within the tolerance
        assert out.s[0] == 0.0
        np.testing.assert_allclose(np.diff(out.s), np.linalg.norm(np.diff(points, axis=0), axis=1), rtol=0, atol=gamma)
    assert counts == AUTOLAB_COUNTS


@st.composite
def polylines(draw):
    """A random polyline (n, d) in generic position with pauses, its times, a step and a tolerance."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n, d = draw(st.integers(2, 30)), draw(st.integers(1, 3))
    x = np.cumsum(rng.normal(0, 1, (n, d)), axis=0)
    x = np.repeat(x, rng.integers(1, 4, n), axis=0)  # pauses: repeated samples
    length = np.linalg.norm(np.diff(x, axis=0), axis=1).sum()
    reach = np.linalg.norm(x - x[0], axis=1).max()
    delta = draw(st.floats(0.02, 0.9)) * reach * (1 + np.sqrt(2) * 1e-7)  # generic: no vertex exactly k delta away
    t = np.concatenate([[0.0], np.cumsum(rng.exponential(1.0, len(x) - 1))])
    gamma = delta * draw(st.sampled_from([0.0, 1e-3, 1e-2]))
    return t, x, delta, gamma, length


def _last_segment(x: np.ndarray, point: np.ndarray) -> int:
    """Index j of the last segment x[j] -> x[j+1] that holds ``point``."""
    for j in range(len(x) - 2, -1, -1):
        a, b = x[j], x[j + 1]
        seg = b - a
        frac = np.clip(np.dot(point - a, seg) / max(np.dot(seg, seg), 1e-300), 0.0, 1.0)
        if np.linalg.norm(a + frac * seg - point) <= 1e-9 * (1 + np.abs(x).max()):
            return j
    raise AssertionError("the output is not on the polyline")


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(polylines())
def test_spatial_sampling_reaches_the_end_and_equals_the_transcription(case):
    """SS stops only when the rest of the path fits in the ball of radius delta - gamma around its last output.

    Past the last output every later sample is a DELETION (SPEC §2), so the path left (a polyline whose vertices are
    those samples) lies within ``delta - gamma`` of the last output; a result that drops a point or stops early
    leaves a vertex at ``delta`` or more. On a path that never turns back the arc length left is then below
    ``delta + gamma`` too (checked on the straight line below); a curling path can hold more arc length than that
    inside the ball, so the chord is the property that holds everywhere.
    """
    t, x, delta, gamma, _ = case
    out = lfd.spatial_sampling(t, x, delta, tolerance=gamma)
    times, points = oracle.spatial_sampling(t, x, delta, gamma)
    assert len(out) == len(points)
    scale = 1 + np.abs(x).max()
    np.testing.assert_allclose(out.x, points, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(out.t, times, rtol=1e-9, atol=1e-9)
    last = out.x[-1]
    j = _last_segment(x, last)
    left = np.linalg.norm(x[j + 1 :] - last, axis=1)
    assert left.max() <= (delta - gamma) * (1 + 1e-9) + 1e-12 * scale


def test_spatial_sampling_reaches_the_end_of_a_straight_path_with_pauses():
    """A straight path of length 1.0 with pauses: outputs every 0.3 and 0.1 of arc length left (< delta + gamma)."""
    u = np.concatenate([np.linspace(0, 0.5, 40), np.full(10, 0.5), np.linspace(0.5, 1.0, 33)])
    x = np.column_stack([u, 2 * u]) / np.sqrt(5)
    out = lfd.spatial_sampling(np.arange(len(u)) * 0.01, x, 0.3)
    np.testing.assert_allclose(np.linalg.norm(out.x - x[0], axis=1), [0.0, 0.3, 0.6, 0.9], atol=1e-12)
    arc_left = 1.0 - np.linalg.norm(out.x[-1] - x[0])
    assert 0 < arc_left < 0.3 + 0.3e-3


# --- Hausdorff ------------------------------------------------------------------------------------------------------


def test_hausdorff_is_symmetric_on_asymmetric_sets():
    """A barycenter that covers half the path: one directed distance is 0, the other 0.5; d_H is their max."""
    path = np.column_stack([np.linspace(0, 1, 101), np.zeros(101)])
    half = path[:51]
    assert directed_hausdorff(half, path)[0] == 0.0 and directed_hausdorff(path, half)[0] == pytest.approx(0.5)
    assert hausdorff(half, path) == pytest.approx(0.5, abs=1e-15)
    assert hausdorff(path, half) == pytest.approx(0.5, abs=1e-15)
    rng = np.random.default_rng(11)
    for _ in range(5):
        a, b = rng.normal(0, 1, (40, 3)), rng.normal(0.3, 2, (25, 3))
        expected = max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])
        assert hausdorff(a, b) == hausdorff(b, a) == pytest.approx(expected, abs=1e-14)
        assert hausdorff(a, b) == pytest.approx(oracle.hausdorff(a.tolist(), b.tolist()), abs=1e-12)



def test_hausdorff_is_scipys_number_to_the_bit():
    """lfd's compiled distance against scipy's directed_hausdorff, exactly: random sets at scales 1e-5..1e3, integer
    grids full of ties, and curves (where each scan starts beside the last nearest point), in 1-3 dimensions."""
    rng = np.random.default_rng(17)
    for trial in range(600):
        n_a, n_b = rng.integers(1, 60, 2)
        n_dims = int(rng.integers(1, 4))
        if trial % 3 == 0:
            a, b = (rng.integers(0, 4, (n, n_dims)).astype(float) for n in (n_a, n_b))
        elif trial % 3 == 1:
            a, b = (rng.normal(size=(n, n_dims)) * 10 ** rng.uniform(-5, 3) for n in (n_a, n_b))
        else:
            a, b = (np.cumsum(rng.normal(size=(n, n_dims)), axis=0) for n in (n_a, n_b))
        assert hausdorff(a, b) == max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])

# --- optimal delta --------------------------------------------------------------------------------------------------


def test_optimal_delta_against_a_scan_of_the_progression_and_of_the_bisection_interval(autolab_recordings):
    """AutoLab 17 demo 0, d_H* = 4 mm: progression and refinement checked against d_H evaluated here.

    d_H here is scipy's directed Hausdorff both ways between the recording and lfd's SS samples (SS itself is held
    to the transcription of Algorithm 1 above). The progression 1, 2, 4, 8 mm is admissible up to 4 mm; 8 mm is not.
    The scan of (4, 8) mm finds admissible steps above 4 mm, so the search must refine beyond 4 mm, and it must
    end either inside the band or at a jump of d_H (a step just above it is not admissible).
    """
    x = autolab_recordings[0]
    t = np.linspace(0, 0.001 * len(x), len(x))
    target, band, start = 0.004, 1e-4, 0.001

    def d_h(delta: float) -> float:
        samples = lfd.spatial_sampling(t, x, delta).x
        return max(directed_hausdorff(x, samples)[0], directed_hausdorff(samples, x)[0])

    progression = start * 2.0 ** np.arange(6)
    errors = [d_h(delta) for delta in progression]
    last_good = progression[max(k for k in range(len(errors)) if all(e <= target for e in errors[: k + 1]))]
    first_bad = 2 * last_good
    assert (last_good, d_h(first_bad) > target) == (0.004, True)
    scan = np.linspace(last_good, first_bad, 21)[1:-1]
    assert any(d_h(delta) <= target for delta in scan)  # refining pays on this recording

    result = lfd.optimal_delta(t, x, target, band, start)
    assert last_good < result.delta < first_bad
    assert result.hausdorff == pytest.approx(d_h(result.delta), abs=1e-15) and result.hausdorff <= target
    if target - result.hausdorff > band:  # stepped over the band: the bisection closed on a jump of d_H
        assert not result.converged
        assert d_h(result.delta * (1 + 2e-9)) > target
    # every evaluated step is recorded with its true d_H
    for delta, error in result.history[:4]:
        assert error == pytest.approx(d_h(delta), abs=1e-15)


# --- GMR ------------------------------------------------------------------------------------------------------------


def test_gmr_with_five_components_equals_the_conditioning_formula_on_sklearns_mixture():
    """The barycenter is E[x | phase] of the mixture scikit-learn fits with the authors' settings (SPEC §4).

    Oracle: responsibilities ``pi_k N(p; mu_kp, S_kpp)`` normalized over k (scipy's density), and each component's
    conditional mean from its precision matrix ``L``: ``mu_kx - L_xx^-1 L_xp (p - mu_kp)``.
    """
    rng = np.random.default_rng(4)
    xs, ts = [], []
    for k in range(4):
        t = np.linspace(0.0, 2.0 + 0.5 * k, 150 + 10 * k)
        u = t / t[-1]
        xs.append(np.column_stack([np.cos(3 * u), np.sin(5 * u) * u]) + 0.02 * rng.standard_normal((len(u), 2)))
        ts.append(t)
    # the recordings start at t = 7 s: the phase is normalized time (t - t_0) / (t_N - t_0), not t / t_N
    demos = DemoSet.from_arrays(xs, [t + 7.0 for t in ts], name="loop")
    alignment = GMR(phase="time", n_points=60, **PAPER).fit(demos)  # the authors' mixture

    rows = np.concatenate([np.column_stack([t / t[-1], x]) for t, x in zip(ts, xs, strict=True)])
    mixture = BayesianGaussianMixture(n_components=5, covariance_type="full", init_params="kmeans", max_iter=150,
                                      weight_concentration_prior=0.01, random_state=0).fit(rows)
    assert (mixture.weights_ > 0.05).sum() >= 3  # several components really share the regression
    grid = np.linspace(0.0, 1.0, 60)
    density = np.stack([w * multivariate_normal(m[0], c[0, 0]).pdf(grid)
                        for w, m, c in zip(mixture.weights_, mixture.means_, mixture.covariances_, strict=True)])
    responsibility = density / density.sum(axis=0)
    expected = np.zeros((60, 2))
    for h, m, c in zip(responsibility, mixture.means_, mixture.covariances_, strict=True):
        precision = np.linalg.inv(c)
        conditional = m[1:] - (np.linalg.solve(precision[1:, 1:], precision[1:, :1]) @ (grid - m[0])[None]).T
        expected += h[:, None] * conditional
    np.testing.assert_allclose(alignment.barycenter, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(alignment.learned["weights"], mixture.weights_, rtol=1e-12)


# --- synchrony ------------------------------------------------------------------------------------------------------


def _direct(a: np.ndarray, b: np.ndarray, dims: list[int]) -> dict[str, float]:
    """multiSyncPy on each (2, n) pair of the given dimensions, averaged."""
    values = {"rho": [], "entropy": [], "sncsd": []}
    for dim in dims:
        data = np.stack([a[:, dim], b[:, dim]])
        values["rho"].append(synchrony_metrics.rho(np.angle(hilbert(data)))[1])
        values["entropy"].append(synchrony_metrics.symbolic_entropy(data))
        values["sncsd"].append(np.real(synchrony_metrics.sum_normalized_csd(data)))
    return {key: float(np.mean(value)) for key, value in values.items()}


@pytest.mark.parametrize("constant_side", ["demo", "barycenter"])
def test_a_pair_with_one_constant_side_is_left_out(constant_side):
    """SPEC §5: a dimension where either signal is constant has no phase or spectrum; the others are averaged."""
    rng = np.random.default_rng(8)
    u = np.linspace(0, 1, 160)
    a = np.column_stack([np.sin(5 * u), np.cos(4 * u), np.sin(3 * u)]) + 0.05 * rng.standard_normal((160, 3))
    b = np.column_stack([np.sin(5 * u + 0.4), np.cos(4 * u + 0.2), np.cos(7 * u)]) + 0.05 * rng.standard_normal((160, 3))
    a2, b2 = a.copy(), b.copy()
    (a2 if constant_side == "demo" else b2)[:, 1] = 0.3  # one side constant in dimension 1 only
    expected = _direct(a2, b2, [0, 2])
    for name, function in (("rho", rho), ("entropy", entropy), ("sncsd", sncsd)):
        assert function(a2, b2) == pytest.approx(expected[name], abs=1e-12), name
    both = synchrony(np.stack([a2, a]), b2)
    for name in ("rho", "entropy", "sncsd"):
        assert both[name] == pytest.approx(np.mean([expected[name], _direct(a, b2, [0, 1, 2] if constant_side ==
                                           "demo" else [0, 2])[name]]), abs=1e-12), name


# --- common grid ----------------------------------------------------------------------------------------------------


def test_common_grid_of_equal_length_unevenly_timed_demos_is_interpolated_in_time():
    """Equal lengths do not make a set uniform in time: each demo is np.interp'd at its own uniform times."""
    rng = np.random.default_rng(6)
    ts = [np.cumsum(rng.uniform(0.1, 2.0, 50)) for _ in range(3)]
    ts.append(np.linspace(0.0, 4.9, 50))  # one demo already uniform: kept as it is
    xs = [rng.normal(0, 1, (50, 2)).cumsum(axis=0) for _ in ts]
    demos = DemoSet.from_arrays(xs, ts, name="uneven")
    series = common_grid(demos, 50)
    for t, x, got in zip(ts, xs, series, strict=True):
        grid = np.linspace(t[0], t[-1], 50)
        np.testing.assert_allclose(got, np.column_stack([np.interp(grid, t, column) for column in x.T]),
                                   rtol=0, atol=1e-12)
    resampled = common_grid(demos, 20)
    t, x = ts[0], xs[0]
    np.testing.assert_allclose(resampled[0, :, 1], np.interp(np.linspace(t[0], t[-1], 20), t, x[:, 1]), atol=1e-12)


def test_common_grid_on_arc_length_is_interpolated_along_the_path():
    """Arc-length domain: each demo at equally spaced cumulative chord length (np.interp on the polyline)."""
    rng = np.random.default_rng(9)
    xs = [rng.normal(0, 1, (40, 3)).cumsum(axis=0) for _ in range(2)]
    raw = DemoSet.from_arrays(xs, name="walk")
    series = common_grid(raw, 40, parameter="arc_length")
    for x, got in zip(xs, series, strict=True):
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
        grid = np.linspace(0.0, s[-1], 40)
        np.testing.assert_allclose(got, np.column_stack([np.interp(grid, s, column) for column in x.T]), atol=1e-12)


# --- DTW-GI ---------------------------------------------------------------------------------------------------------


def _rotation(angle: float) -> np.ndarray:
    return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])


def _angle(rotation: np.ndarray) -> float:
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def _curve(tau: np.ndarray) -> np.ndarray:
    return np.column_stack([tau, 0.3 * np.sin(np.pi * tau) + 0.15 * np.sin(3 * np.pi * tau)])


def test_dtw_gi_pairwise_recovers_a_large_rotation_started_from_the_identity():
    """Started at the identity, 2.5 rad from the truth: the alternation must still find the map (Procrustes)."""
    curve = _curve(np.linspace(0.0, 1.0, 150))
    replay = np.sort(np.concatenate([np.arange(150), np.random.default_rng(2).integers(0, 150, 70)]))  # pauses
    moved = curve[replay] @ _rotation(2.5).T + np.array([1.0, -2.0])
    match = dtw_gi(curve, moved, rotation=np.eye(2), offset=np.zeros(2))
    assert abs(_angle(match.rotation) + 2.5) < 1e-6
    np.testing.assert_allclose(match.apply(moved), curve[replay], atol=1e-8)


@pytest.mark.parametrize("first_angle", [0.0, 2.0])
def test_dtwgi_barycenter_recovers_known_rotations_far_from_its_start(first_angle):
    """Copies of one path under rotations up to 2.6 rad apart, different timing laws: the relative rotations come
    back and the barycenter is the path up to one rigid map, whatever the start (demo 0 rotated, or the Euclidean
    mean of the copies, which is far from all of them).
    """
    angles = np.array([first_angle, 0.7, -1.2, 2.6 - first_angle / 2])
    offsets = [np.array([0.5, 0.0]), np.array([1.0, 2.0]), np.array([-3.0, 0.5]), np.array([1.0, 1.0])]
    demos = []
    for k, (angle, offset) in enumerate(zip(angles, offsets, strict=True)):
        tau = np.linspace(0.0, 1.0, 90) ** (0.7 + 0.2 * k)
        demos.append(Demo(t=np.linspace(0.0, 1.0, 90), x=_curve(tau) @ _rotation(angle).T + offset, label=f"r{k}"))
    demos = DemoSet(tuple(demos), name="rigid")
    path = _curve(np.linspace(0.0, 1.0, 400))
    length = np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
    # n_init=1: from the Euclidean mean alone; n_init=2: the better (lower cost) of that and demo 0 (rotated)
    for n_init, shape_tolerance in ((1, 0.06), (2, 0.04)):
        alignment = DTWGI(n_points=90, n_init=n_init).fit(demos)
        found = np.array([_angle(rotation) for rotation in alignment.learned["rotations"]])
        # R_k maps demo k into the barycenter's frame: R_k rot(angle_k) is the same rotation for every k
        frame = np.angle(np.exp(1j * (found + angles)))
        assert np.abs(np.angle(np.exp(1j * (frame - frame[0])))).max() < 0.05, n_init
        back = dtw_gi(path, alignment.barycenter)
        assert hausdorff(back.apply(alignment.barycenter), path) < shape_tolerance * length, n_init
