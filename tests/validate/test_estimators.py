"""H1/H2 transmissibility estimators against the analytic FRF of a simulated SDOF.

The stochastic checks follow the estimator's own error law (Bendat & Piersol, Random Data,
4th ed., eqs. 9.90-9.91): the normalised error ``(|H_est| - |H|) / (|H| eps)`` is about
standard normal where eps < 0.2, so the number of frequencies outside the 95 % interval is
binomial(n, 0.05); a test fails only beyond that binomial's 99.9 % quantile.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal
import scipy.stats

import ridecomfort as rc
from ridecomfort.evaluate.measured import Recording
from ridecomfort.model import Model
from ridecomfort.validate import (
    effective_averages,
    measured_transmissibility,
    random_error,
    read_channels,
    transmissibility,
)
from tests.helpers import sdof_document
from tests.validate._rig import rig_record

FS = 1000.0  # first-order hold of the simulation attenuates |H| by (pi f/fs)^2/3 < 0.2 %
SEGMENT = 4.0  # 0.25 Hz: a quarter of the 1.3 Hz half-power bandwidth (peak bias -1.3 %)
BAND = (0.5, 25.0)


@pytest.fixture(scope="module")
def sdof():
    # f_n = 3.18 Hz, zeta = 0.2
    return Model(sdof_document(mass=100.0, stiffness=4.0e4, damping=1600.0))


def _normalised_errors(estimate, h_true):
    eps = estimate.random_error
    valid = (estimate.f >= BAND[0]) & (estimate.f <= BAND[1]) & (eps < 0.2)
    gain = (np.abs(estimate.H)[valid] / np.abs(h_true[valid]) - 1.0) / eps[valid]
    phase = np.angle(estimate.H[valid] / h_true[valid]) / eps[valid]
    return gain, phase


def _outside_limit(n: int) -> int:
    return int(scipy.stats.binom.ppf(0.999, n, 0.05))


def test_h1_recovers_sdof_frf_within_coherence_bound(sdof):
    x, ys, _ = rig_record(
        sdof, "road", ["mass.z.acc"], fs=FS, duration=200.0, seed=3, output_noise=2.0
    )
    estimate = transmissibility(x, ys["mass.z.acc"], FS, segment_duration=SEGMENT)
    truth = rc.frequency_response(sdof.assemble(), estimate.f, ["road"], ["mass.z.acc"])
    h_true = truth.H[:, 0, 0]
    gain, phase = _normalised_errors(estimate, h_true)
    assert gain.size > 60  # the band is covered
    z95 = scipy.stats.norm.ppf(0.975)
    assert np.sum(np.abs(gain) > z95) <= _outside_limit(gain.size)
    assert np.sum(np.abs(phase) > z95) <= _outside_limit(phase.size)
    # and the interval method says the same thing
    low, high = estimate.magnitude_interval(0.95)
    sel = (estimate.f >= BAND[0]) & (estimate.f <= BAND[1]) & (estimate.random_error < 0.2)
    inside = (np.abs(h_true) >= low) & (np.abs(h_true) <= high)
    assert np.sum(~inside[sel]) <= _outside_limit(int(sel.sum()))


def test_h2_is_unbiased_by_input_noise_where_h1_is_low(sdof):
    # noise on the measured input only: H1 = H S / (S + N) is biased low (Bendat & Piersol
    # eq. 9.61), H2 is not. Displacement output: its spectrum spans 26 dB over the band, so
    # Hann leakage stays far below the random error (an acceleration output rises 40 dB to
    # resonance and leaks into the lowest bins).
    out = "mass.z.disp"
    x, ys, x_true = rig_record(sdof, "road", [out], fs=FS, duration=200.0, seed=4, input_noise=2.0)
    h1 = transmissibility(x, ys[out], FS, segment_duration=SEGMENT)
    h2 = transmissibility(x, ys[out], FS, segment_duration=SEGMENT, estimator="H2")
    h_true = rc.frequency_response(sdof.assemble(), h1.f, ["road"], [out]).H[:, 0, 0]
    gain2, _ = _normalised_errors(h2, h_true)
    assert np.sum(np.abs(gain2) > scipy.stats.norm.ppf(0.975)) <= _outside_limit(gain2.size)
    # H1 / H = S / (S + N) with S, N the input's signal and noise spectra, from the known
    # parts (white noise of 2 x the signal's std over 500 Hz against a 0.2-40 Hz signal:
    # N/S about 4 x 39.8 / 500 = 0.32, H1 / H about 0.76)
    nperseg = int(SEGMENT * FS)
    _, s = scipy.signal.welch(x_true, FS, nperseg=nperseg)
    _, n = scipy.signal.welch(x - x_true, FS, nperseg=nperseg)
    sel = (h1.f >= BAND[0]) & (h1.f <= BAND[1])
    expected = (s / (s + n))[1:][sel]
    ratio = np.abs(h1.H1[sel] / h_true[sel])
    normalised = (ratio / expected - 1.0) / h1.random_error[sel]
    assert np.mean(ratio) < 0.8
    assert np.sum(np.abs(normalised) > scipy.stats.norm.ppf(0.975)) <= _outside_limit(sel.sum())


def test_coherence_is_h1_over_h2(sdof):
    x, ys, _ = rig_record(
        sdof, "road", ["mass.z.acc"], fs=200.0, duration=40.0, seed=1, output_noise=1.0
    )
    estimate = transmissibility(x, ys["mass.z.acc"], 200.0, segment_duration=2.0)
    sel = estimate.f < 30.0
    np.testing.assert_allclose(
        estimate.coherence[sel], (estimate.H1 / estimate.H2).real[sel], rtol=1e-9
    )


def test_effective_averages_without_overlap_is_segment_count():
    w = scipy.signal.get_window("hann", 100)
    assert effective_averages(1000, 100, 0, w) == 10.0


def test_effective_averages_hann_half_overlap_after_welch_1967():
    # rho_1 = sum w_n w_{n+N/2} / sum w_n^2 = 1/6 for a Hann window, and K = 19 segments:
    # n_d = 19 / (1 + 2 (1 - 1/19) (1/6)^2) (Welch 1967, eq. 10)
    w = scipy.signal.get_window("hann", 100)
    expected = 19 / (1 + 2 * (1 - 1 / 19) / 36)
    assert effective_averages(1000, 100, 50, w) == pytest.approx(expected, rel=1e-3)


def test_random_error_formula_after_bendat_piersol_table_9_6():
    # gamma^2 = 0.5, n_d = 50: sqrt(0.5) / (sqrt(0.5) * sqrt(100)) = 0.1
    assert random_error(0.5, 50)[()] == pytest.approx(0.1)
    assert random_error(1.0, 10)[()] == 0.0


def test_reads_csv_with_named_channels(tmp_path, sdof):
    x, ys, _ = rig_record(sdof, "road", ["mass.z.acc"], fs=200.0, duration=30.0, seed=2)
    path = tmp_path / "rig.csv"
    t = np.arange(x.size) / 200.0
    np.savetxt(
        path,
        np.column_stack([t, x, ys["mass.z.acc"]]),
        delimiter=",",
        header="time [s],rig,seat_acc",
        comments="# shake rig test\n",
    )
    recording = read_channels(path)
    assert set(recording.channels) == {"rig", "seat_acc"}
    assert recording.fs == pytest.approx(200.0)
    result = measured_transmissibility(
        path, "rig=road", ["seat_acc=mass.z.acc"], segment_duration=2.0
    )
    path_estimate = result["mass.z.acc"]
    assert (path_estimate.input, path_estimate.output) == ("road", "mass.z.acc")
    direct = transmissibility(x, ys["mass.z.acc"], 200.0, segment_duration=2.0)
    np.testing.assert_allclose(path_estimate.H1, direct.H1, rtol=1e-6)


# --- bad input ------------------------------------------------------------------------


def test_unknown_channel_names_the_valid_ones():
    recording = Recording(100.0, {"rig": np.zeros(1000), "body": np.zeros(1000)}, 0.0, "r.csv")
    with pytest.raises(rc.ModelError, match=r"unknown output channel 'bdy'.*did you mean 'body'"):
        measured_transmissibility(recording, "rig", ["bdy"], segment_duration=1.0)
    with pytest.raises(rc.ModelError, match=r"unknown input channel 'front'.*valid: body, rig"):
        measured_transmissibility(recording, "front", ["body"], segment_duration=1.0)


def test_mismatched_sampling_is_refused():
    rng = np.random.default_rng(0)
    a = Recording(100.0, {"rig": rng.standard_normal(1000)}, 0.0, "input.csv")
    b = Recording(128.0, {"body": rng.standard_normal(1280)}, 0.0, "output.csv")
    with pytest.raises(rc.ModelError, match=r"mismatched sampling.*100 Hz.*128 Hz"):
        measured_transmissibility([a, b], "rig", ["body"], segment_duration=1.0)
    c = Recording(100.0, {"body": rng.standard_normal(900)}, 0.0, "output.csv")
    with pytest.raises(rc.ModelError, match=r"mismatched sampling.*1000 samples.*900 samples"):
        measured_transmissibility([a, c], "rig", ["body"], segment_duration=1.0)
    with pytest.raises(rc.ModelError, match="input has 1000 samples, the output 900"):
        transmissibility(a.channels["rig"], c.channels["body"], 100.0, segment_duration=1.0)


def test_too_little_data_for_the_resolution():
    rng = np.random.default_rng(0)
    x = rng.standard_normal(1000)  # 10 s at 100 Hz
    with pytest.raises(
        rc.ModelError,
        match=r"too little data for a resolution of 0.1 Hz.*"
        r"lasts 10 s.*segment_duration <= 6.66667 s",
    ):
        transmissibility(x, x, 100.0, segment_duration=10.0)


def test_unknown_window_and_estimator():
    x = np.random.default_rng(0).standard_normal(1000)
    with pytest.raises(rc.ModelError, match="unknown window 'hanning2'; valid: hann"):
        transmissibility(x, x, 100.0, segment_duration=1.0, window="hanning2")
    with pytest.raises(rc.ModelError, match="unknown estimator 'H3'; valid: H1, H2"):
        transmissibility(x, x, 100.0, segment_duration=1.0, estimator="H3")


def test_low_coherence_says_where(sdof):
    rng = np.random.default_rng(5)
    x = rng.standard_normal(20000)
    y = scipy.signal.lfilter(*scipy.signal.butter(4, 20.0, fs=200.0), x)
    y = y + 0.05 * rng.standard_normal(x.size)  # output noise dominates above ~30 Hz
    estimate = transmissibility(x, y, 200.0, segment_duration=2.0, output="body")
    estimate.check_coherence(0.9, band=(1.0, 15.0))  # fine below the filter's corner
    with pytest.raises(
        rc.ModelError,
        match=r"coherence of body / input is below 0.9 in "
        r"[0-9.]+-100 Hz \(lowest 0\.\d\d\)",
    ):
        estimate.check_coherence(0.9)
