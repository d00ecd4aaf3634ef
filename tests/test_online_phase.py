"""The phase estimator (lfd.online.phase) on paths whose arc length is known in closed form."""

import numpy as np
import pytest

import lfd
from lfd.online.phase import PhaseEstimator

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])  # arc length 0, 1, 2, 3


def test_vertices_give_their_arc_length_exactly():
    estimator = PhaseEstimator(SQUARE)
    assert [estimator.update(point) for point in SQUARE] == [0.0, 1.0, 2.0, 3.0]
    assert estimator.phase == 1.0


def test_a_given_s_is_used_at_the_vertices():
    s = np.array([0.5, 0.75, 2.0, 10.0])
    estimator = PhaseEstimator(SQUARE, s)
    assert [estimator.update(point) for point in SQUARE] == s.tolist()


def test_points_off_the_path_project_onto_it():
    """Closed form: (0.3, -0.2) lies closest to (0.3, 0) on the first side; (1.4, 0.6) to (1, 0.6) on the second
    (a jump of 1.25 along the path: within the window of half the length, beyond the default's 0.3)."""
    estimator = PhaseEstimator(SQUARE, window=0.5)
    assert estimator.update([0.3, -0.2]) == pytest.approx(0.3, abs=1e-15)  # a start off the path
    assert estimator.update([0.35, 0.1]) == pytest.approx(0.35, abs=1e-15)  # noise moves it by its own size
    assert estimator.update([1.4, 0.6]) == pytest.approx(1.6, abs=1e-15)
    near = PhaseEstimator(SQUARE)
    near.update([0.35, 0.1])
    assert near.update([1.4, 0.6]) == 1.0  # the default window reaches the first corner only


def test_pause_backtracking_and_the_monotone_option():
    line = np.column_stack([np.linspace(0.0, 1.0, 11), np.zeros(11)])
    free, monotone = PhaseEstimator(line, window=0.3), PhaseEstimator(line, window=0.3, monotone=True)
    walk = [0.0, 0.2, 0.4, 0.4, 0.4, 0.3, 0.25, 0.5]  # a pause, then backtracking, then forward again
    free_s = [free.update([p, 0.01]) for p in walk]
    monotone_s = [monotone.update([p, 0.01]) for p in walk]
    np.testing.assert_allclose(free_s, walk, atol=1e-15)
    np.testing.assert_allclose(monotone_s, np.maximum.accumulate(walk), atol=1e-15)


def test_a_path_that_crosses_itself_is_followed_along_its_branch():
    """A figure eight x = sin(2a), y = sin(a): it crosses itself at the origin (a = 0, pi); the window keeps the
    estimate on the branch the robot is on, where a global projection would be ambiguous."""
    a = np.linspace(0.0, 2.0 * np.pi, 4001)
    path = np.column_stack([np.sin(2 * a), np.sin(a)])
    estimator = PhaseEstimator(path, window=0.05)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    estimates = np.array([estimator.update(point) for point in path[::10]])
    np.testing.assert_allclose(estimates, s[::10], atol=1e-12)


@pytest.mark.parametrize(("path", "match"), [
    (np.zeros((1, 2)), "at least 2 points"),
    (np.zeros((0, 3)), "at least 2 points"),
    (np.zeros((5, 2)), "no length"),
    (np.array([[0.0, 0.0], [np.nan, 1.0]]), "NaN"),
])
def test_refuses_a_skill_it_cannot_follow(path, match):
    with pytest.raises(lfd.DemoError, match=match):
        PhaseEstimator(path)


def test_refuses_a_stream_of_other_dimensions():
    estimator = PhaseEstimator(SQUARE, label="Angle/barycenter")
    with pytest.raises(lfd.DemoError, match=r"skill 'Angle/barycenter': a position of shape \(3,\) against a skill of 2"):
        estimator.update([0.0, 0.0, 0.0])
    with pytest.raises(lfd.DemoError, match="NaN"):
        estimator.update([np.nan, 0.0])
    assert estimator.update([1.0, 0.0]) == 1.0  # the refused positions changed nothing
