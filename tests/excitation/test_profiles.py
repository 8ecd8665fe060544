"""Measured profiles: CSV with units, gaps, resampling, detrending, PSD, classification."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
from scipy.signal import welch

from ridecomfort import ModelError
from ridecomfort.excitation import (
    ISO8608,
    ISO8608_CLASSES,
    MeasuredRoad,
    Profile,
    classify_iso8608,
    estimate_psd,
    fill_gaps,
    read_profile_csv,
    road_profiles,
    write_profiles_csv,
)
from tests.excitation.welch_bands import octave_bands, welch_band_tolerance

DATA = resources.files("ridecomfort.excitation") / "data"


def _write(path, text):
    path.write_text(text)
    return path


# ------------------------------------------------------------------ classification


@pytest.mark.parametrize("letter", list(ISO8608_CLASSES))
def test_profile_made_from_a_class_is_classified_back_into_it(letter, tmp_path):
    """Made, written as a 'measured' CSV in mm, read back and classified."""
    road = ISO8608(letter)
    profile = road.profile(1000.0, 0.05, seed=list(ISO8608_CLASSES).index(letter))
    path = write_profiles_csv(tmp_path / "scan.csv", [profile], unit="mm")
    measured = read_profile_csv(path).profiles[0]
    result = classify_iso8608(measured)
    assert result.road_class == letter
    # band-averaged Welch PSD over ~27 one-third-octave bands of a 1 km profile: the
    # geometric-mean fit is good to a few per cent; the class limits are a factor 2 away
    assert result.gd_n0 == pytest.approx(road.gd_n0, rel=0.15)


def test_waviness_is_fitted_when_asked():
    for waviness in (1.8, 2.0, 2.6):
        road = ISO8608(gd_n0=256e-6, waviness=waviness)
        result = classify_iso8608(road.profile(4000.0, 0.05, seed=3), fit_waviness=True)
        assert result.waviness_fitted
        assert result.waviness == pytest.approx(waviness, abs=0.08)
        assert result.gd_n0 == pytest.approx(256e-6, rel=0.15)
    fixed = classify_iso8608(road.profile(4000.0, 0.05, seed=3))
    assert fixed.waviness == 2.0 and not fixed.waviness_fitted


def test_example_profile_file_is_classified_as_made():
    road = read_profile_csv(DATA / "example_profile.csv", track_y={"left": 0.8, "right": -0.8})
    assert any("NOT A MEASUREMENT" in line for line in road.provenance)
    assert [classify_iso8608(p).road_class for p in road.profiles] == ["B", "B"]


def test_classification_errors_name_the_needed_spacing():
    coarse = ISO8608("C").profile(1000.0, 0.16, seed=0)
    with pytest.raises(ModelError, match="at most 0.1413 m"):
        classify_iso8608(coarse, spatial_frequency_range=(0.05, 2.83))
    with pytest.raises(ModelError, match="less than an octave"):
        classify_iso8608(Profile(x=np.arange(20) * 0.05, z=np.sin(np.arange(20))))
    uneven = Profile(x=np.array([0.0, 0.1, 0.3, 0.4]), z=np.zeros(4))
    with pytest.raises(ModelError, match="resample"):
        classify_iso8608(uneven)


# ------------------------------------------------------------------ PSD estimate


def test_estimated_psd_is_in_m3_against_the_target():
    road = ISO8608("D")
    profile = road.profile(8000.0, 0.05, seed=2)
    spectrum = estimate_psd(profile, segment_length=204.8)
    assert spectrum.segment_length == pytest.approx(204.8)
    for band in octave_bands(spectrum.n, 0.05, 2.0):
        ratio = spectrum.psd[band].mean() / road.psd(spectrum.n[band]).mean()
        assert abs(ratio - 1) < welch_band_tolerance(spectrum.n_segments, band.size)


# ------------------------------------------------------------------ CSV, units, gaps


def test_csv_units_are_converted(tmp_path):
    path = _write(
        tmp_path / "p.csv", "# a comment\ndistance (km),left [mm]\n0,1\n0.001,2\n0.002,-3\n"
    )
    road = read_profile_csv(path)
    profile = road.profiles[0]
    np.testing.assert_allclose(profile.x, [0.0, 1.0, 2.0])
    np.testing.assert_allclose(profile.z, [0.001, 0.002, -0.003])
    assert road.provenance == ("a comment",)
    plain = _write(tmp_path / "q.csv", "distance [m],z\n0,1\n1,2\n")
    assert read_profile_csv(plain, units={"z": "cm"}).profiles[0].z[1] == pytest.approx(0.02)


def test_csv_round_trip(tmp_path):
    tracks = road_profiles(ISO8608("C"), 50.0, 0.05, {"left": 0.8, "right": -0.8}, seed=0)
    path = write_profiles_csv(tmp_path / "r.csv", tracks, unit="mm", comment="test")
    back = read_profile_csv(path, track_y={"left": 0.8, "right": -0.8})
    for original, read in zip(tracks, back.profiles, strict=True):
        np.testing.assert_allclose(read.z, original.z, rtol=1e-8, atol=1e-12)
        assert read.y == original.y and read.name == original.name


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("distance [m],z\n0,1\n", "has no unit"),
        ("distance [m],z [mm]\n0,1\n1,abc\n", "line 3, column 'z': cannot read 'abc'"),
        ("distance [m],z [mm]\n0,1\n2,2\n1,3\n", r"not sorted: 1 m \(sample 2\) follows 2 m"),
        ("distance [m],z [mm]\n0,1\n1,2\n1,3\n", "duplicated distance 1 m"),
        ("distance [m],z [mm]\n0,1\n1,\n2,3\n", "1 missing elevations, first at x = 1 m"),
        ("distance [m],z [kg]\n0,1\n1,2\n", "expected length"),
        ("distance [m],l [mm],r [mm]\n0,1,1\n1,2,2\n", "give their lateral positions"),
        ("distance [m],z [mm]\n", "no data rows"),
    ],
)
def test_bad_csv_files(tmp_path, text, message):
    path = _write(tmp_path / "bad.csv", text)
    with pytest.raises(ModelError, match=message) as error:
        read_profile_csv(path)
    assert str(path) in str(error.value)


def test_gaps_filled_or_refused(tmp_path):
    path = _write(tmp_path / "gap.csv", "distance [m],z [mm]\n0,1\n1,nan\n2,3\n3,\n4,5\n")
    with pytest.raises(ModelError, match="gaps='interpolate'"):
        read_profile_csv(path)
    filled = read_profile_csv(path, gaps="interpolate").profiles[0]
    np.testing.assert_allclose(filled.z, [0.001, 0.002, 0.003, 0.004, 0.005])
    with pytest.raises(ModelError, match="starts with missing"):
        fill_gaps([0, 1, 2], [np.nan, 1.0, 2.0])
    with pytest.raises(ModelError, match="did you mean 'interpolate'"):
        fill_gaps([0, 1, 2], [0.0, 1.0, 2.0], gaps="interpolat")


def test_profile_refuses_nan_unsorted_duplicates():
    with pytest.raises(ModelError, match="missing \\(NaN\\) at 1 samples, first at x = 1 m"):
        Profile(x=[0.0, 1.0, 2.0], z=[0.0, np.nan, 0.0])
    with pytest.raises(ModelError, match="not sorted"):
        Profile(x=[0.0, 2.0, 1.0], z=[0.0, 0.0, 0.0])
    with pytest.raises(ModelError, match="duplicated distance 1 m"):
        Profile(x=[0.0, 1.0, 1.0], z=[0.0, 0.0, 0.0])


# ------------------------------------------------------------------ resample, detrend


def test_resample_keeps_long_waves_and_removes_what_would_alias():
    x = np.arange(0.0, 200.0, 0.01)
    long_wave = 0.01 * np.sin(2 * np.pi * x / 5.0)
    short_wave = 0.002 * np.sin(2 * np.pi * x / 0.12)  # above the 0.1 m grid's Nyquist
    profile = Profile(x=x, z=long_wave + short_wave)
    coarse = profile.resample(0.1)
    assert coarse.spacing == pytest.approx(0.1)
    expected = 0.01 * np.sin(2 * np.pi * coarse.x / 5.0)
    inner = slice(50, -50)  # away from the filter's end transients
    assert np.max(np.abs(coarse.z[inner] - expected[inner])) < 2e-4  # 10 % of the short wave
    aliased = profile.resample(0.1, anti_alias=False)
    assert np.max(np.abs(aliased.z[inner] - expected[inner])) > 1e-3


def test_detrend_removes_grade_and_curve():
    x = np.linspace(0.0, 100.0, 1001)
    bump = 0.003 * np.sin(2 * np.pi * x / 10.0)
    graded = Profile(x=x, z=0.02 * x + 1.0 + bump)
    assert graded.detrend("linear").rms() == pytest.approx(
        np.std(bump - np.polyval(np.polyfit(x, bump, 1), x)), rel=1e-9
    )
    curved = Profile(x=x, z=1e-4 * (x - 40.0) ** 2 + bump)
    assert curved.detrend("quadratic").rms() < 1.01 * bump.std()
    with pytest.raises(ModelError, match="did you mean 'linear'"):
        graded.detrend("lineer")


# ------------------------------------------------------------------ measured road excitation


def test_measured_road_delays_and_velocity():
    tracks = road_profiles(ISO8608("C"), 300.0, 0.05, {"left": 0.8, "right": -0.8}, seed=4)
    road = MeasuredRoad(tracks)
    inputs = {"fl": (1.5, 0.8), "rl": (-1.5, 0.8), "fr": (1.5, -0.8)}
    signals = road.realise(inputs, 20.0, 10.0, 1000.0)
    np.testing.assert_allclose(signals["rl.disp"][150:], signals["fl.disp"][:-150], atol=1e-12)
    # at t = 0 the rear input is at the profile start: it reads the left track's first sample
    assert signals["rl.disp"][0] == pytest.approx(tracks[0].z[0])
    assert signals["fr.disp"][0] == pytest.approx(
        np.interp(3.0, tracks[1].x, tracks[1].z), abs=1e-4
    )
    central = np.gradient(signals["fl.disp"], 1e-3)[1:-1]
    assert np.sqrt(np.mean((central - signals["fl.vel"][1:-1]) ** 2)) < 0.01 * np.std(
        signals["fl.vel"]
    )
    with pytest.raises(ModelError, match="profile covers"):
        road.realise(inputs, 20.0, 20.0, 1000.0)
    padded = road.realise(inputs, 20.0, 20.0, 1000.0, outside="zero")
    assert np.all(padded["fl.disp"][-100:] == 0.0)


def test_measured_road_cross_spectrum_against_the_road_it_was_made_from():
    model = ISO8608("C")
    tracks = road_profiles(model, 10_000.0, 0.05, {"left": 0.8, "right": -0.8}, seed=6)
    road = MeasuredRoad(tracks)
    inputs = {"fl": (1.3, 0.8), "fr": (1.3, -0.8), "rl": (-1.6, 0.8)}
    f = np.linspace(1.0, 30.0, 59)
    measured = road.cross_spectral_density(inputs, 20.0, f, segment_length=204.8)
    expected = model.cross_spectral_density(inputs, 20.0, f)
    ratio = measured[:, 0, 0].real / expected[:, 0, 0].real
    # single bins of a Welch estimate with ~97 segments: s.d. ≈ sqrt(1.056/97) = 10 %
    assert np.all(np.abs(ratio - 1) < 0.45) and abs(np.mean(ratio) - 1) < 0.05
    phase = np.angle(measured[:, 2, 0] / expected[:, 2, 0])
    assert np.median(np.abs(phase)) < 0.05
    with pytest.raises(ModelError, match="spacing below 0.05 m"):
        road.cross_spectral_density(inputs, 20.0, [200.0])


def test_measured_road_needs_a_track_for_each_input():
    road = MeasuredRoad(
        (
            Profile(x=[0.0, 1.0, 2.0], z=[0.0, 0.0, 0.0], y=0.8, name="l"),
            Profile(x=[0.0, 1.0, 2.0], z=[0.0, 0.0, 0.0], y=-0.8, name="r"),
        )
    )
    with pytest.raises(ModelError, match="equally far"):
        road.realise({"centre": (0.0, 0.0)}, 1.0, 0.5, 10.0)
    with pytest.raises(ModelError, match="no y track"):
        road.realise({"a": {"position": (0.0, 0.8), "direction": "y"}}, 1.0, 0.5, 10.0)


def test_welch_of_a_profile_matches_scipy_directly():
    profile = ISO8608("A").profile(500.0, 0.1, seed=1)
    spectrum = profile.psd(segment_length=51.2)
    n, psd = welch(profile.z, fs=10.0, nperseg=512, noverlap=256, detrend="linear")
    np.testing.assert_allclose(spectrum.n, n)
    np.testing.assert_allclose(spectrum.psd, psd)
