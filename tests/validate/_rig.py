"""Simulated rig measurements for the validation tests: a model driven by band-limited
random input displacement, exact linear time solution, Gaussian noise on the outputs."""

from __future__ import annotations

import numpy as np

import ridecomfort as rc
from ridecomfort.excitation._base import InputSignals


def random_input(n: int, fs: float, band: tuple[float, float], rms: float, rng):
    """Flat-spectrum random displacement in `band` [Hz] and its exact derivative.

    Built in the frequency domain (random complex amplitudes on the record's FFT grid), so
    the velocity is the exact time derivative of the displacement, not a finite
    difference.
    """
    k = np.fft.rfftfreq(n, 1.0 / fs)
    inside = (k > band[0]) & (k < band[1])
    spectrum = np.where(inside, rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size), 0)
    x = np.fft.irfft(spectrum, n)
    v = np.fft.irfft(2j * np.pi * k * spectrum, n)
    scale = rms / x.std()
    return x * scale, v * scale


def rig_record(
    model,
    moving: str,
    outputs,
    *,
    fs: float,
    duration: float,
    seed: int,
    output_noise: float = 0.0,
    input_noise: float = 0.0,
    band=(0.2, 40.0),
):
    """Input displacement (measured, with noise) and outputs (with noise) of a rig test.

    Noise levels are fractions of each signal's standard deviation (white, Gaussian).
    Returns ``(x_measured, {output: y_measured}, x_true)``.
    """
    rng = np.random.default_rng(seed)
    system = model.assemble()
    n = int(round(duration * fs))
    t = np.arange(n) / fs
    x, v = random_input(n, fs, band, 1e-3, rng)
    displacement = np.zeros((len(system.inputs), n))
    velocity = np.zeros_like(displacement)
    row = system.inputs.index(moving)
    displacement[row], velocity[row] = x, v
    zeros = np.zeros(n)
    signals = InputSignals(t, tuple(system.inputs), displacement, velocity, zeros, zeros)
    response = rc.simulate(system, signals, fs=fs, outputs=list(outputs))
    measured = {}
    for name in outputs:
        y = response[name]
        measured[name] = y + output_noise * y.std() * rng.standard_normal(n)
    x_measured = x + input_noise * x.std() * rng.standard_normal(n)
    return x_measured, measured, x
