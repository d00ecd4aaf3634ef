"""lfd's analytic signal and cross-spectral density (lfd.metrics._spectral) against scipy.signal's.

Oracle: ``scipy.signal.hilbert`` and ``scipy.signal.csd`` themselves, on random inputs of many lengths (odd, even,
shorter and longer than a segment, with a large prime factor), batched as the synchrony metrics call them. Equal to
1e-13 relative (the last bits differ where NumPy's FFT or a product's memory alignment rounds otherwise).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

from lfd.metrics._spectral import csd, hilbert

LENGTHS = [4, 5, 7, 8, 17, 64, 99, 100, 150, 255, 256, 257, 400, 999, 1000, 1023, 1024, 1500, 2049, 3000]


def _close(got: np.ndarray, expected: np.ndarray) -> None:
    assert got.dtype == expected.dtype and got.shape == expected.shape
    scale = np.max(np.abs(expected[np.isfinite(expected)]), initial=1.0)
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-13 * scale)


@pytest.mark.parametrize("n", LENGTHS)
def test_the_analytic_signal_is_scipys(n):
    x = np.random.default_rng(n).normal(size=(3, 2, 2, n)) + np.linspace(0.0, 3.0, n)
    _close(hilbert(x), scipy.signal.hilbert(x, axis=-1))


@pytest.mark.parametrize("n", LENGTHS)
def test_the_cross_spectral_density_is_scipys(n):
    rng = np.random.default_rng(n)
    a, b = rng.normal(size=(3, 2, n)), rng.normal(size=(3, 2, n)) + np.linspace(0.0, 5.0, n)
    for nperseg in sorted({n // 4, min(n, 256), n, n // 3 + 1} - {0}):
        for x, y in ((a, b), (a, a), (b, a)):
            _close(csd(x, y, nperseg), scipy.signal.csd(x, y, nperseg=nperseg, axis=-1)[1])


def test_segments_of_one_sample_give_scipys_zeros():
    x = np.random.default_rng(0).normal(size=(2, 6))
    for y in (x, x + 1.0):
        expected = scipy.signal.csd(x, y, nperseg=1, axis=-1)[1]
        assert not expected.any()
        np.testing.assert_array_equal(csd(x, y, 1), expected)


def test_a_segment_of_no_sample_is_refused_as_scipy_refuses_it():
    x = np.ones((1, 3))
    with pytest.raises(ValueError, match="nperseg=0 is not a positive integer"):
        scipy.signal.csd(x, x, nperseg=0, axis=-1)
    with pytest.raises(ValueError, match="nperseg=0 is not a positive integer"):
        csd(x, x, 0)
