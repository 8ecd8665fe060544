"""The railway seed's ISO index (its eq. 4) and section averages (its Table 9)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ridecomfort.evaluate import iso8041, railway


def test_iso_index_after_railway_seed_eq_4():
    """Steady sines: each 5 s window holds sqrt((1.4 a_xWd)^2 + (1.4 a_yWd)^2 + a_zWb^2)."""
    fs = 400.0
    t = np.arange(int(60 * fs)) / fs
    ax, ay, az = (a * np.sin(2 * np.pi * f * t) for a, f in ((0.1, 1.0), (0.15, 2.0), (0.2, 5.0)))
    series = railway.iso_index(ax, ay, az, fs)
    awx = 0.1 * abs(iso8041.weighting("Wd", 1.0)) / math.sqrt(2)
    awy = 0.15 * abs(iso8041.weighting("Wd", 2.0)) / math.sqrt(2)
    awz = 0.2 * abs(iso8041.weighting("Wb", 5.0)) / math.sqrt(2)
    expected = math.sqrt((1.4 * awx) ** 2 + (1.4 * awy) ** 2 + awz**2)
    assert series.time.tolist() == [5.0 * (k + 1) for k in range(12)]
    # windows after the high pass has settled; 400 Hz realisation within 0.01 % at 1-5 Hz
    np.testing.assert_allclose(series.index[4:], expected, rtol=2e-3)


def test_section_averages_after_railway_seed_table_9():
    """Means per 10 km section, by hand: [1, 2, 3] -> 2 in 0-10 km, [10] in 10-20 km, none
    in 20-30 km, [4, 6] -> 5 in 30-40 km."""
    position = np.array([1000.0, 5000.0, 9999.0, 15000.0, 30000.0, 39000.0])
    values = np.array([1.0, 2.0, 3.0, 10.0, 4.0, 6.0])
    start, mean, count = railway.section_averages(position, values, 10_000.0)
    assert start.tolist() == [0.0, 10_000.0, 20_000.0, 30_000.0]
    assert count.tolist() == [3, 1, 0, 2]
    np.testing.assert_array_equal(mean, [2.0, 10.0, np.nan, 5.0])
    with pytest.raises(ValueError, match="one length"):
        railway.section_averages(position, values[:-1])
