"""Input checks shared by the evaluation modules: every bad signal gets a clear ModelError.

Nothing here computes a metric; each function either returns the cleaned value or raises
:class:`ridecomfort.ModelError` naming what is wrong and what would be valid.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecomfort.errors import ModelError


def signal(values: ArrayLike, field: str = "signal") -> NDArray[np.float64]:
    """Return `values` as a float64 array with the time axis last, refusing NaN and inf.

    Raises
    ------
    ModelError
        If the array is empty, not numeric, zero-dimensional, or holds a non-finite sample
        (the message gives the index of the first one).
    """
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ModelError(f"expected an array of numbers, got {error}", field=field) from None
    if array.ndim == 0:
        raise ModelError("expected a time signal (an array), got a single number", field=field)
    if array.shape[-1] == 0:
        raise ModelError("the signal has no samples", field=field)
    finite = np.isfinite(array)
    if not finite.all():
        index = np.unravel_index(int(np.argmin(finite)), array.shape)
        value = float(array[index])
        position = index if array.ndim > 1 else index[0]
        raise ModelError(
            f"sample {position} is {value!r}; NaN and inf samples are not allowed "
            "(remove or interpolate them before rating)",
            field=field,
        )
    return array


def sampling_rate(fs: float, field: str = "fs") -> float:
    """Return `fs` [Hz] as a positive finite float or raise ModelError."""
    try:
        value = float(fs)
    except (TypeError, ValueError):
        raise ModelError(f"sampling rate must be a number in Hz, got {fs!r}", field=field) from None
    if not math.isfinite(value) or value <= 0.0:
        raise ModelError(f"sampling rate must be positive and finite, got {fs!r} Hz", field=field)
    return value


def positive(value: float, what: str, unit: str, field: str | None = None) -> float:
    """Return `value` as a positive finite float or raise ModelError."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ModelError(f"{what} must be a number in {unit}, got {value!r}", field=field) from None
    if not math.isfinite(number) or number <= 0.0:
        raise ModelError(f"{what} must be positive and finite, got {value!r} {unit}", field=field)
    return number


def long_enough(n_samples: int, fs: float, duration: float, what: str, field: str) -> int:
    """Return the number of samples in `duration` [s]; refuse a signal shorter than it."""
    window = int(round(duration * fs))
    if window < 1:
        raise ModelError(
            f"{what} of {duration} s is shorter than one sample at {fs} Hz", field=field
        )
    if n_samples < window:
        raise ModelError(
            f"the signal lasts {n_samples / fs:.6g} s ({n_samples} samples at {fs} Hz), "
            f"shorter than the {what} of {duration} s; give at least {window} samples",
            field=field,
        )
    return window
