"""Band statistics for checking Welch estimates against an analytic spectrum.

Welch's estimate with a Hann window and 50 % overlap has a relative variance of about
1.056 / K per frequency bin (K segments; Welch 1967, overlap correlation 0.167). Averaging
M adjacent bins divides it by about M / 1.5 (neighbouring Hann bins are correlated), so a
band's relative standard error is ``sqrt(1.056 * 1.5 / (K * M))``. Tests allow four of
those plus a small fixed allowance for the estimator's own bias (window leakage on a
steep spectrum, the finite bin width).
"""

from __future__ import annotations

import numpy as np


def octave_bands(n, low, high, per_octave=3):
    """Index arrays of the Welch bins in each fractional-octave band of [low, high]."""
    edges = low * 2.0 ** (np.arange(0, 80) / per_octave)
    edges = edges[edges <= high]
    return [np.flatnonzero((n >= a) & (n < b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]


def welch_band_tolerance(n_segments, n_bins, bias_allowance=0.03, sigmas=4.0):
    """Relative tolerance for a band average of `n_bins` Welch bins from `n_segments`."""
    return sigmas * np.sqrt(1.056 * 1.5 / (n_segments * max(n_bins, 1))) + bias_allowance


def assert_bands_match(n, estimate, target, low, high, n_segments, per_octave=3):
    """Every band average of `estimate` within its Welch tolerance of `target`'s."""
    checked = 0
    for band in octave_bands(n, low, high, per_octave):
        if band.size == 0:
            continue
        ratio = estimate[band].mean() / target[band].mean()
        tolerance = welch_band_tolerance(n_segments, band.size)
        assert abs(ratio - 1.0) < tolerance, (
            f"band {n[band][0]:.4g}-{n[band][-1]:.4g}: ratio {ratio:.4f}, tolerance {tolerance:.4f}"
        )
        checked += 1
    assert checked >= 3
