r"""Band r.m.s., transmissibility and travel: the ride metrics the seeds use beside ISO 2631.

* :func:`periodogram` and :func:`band_rms` give the r.m.s. of a time signal in a frequency
  band (e.g. 3-8 Hz "choppiness" and 8-20 Hz "shake" of the BEV seed, its eq. 2.1),
  optionally weighted, by Parseval on the record's discrete Fourier transform;
  :func:`band_rms_from_psd` is the same from a PSD (it is
  :func:`ridecomfort.evaluate.iso2631.rms_from_psd`).
* :func:`transmissibility` is the ratio of r.m.s. values between two points, the
  quarter-truck seed's ToA (accelerations, its eq. 10) and ToD (displacements, eq. 11).
* :func:`peak_to_peak`, :func:`travel_extremes` and :func:`extreme_travel` describe a
  suspension deflection (the seed's "seat suspension travel +-1.774 cm").
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecomfort.errors import ModelError
from ridecomfort.evaluate import _validate
from ridecomfort.evaluate.iso2631 import rms_from_psd
from ridecomfort.evaluate.iso8041 import weighting as _analog_response

__all__ = [
    "CHOPPINESS_BAND",
    "SHAKE_BAND",
    "periodogram",
    "band_rms",
    "band_rms_from_psd",
    "transmissibility",
    "peak_to_peak",
    "travel_extremes",
    "extreme_travel",
]

#: Choppiness band of the BEV seed (secondary ride, "between 3 and 8 Hz"). [Hz]
CHOPPINESS_BAND = (3.0, 8.0)
#: Shake band of the BEV seed ("shake vibration region (8-20Hz)"). [Hz]
SHAKE_BAND = (8.0, 20.0)


def periodogram(a: ArrayLike, fs: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """One-sided periodogram of the whole record, scaled so that it sums to the mean square.

    ``psd.sum(axis=-1) * (f[1] - f[0]) == mean(a**2)`` exactly (Parseval); no window, no
    detrending, so this is the record itself, not an estimate of a process (use
    :func:`ridecomfort.evaluate.measured.welch_psd` for that).

    Parameters
    ----------
    a
        Signal, time along the last axis. [m/s^2]
    fs
        Sampling rate. [Hz]

    Returns
    -------
    f, psd
        Bin frequencies [Hz] and density [(m/s^2)^2/Hz], frequency along the last axis.
    """
    array = _validate.signal(a, field="a")
    fs = _validate.sampling_rate(fs)
    n = array.shape[-1]
    spectrum = np.fft.rfft(array, axis=-1)
    power = np.abs(spectrum) ** 2 / (n * fs)
    power[..., 1:] *= 2.0
    if n % 2 == 0:
        power[..., -1] /= 2.0  # the Nyquist bin has no mirror image
    return np.fft.rfftfreq(n, 1.0 / fs), power


def band_rms(
    a: ArrayLike,
    fs: float,
    band: tuple[float, float] | None = None,
    weighting: str | None = None,
) -> NDArray[np.float64] | float:
    r"""r.m.s. of a time signal in a band, by Parseval on its discrete Fourier transform.

    .. math:: a_{band} = \Big[\sum_{f_a \le f_k \le f_b} |W(f_k)|^2 P_k\,\Delta f\Big]^{1/2}

    with :math:`P_k` the :func:`periodogram`. The band is a brick wall on the record's
    bins (resolution :math:`1/T`); with ``band=None`` and no weighting the result is the
    plain r.m.s. For the ISO 2631-1 weighted r.m.s. of a time signal use the standard's
    filter (:func:`ridecomfort.evaluate.iso2631.weight`), not this.

    Parameters
    ----------
    a
        Signal, time along the last axis. [m/s^2]
    fs
        Sampling rate. [Hz]
    band
        ``(f_low, f_high)``, inclusive. [Hz]
    weighting
        Optional ISO 8041 weighting applied as :math:`|W(f)|^2` on the bins.

    Returns
    -------
    float or numpy.ndarray
        [m/s^2]
    """
    f, psd = periodogram(a, fs)
    if weighting is not None:
        psd = psd * np.abs(_analog_response(weighting, f)) ** 2
    if band is not None:
        low, high = (float(edge) for edge in band)
        if not low < high or low < 0.0:
            raise ModelError(f"band must be (low, high) with 0 <= low < high, got {band!r}")
        if high > fs / 2.0:
            raise ModelError(
                f"band {low:g}-{high:g} Hz reaches above the Nyquist frequency {fs / 2:g} Hz",
                field="band",
            )
        psd = np.where((f >= low) & (f <= high), psd, 0.0)
    resolution = f[1] - f[0] if f.size > 1 else fs
    return np.sqrt(np.sum(psd, axis=-1) * resolution)


def band_rms_from_psd(
    f: ArrayLike,
    psd: ArrayLike,
    band: tuple[float, float],
    weighting: str | None = None,
) -> NDArray[np.float64] | float:
    """r.m.s. of a one-sided PSD [(m/s^2)^2/Hz] in `band` [Hz]: :func:`rms_from_psd`."""
    return rms_from_psd(f, psd, weighting=weighting, band=band)


def transmissibility(response: ArrayLike, reference: ArrayLike) -> NDArray[np.float64] | float:
    r"""Ratio of r.m.s. values, :math:`T = x_{rms,response} / x_{rms,reference}`.

    The quarter-truck seed's ToA (seat over cabin acceleration, its eq. 10) and ToD (seat
    over cabin displacement, eq. 11). The signals need not have the same units only if
    the caller means it; both are used as given.

    Parameters
    ----------
    response, reference
        Signals, time along the last axis (any consistent unit).

    Returns
    -------
    float or numpy.ndarray
        [-]
    """
    out = _validate.signal(response, field="response")
    ref = _validate.signal(reference, field="reference")
    ref_rms = np.sqrt(np.mean(ref * ref, axis=-1))
    if np.any(ref_rms == 0.0):
        raise ModelError("the reference signal is identically zero", field="reference")
    return np.sqrt(np.mean(out * out, axis=-1)) / ref_rms


def peak_to_peak(x: ArrayLike) -> NDArray[np.float64] | float:
    """Peak-to-peak value, max - min along the last axis (same unit as `x`)."""
    array = _validate.signal(x, field="x")
    return np.max(array, axis=-1) - np.min(array, axis=-1)


def travel_extremes(
    x: ArrayLike,
) -> tuple[NDArray[np.float64] | float, NDArray[np.float64] | float]:
    """Most negative and most positive value along the last axis (e.g. deflection [m])."""
    array = _validate.signal(x, field="x")
    return np.min(array, axis=-1), np.max(array, axis=-1)


def extreme_travel(x: ArrayLike) -> NDArray[np.float64] | float:
    """Largest magnitude, max |x|: the "+-" travel figure of the quarter-truck seed."""
    array = _validate.signal(x, field="x")
    return np.max(np.abs(array), axis=-1)
