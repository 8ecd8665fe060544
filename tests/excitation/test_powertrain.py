"""Powertrain engine-order forces (commercial-vehicle seed: third order, 1630–2040 rpm)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ridecomfort import ModelError
from ridecomfort.excitation import COMMERCIAL_VEHICLE_SEED_ENGINE, EngineOrderForce


def test_third_order_range_after_the_commercial_vehicle_seed():
    """Seed §4: 1630–2040 rpm, "3-order excitation frequencies were 81.5 Hz-102 Hz"."""
    force = EngineOrderForce(
        point="frame@engine_mount", unbalance=2e-3, **COMMERCIAL_VEHICLE_SEED_ENGINE
    )
    assert force.frequency_range == pytest.approx((81.5, 102.0))


def test_unbalance_amplitude_and_harmonics():
    force = EngineOrderForce("engine", 3, (1630.0, 2040.0), unbalance=2e-3, phase=0.3)
    harmonics = force.harmonics([1800.0])
    omega = 2 * math.pi * 3 * 1800 / 60
    assert harmonics.frequency == pytest.approx([90.0])
    assert harmonics.amplitude == pytest.approx([2e-3 * omega**2 * np.exp(0.3j)])
    constant = EngineOrderForce("engine", 2, 1500.0, force_amplitude=150.0).harmonics()
    assert constant.amplitude == pytest.approx([150.0]) and constant.frequency == pytest.approx(
        [50.0]
    )


def test_run_up_frequency_and_amplitude_in_time():
    force = EngineOrderForce("engine", 3, (1630.0, 2040.0), unbalance=2e-3)
    fs = 5000.0
    signals = force.realise(duration=10.0, fs=fs)
    f = signals["engine"]
    t = signals.t
    k = np.flatnonzero((f[:-1] < 0.0) & (f[1:] >= 0.0))
    crossing = t[k] - f[k] * (t[k + 1] - t[k]) / (f[k + 1] - f[k])
    middle = 0.5 * (crossing[1:] + crossing[:-1])
    expected = 81.5 + (102.0 - 81.5) * middle / 10.0
    # zero crossings interpolated linearly at 5 kHz: period error well below 0.1 %
    np.testing.assert_allclose(1.0 / np.diff(crossing), expected, rtol=1e-3)
    peak_end = np.abs(f[t > 9.98]).max()
    assert peak_end == pytest.approx(2e-3 * (2 * math.pi * 102.0) ** 2, rel=2e-3)
    np.testing.assert_allclose(signals.directions, [[0.0, 0.0, 1.0]])


def test_bad_powertrain_input():
    with pytest.raises(ModelError, match="one of them"):
        EngineOrderForce("engine", 3, 1800.0)
    with pytest.raises(ModelError, match="one of them"):
        EngineOrderForce("engine", 3, 1800.0, unbalance=1e-3, force_amplitude=10.0)
    with pytest.raises(ModelError, match="rpm must be"):
        EngineOrderForce("engine", 3, (0.0, 1800.0), unbalance=1e-3)
    with pytest.raises(ModelError, match="use fs > 204 Hz"):
        EngineOrderForce("engine", 3, (1630.0, 2040.0), unbalance=1e-3).realise(1.0, 200.0)
    with pytest.raises(ModelError, match="direction"):
        EngineOrderForce("engine", 3, 1800.0, unbalance=1e-3, direction="w")
