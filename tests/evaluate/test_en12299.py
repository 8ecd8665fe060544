"""EN 12299 mean comfort (N_MV, N_VD, N_VA) and continuous comfort."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ridecomfort import ModelError
from ridecomfort.evaluate import en12299, iso8041


def test_mean_comfort_index_after_reference_7_4():
    assert en12299.mean_comfort_index(0.10, 0.15, 0.20) == pytest.approx(1.6155, abs=5e-5)
    assert en12299.mean_comfort_label(1.6155) == "good"


def test_complete_method_indices_after_reference_7_4():
    assert en12299.mean_comfort_nvd_index(0.05, 0.08, 0.10, 0.15) == pytest.approx(1.5749, abs=5e-5)
    assert en12299.mean_comfort_nva_index(0.20, 0.15, 0.18, 0.12) == pytest.approx(1.7486, abs=5e-5)


@pytest.mark.parametrize(
    ("index", "label"),
    [(0.99, "very good"), (1.0, "good"), (2.0, "moderate"), (4.0, "poor"), (5.0, "very poor")],
)
def test_mean_comfort_scale_after_uic_513(index, label):
    assert en12299.mean_comfort_label(index) == label


def test_mean_comfort_of_a_synthetic_signal_worked_by_hand():
    """100 s at 1 kHz = 20 blocks of 5 s. x: 0.2 m/s^2 sine at 2 Hz, y: 0.3 at 1 Hz, both
    steady; z: 8 Hz sine whose amplitude steps per block, A_k = 0.1 (1 + k/19) m/s^2.

    By hand: a block's weighted r.m.s. is A |W(f)| / sqrt(2). For x and y every block is the
    same, so P95 is that value. For z the sorted block values are v_k = c (1 + k/19) and
    numpy's linear percentile sits at rank 0.95 * 19 = 18.05, so P95 = c (1 + 18.05/19).
    N_MV = 6 sqrt(x^2 + y^2 + z^2)."""
    fs = 1000.0
    t = np.arange(int(100 * fs)) / fs
    block = np.minimum((t // 5.0).astype(int), 19)
    ax = 0.2 * np.sin(2 * np.pi * 2.0 * t)
    ay = 0.3 * np.sin(2 * np.pi * 1.0 * t)
    az = 0.1 * (1 + block / 19) * np.sin(2 * np.pi * 8.0 * t)
    x95 = 0.2 * abs(iso8041.weighting("Wd", 2.0)) / math.sqrt(2)
    y95 = 0.3 * abs(iso8041.weighting("Wd", 1.0)) / math.sqrt(2)
    z95 = 0.1 * abs(iso8041.weighting("Wb", 8.0)) / math.sqrt(2) * (1 + 18.05 / 19)
    by_hand = 6 * math.sqrt(x95**2 + y95**2 + z95**2)
    result = en12299.mean_comfort(ax, ay, az, fs)
    # the 1 kHz realisation is within 0.01 % at 1-8 Hz; the high pass's start-up moves only the
    # first block, and the amplitude steps of z spread < 0.1 % into the next block
    assert result.a_xp95 == pytest.approx(x95, rel=2e-3)
    assert result.a_yp95 == pytest.approx(y95, rel=2e-3)
    assert result.a_zp95 == pytest.approx(z95, rel=2e-3)
    assert result.index == pytest.approx(by_hand, rel=2e-3)


def test_block_rms_drops_the_incomplete_block_and_refuses_short_signals():
    values = en12299.block_rms(np.ones(12_500), 1000.0)
    assert values.shape == (2,)
    with pytest.raises(ModelError, match="shorter than the block duration of 5.0 s"):
        en12299.block_rms(np.ones(4000), 1000.0)


def test_continuous_comfort_is_the_5_s_running_rms():
    fs = 500.0
    t = np.arange(int(60 * fs)) / fs
    time, cc = en12299.continuous_comfort(0.4 * np.sin(2 * np.pi * 4.0 * t), fs, "z")
    assert time[0] == pytest.approx(5.0)
    steady = 0.4 * abs(iso8041.weighting("Wb", 4.0)) / math.sqrt(2)
    # the 500 Hz realisation (interpolated x3) is within 0.1 % at 4 Hz; whole periods in 5 s
    assert cc[-1] == pytest.approx(steady, rel=1e-3)
    with pytest.raises(ModelError, match="unknown floor axis 'roll'"):
        en12299.continuous_comfort(t, fs, "roll")
