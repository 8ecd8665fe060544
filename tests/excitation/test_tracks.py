"""Tracks and axles: coherence models, the cross-spectral matrix, delays, realisations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.signal import coherence, csd, welch

from ridecomfort import ModelError
from ridecomfort.excitation import (
    COHERENCE_MODELS,
    ISO8608,
    ParametricCoherence,
    PSDSpectrum,
    RandomRoad,
    SpeedProfile,
    isotropic_coherence,
    road_profiles,
)
from tests.excitation.welch_bands import assert_bands_match, octave_bands

CAR = {  # wheelbase 2.9 m, track 1.6 m
    "axle1.left": (1.3, 0.8),
    "axle1.right": (1.3, -0.8),
    "axle2.left": (-1.6, 0.8),
    "axle2.right": (-1.6, -0.8),
}


# ------------------------------------------------------------------ coherence models


@pytest.mark.parametrize("waviness", [2.0, 2.5, 3.0])
@pytest.mark.parametrize(("n", "b"), [(0.02, 1.6), (0.1, 1.6), (0.3, 0.9), (0.05, 3.0)])
def test_isotropic_coherence_against_the_two_dimensional_spectrum(n, b, waviness):
    """An isotropic surface with 2-D PSD ∝ κ^-(w+1) has track PSD ∝ ∫ S2 dm and track
    cross-PSD ∝ ∫ S2 cos(2π m b) dm; the closed form must equal their ratio."""

    def spectrum(m):
        return (n**2 + m**2) ** (-(waviness + 1) / 2)

    track = quad(spectrum, 0, np.inf)[0]
    cross = quad(spectrum, 0, np.inf, weight="cos", wvar=2 * math.pi * b)[0]
    assert isotropic_coherence(n, b, waviness) == pytest.approx(cross / track, rel=1e-6)


@settings(max_examples=50, deadline=None)
@given(
    n=st.floats(1e-3, 5.0),
    b=st.floats(0.0, 5.0),
    db=st.floats(0.01, 2.0),
    model=st.sampled_from(["isotropic", "parametric", "first_order"]),
)
def test_coherence_is_one_at_zero_separation_and_falls_with_separation(n, b, db, model):
    coherence_model = COHERENCE_MODELS[model](ISO8608("C"))
    near, far = coherence_model(n, b), coherence_model(n, b + db)
    assert float(coherence_model(n, 0.0)) == 1.0
    assert 0.0 <= far <= near + 1e-12 <= 1.0 + 1e-12


def test_parametric_coherence_after_reference_4_4():
    """ξ = (1 + (Ω b / ω_p)^w)^-p with the class C preset ω_p = 3.0, p = 1.3, a = 1."""
    model = ParametricCoherence.for_class("C")
    omega, b = 2.0, 1.5
    xi = (1 + (omega * b / 3.0) ** 2) ** -1.3
    assert model(omega / (2 * math.pi), b) ** 2 == pytest.approx(xi, rel=1e-12)
    assert ParametricCoherence.for_class("G")(0.1, 1.5) == 0.0  # F–H uncorrelated


# ------------------------------------------------------------------ spectral interface


@settings(max_examples=40, deadline=None)
@given(
    positions=st.lists(
        st.tuples(st.floats(-8.0, 8.0), st.floats(-1.5, 1.5)), min_size=1, max_size=6
    ),
    speed=st.floats(1.0, 50.0),
    model=st.sampled_from(["isotropic", "parametric", "first_order", "uncorrelated"]),
)
def test_cross_spectral_matrix_is_hermitian_positive_semidefinite(positions, speed, model):
    inputs = {f"in{i}": p for i, p in enumerate(positions)}
    f = np.linspace(0.0, 40.0, 81)
    s = ISO8608("C", coherence=model).cross_spectral_density(inputs, speed, f)
    assert s.shape == (f.size, len(inputs), len(inputs))
    np.testing.assert_allclose(s, np.conj(np.swapaxes(s, -1, -2)), atol=1e-18)
    smallest = np.linalg.eigvalsh(s).min(axis=-1)
    assert np.all(smallest >= -1e-9 * np.abs(s).max())


def test_cross_spectral_matrix_entries_and_wheelbase_phase():
    road = ISO8608("C")
    f = np.array([0.5, 2.0, 7.0])
    v = 20.0
    s = road.cross_spectral_density(CAR, v, f)
    g = road.psd(f / v) / v
    np.testing.assert_allclose(s[:, 0, 0].real, g, rtol=1e-12)
    # rear row, front column: the rear sees the front's road 2.9 m / v later
    np.testing.assert_allclose(s[:, 2, 0], g * np.exp(-2j * np.pi * f * 2.9 / v), rtol=1e-12)
    rho = isotropic_coherence(f / v, 1.6, 2.0)
    np.testing.assert_allclose(s[:, 1, 0], g * rho, rtol=1e-12)
    many = road.cross_spectral_density(CAR, [10.0, v], f)
    assert many.shape == (2, 3, 4, 4)
    np.testing.assert_allclose(many[1], s)


# ------------------------------------------------------------------ time interface


def test_wheelbase_delay_by_cross_correlation_peak():
    road = ISO8608("C")
    v, fs = 13.0, 500.0
    signals = road.realise({"front": (1.3, 0.0), "rear": (-1.6, 0.0)}, v, 120.0, fs, seed=2)
    front, rear = signals["front.disp"], signals["rear.disp"]
    n = front.size
    spectrum = np.fft.rfft(rear, 2 * n) * np.conj(np.fft.rfft(front, 2 * n))
    correlation = np.fft.irfft(spectrum)
    lag = int(np.argmax(correlation[:n]))
    assert lag == round(2.9 / v * fs)  # 111.5 -> peak within one sample of the true delay


def test_same_track_reaches_every_axle_exactly_delayed():
    """Delay Δx/v of exactly 150 samples: the rear input is the front input shifted."""
    road = ISO8608("D")
    signals = road.realise({"front": (1.5, 0.8), "rear": (-1.5, 0.8)}, 20.0, 10.0, 1000.0, seed=0)
    np.testing.assert_allclose(
        signals["rear.disp"][150:], signals["front.disp"][:-150], rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        signals["rear.vel"][150:], signals["front.vel"][:-150], rtol=0, atol=1e-10
    )


def test_velocity_is_the_derivative_of_the_displacement():
    signals = ISO8608("C").realise(CAR, 10.0, 20.0, 2000.0, seed=5)
    for name in CAR:
        z, v = signals[f"{name}.disp"], signals[f"{name}.vel"]
        central = np.gradient(z, 1 / 2000.0)[1:-1]
        # central differences err by (2π f Δt)^2 / 6 = 1.3e-3 at the band top (28.3 Hz)
        error = np.sqrt(np.mean((central - v[1:-1]) ** 2)) / np.std(v)
        assert error < 2e-3


def test_realised_cross_spectrum_phase_matches_the_model():
    road = ISO8608("C", coherence="uncorrelated")
    v, fs = 20.0, 200.0
    signals = road.realise({"front": (1.5, 0.0), "rear": (-1.5, 0.0)}, v, 600.0, fs, seed=3)
    # scipy's csd(x, y) estimates E[conj(X) Y]: csd(front, rear) estimates S[rear, front]
    f, s_rf = csd(signals["front.disp"], signals["rear.disp"], fs=fs, nperseg=2048)
    model = road.cross_spectral_density({"front": (1.5, 0.0), "rear": (-1.5, 0.0)}, v, f)
    band = (f > 1.0) & (f < 40.0)
    phase_error = np.angle(s_rf[band] / model[band, 1, 0])
    # both inputs read the same track (coherence 1), so the Welch phase has no random
    # scatter; what remains is leakage from the delay shifting the content within each
    # 2048-sample segment (30 samples, 1.5 %): a few hundredths of a radian at most
    assert np.max(np.abs(phase_error)) < 0.03
    assert np.median(np.abs(phase_error)) < 0.005


@pytest.mark.parametrize("model", ["isotropic", "parametric", "first_order"])
@pytest.mark.parametrize("method", ["harmonic", "ifft"])
def test_realised_left_right_coherence_matches_the_model(model, method):
    road = ISO8608("B", coherence=model)
    left, right = road_profiles(
        road, 20_000.0, 0.1, {"left": 0.8, "right": -0.8}, seed=7, method=method
    )
    segment = 2048  # 204.8 m
    n, gamma2 = coherence(left.z, right.z, fs=10.0, nperseg=segment)
    segments = 2 * left.z.size // segment - 1
    expected = COHERENCE_MODELS[model](road)(n, 1.6) ** 2
    for band in octave_bands(n, 0.03, 2.5, per_octave=2):
        g2 = expected[band].mean()
        # magnitude-squared coherence estimate: bias (1-γ²)²/ν, s.d. √2 γ(1-γ²)/√ν with
        # ν ≈ K·M/1.5 (Carter, Knapp & Nuttall 1973); four s.d. plus a 0.02 floor
        nu = segments * band.size / 1.5
        tolerance = (1 - g2) ** 2 / nu + 4 * math.sqrt(2 * g2) * (1 - g2) / math.sqrt(nu) + 0.02
        assert abs(gamma2[band].mean() - g2) < tolerance


def test_two_track_profiles_each_reproduce_the_track_psd():
    road = ISO8608("C")
    tracks = road_profiles(road, 10_000.0, 0.05, [0.8, -0.8], seed=1)
    for track in tracks:
        n, psd = welch(track.z, fs=20.0, nperseg=4096)
        assert_bands_match(n, psd, road.psd(n), 0.05, 2.0, 2 * track.z.size // 4096 - 1)


def test_random_road_with_a_user_spectrum():
    spectrum = PSDSpectrum(lambda n: 1e-6 * n**-2.0, (0.02, 3.0))
    road = RandomRoad(spectrum, coherence="identical")
    s = road.cross_spectral_density(CAR, 15.0, [1.0, 5.0])
    np.testing.assert_allclose(s[:, 0, 1], s[:, 0, 0])  # identical tracks
    signals = road.realise(CAR, 15.0, 5.0, 200.0, seed=0, method="ifft")
    np.testing.assert_allclose(signals["axle1.left.disp"], signals["axle1.right.disp"], atol=1e-12)


# ------------------------------------------------------------------ speed profile


def test_speed_profile_time_and_distance():
    profile = SpeedProfile(distance=[0.0, 300.0, 1000.0], speed=[10.0, 25.0, 25.0])
    exact = quad(lambda s: 1.0 / np.interp(s, [0, 300, 1000], [10, 25, 25]), 0, 1000, points=[300])[
        0
    ]
    assert profile.duration == pytest.approx(exact, rel=1e-10)
    s, v = profile.at_times([0.0, profile.duration])
    assert s == pytest.approx([0.0, 1000.0])
    assert v == pytest.approx([10.0, 25.0])


def test_speed_profile_over_the_railway_seed_78_km_line():
    """The railway seed's 78 km line at varying speed (its Fig. 22 is not tabulated: these
    break points are illustrative). Time follows ∫ ds / v(s) exactly."""
    distance = np.array([0.0, 5e3, 20e3, 40e3, 60e3, 78e3])
    speed = np.array([40.0, 90.0, 70.0, 100.0, 60.0, 80.0]) / 3.6
    profile = SpeedProfile(distance, speed)
    fine = np.linspace(0.0, 78e3, 2_000_001)
    assert profile.duration == pytest.approx(
        np.trapezoid(1 / np.interp(fine, distance, speed), fine), rel=1e-6
    )
    t = np.linspace(0.0, profile.duration, 1001)
    s, _ = profile.at_times(t)
    assert np.all(np.diff(s) > 0.0) and s[-1] == pytest.approx(78e3)


def test_realise_with_a_speed_profile():
    road = ISO8608("C")
    profile = SpeedProfile([0.0, 200.0], [10.0, 30.0])
    signals = road.realise({"front": (1.5, 0.0), "rear": (-1.5, 0.0)}, profile, None, 500.0, seed=1)
    assert signals.t[-1] == pytest.approx(profile.duration, abs=1 / 500.0)
    assert signals.speed[0] == pytest.approx(10.0) and signals.speed[-1] == pytest.approx(
        30.0, rel=1e-3
    )
    central = np.gradient(signals["front.disp"], 1 / 500.0)[1:-1]
    v = signals["front.vel"][1:-1]
    # (2π f Δt)^2/6 at the band top (85 Hz at 30 m/s, fs 500) is 0.19: compare below 15 m/s
    slow = signals.speed[1:-1] < 15.0
    assert np.sqrt(np.mean((central - v)[slow] ** 2)) / np.std(v[slow]) < 0.05
    # the rear wheel reads the road the front wheel read, 3 m later along the track
    s = signals.distance
    k = np.searchsorted(s, 100.0)
    back = np.interp(s[k] + 3.0, s, signals["rear.disp"])
    # (np.interp between samples 0.04 m apart errs by up to (π n Δs)^2/2 ≈ 6 % on the
    # 2.83 cycles/m content, a small part of the r.m.s.)
    assert back == pytest.approx(signals["front.disp"][k], abs=0.02 * road.rms())


# ------------------------------------------------------------------ bad input


def test_bad_interface_input():
    road = ISO8608("C")
    f = [1.0, 2.0]
    with pytest.raises(ModelError, match="speed must be positive"):
        road.cross_spectral_density(CAR, 0.0, f)
    with pytest.raises(ModelError, match="speed must be positive"):
        road.cross_spectral_density(CAR, [10.0, -1.0], f)
    with pytest.raises(ModelError, match="inputs is empty"):
        road.cross_spectral_density({}, 10.0, f)
    with pytest.raises(ModelError, match="position"):
        road.cross_spectral_density({"a": (1.0,)}, 10.0, f)
    with pytest.raises(ModelError, match="vertically only"):
        road.cross_spectral_density({"a": {"position": (0, 0.8), "direction": "y"}}, 10.0, f)
    with pytest.raises(ModelError, match=r"use fs > 113.2 Hz"):
        road.realise(CAR, 20.0, 1.0, 100.0, seed=0)
    with pytest.raises(ModelError, match="pass seed="):
        road.realise(CAR, 20.0, 1.0, 1000.0)
    with pytest.raises(ModelError, match="shaped_noise"):
        road.realise(CAR, 20.0, 1.0, 1000.0, seed=0, method="shaped_noise")
    with pytest.raises(ModelError, match="duration must be positive"):
        road.realise(CAR, 20.0, 0.0, 1000.0, seed=0)
    with pytest.raises(ModelError, match="distances must increase"):
        SpeedProfile([0.0, 10.0, 10.0], [1.0, 2.0, 3.0])
    with pytest.raises(ModelError, match="positive everywhere"):
        SpeedProfile([0.0, 10.0], [1.0, 0.0])
    with pytest.raises(ModelError, match="did you mean 'isotropic'"):
        RandomRoad(ISO8608("C"), coherence="isotropc")
