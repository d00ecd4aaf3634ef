"""The analytic signal and the cross-spectral density of the synchrony metrics, on NumPy's FFT.

``scipy.signal.hilbert`` and ``scipy.signal.csd`` (Welch's method with its defaults: a periodic Hann window, half
overlap, constant detrend, density scaling, the mean over segments) with the same operations in the same order;
tests/test_spectral.py holds them to scipy's on random inputs within 1e-13 (relative). They are often the same bits,
not always: NumPy's and scipy's FFT differ in the last bit for lengths with a large prime factor, and a complex
product's last bit depends on its arrays' memory alignment (scipy's own result does too). Importing ``scipy.signal``
costs 1 s of CPU (scipy 1.18 rewrites the docstrings of some 800 functions at import), a third of a small ``lfd`` run
and of every sweep worker; NumPy's FFT is already loaded.
"""

from __future__ import annotations

import numpy as np

__all__ = ["csd", "hilbert"]


def hilbert(x: np.ndarray) -> np.ndarray:
    """The analytic signal of ``x`` along its last axis (``scipy.signal.hilbert(x, axis=-1)``).

    Parameters
    ----------
    x : array of float, shape (..., n)

    Returns
    -------
    array of complex, shape (..., n)
        ``x + i H(x)``: the spectrum's positive frequencies doubled, its negative ones zeroed, transformed back.
    """
    n = x.shape[-1]
    half = np.fft.rfft(x, n, axis=-1)  # a real signal's spectrum up to n // 2 (the rest is its mirror, zeroed)
    spectrum = np.zeros((*x.shape[:-1], n), dtype=complex)
    positive = (n + 1) // 2
    spectrum[..., 0] = half[..., 0]
    spectrum[..., 1:positive] = half[..., 1:positive] * 2.0
    if n % 2 == 0:
        spectrum[..., n // 2] = half[..., n // 2]  # the unpaired Nyquist bin, kept once
    return np.fft.ifft(spectrum, axis=-1)


def _hann(length: int) -> np.ndarray:
    """The periodic Hann window of ``length`` samples, as ``scipy.signal.get_window("hann", length)`` builds it."""
    if length <= 1:
        return np.ones(length)  # scipy's guard: a window of one sample is 1
    phase = np.linspace(-np.pi, np.pi, length + 1)
    window = np.zeros(length + 1)
    for k, weight in enumerate((0.5, 0.5)):
        window += weight * np.cos(k * phase)
    return window[:-1]


def _segment_spectra(x: np.ndarray, window: np.ndarray) -> np.ndarray:
    """The one-sided spectra of ``x``'s half-overlapping segments, each detrended (mean removed) and windowed;
    shape (..., nperseg // 2 + 1, n_segments). The last segment is zero-padded past the end, as in scipy."""
    nperseg = len(window)
    hop = nperseg - nperseg // 2
    n = x.shape[-1]
    count = (n - nperseg // 2) // hop
    end = count * hop + nperseg
    padded = np.pad(x[..., :min(end, n)], [(0, 0)] * (x.ndim - 1) + [(0, max(end - n, 0))], mode="constant",
                    constant_values=(0, 0))
    spectra = np.zeros((*x.shape[:-1], nperseg // 2 + 1, count), dtype=complex)
    for index, start in enumerate(range(0, count * hop, hop)):
        segment = padded[..., start:start + nperseg]
        segment = segment - np.mean(segment, -1, keepdims=True)
        spectra[..., :, index] = np.fft.rfft(segment * window.conj(), n=nperseg, axis=-1)
    return spectra


def csd(x: np.ndarray, y: np.ndarray, nperseg: int) -> np.ndarray:
    """The cross-spectral density of ``x`` and ``y`` along their last axis (``scipy.signal.csd(x, y,
    nperseg=nperseg, axis=-1)[1]``, sampling frequency 1).

    Parameters
    ----------
    x, y : array of float, shape (..., n)
        The same object for the power spectral density of ``x`` (then real, as in scipy).
    nperseg : int
        Segment length, at most ``n``.

    Returns
    -------
    array, shape (..., nperseg // 2 + 1)
        ``mean over segments of conj(X) Y``, scaled to a density and doubled except at 0 (and at the Nyquist
        frequency when ``nperseg`` is even); complex, or real when ``y is x``.
    """
    if nperseg < 1:
        raise ValueError(f"Parameter {nperseg=} is not a positive integer!")  # scipy's words
    same = y is x
    window = _hann(nperseg)
    window = window * (1 / np.sqrt(sum(window.real ** 2 + window.imag ** 2) / 1.0))  # density scaling, fs = 1
    spectra_x = _segment_spectra(x, window)
    if same:
        density = spectra_x.real ** 2 + spectra_x.imag ** 2
    else:
        density = _segment_spectra(y, window) * spectra_x.conj()
    density[..., 1:-1 if nperseg % 2 == 0 else None, :] *= 2
    density = density.mean(axis=-1) if density.shape[-1] > 1 else density.reshape(density.shape[:-1])
    density = density.astype(np.result_type(x, np.complex64))
    return density.real if same else density
