"""Reading accelerometer files, Welch PSD and resampling; every bad file gets a clear error."""

from __future__ import annotations

import numpy as np
import pytest

from ridecomfort import ModelError
from ridecomfort.evaluate import iso2631, measured


def _write(path, header, rows, fmt="%.6f", delimiter=","):
    np.savetxt(path, rows, fmt=fmt, delimiter=delimiter, header=header, comments="")
    return path


@pytest.fixture
def samples():
    fs = 200.0
    t = np.arange(400) / fs
    rng = np.random.default_rng(2)
    return fs, t, rng.standard_normal((400, 3))


def test_csv_with_time_column_and_header(tmp_path, samples):
    fs, t, data = samples
    path = _write(tmp_path / "a.csv", "time [s],x,y,z", np.column_stack([t, data]))
    recording = measured.read_accelerometer(path)
    assert recording.fs == pytest.approx(fs, rel=1e-9)
    assert list(recording.channels) == ["x", "y", "z"]
    np.testing.assert_allclose(recording.channels["z"], data[:, 2], atol=5e-7)
    assert recording.duration == pytest.approx(2.0)


def test_headerless_file_with_a_sampling_rate_and_units_in_g(tmp_path, samples):
    fs, _, data = samples
    path = _write(tmp_path / "a.txt", "", data[:, :2], delimiter="\t")
    recording = measured.read_accelerometer(path, fs=fs, units="g", axes=["y", "z"])
    # standard gravity is 9.80665 m/s^2 by definition (3rd CGPM, 1901); the file holds six
    # decimals, so each sample carries up to 0.5e-6 g of rounding
    np.testing.assert_allclose(recording.channels["z"], 9.80665 * data[:, 1], atol=9.81 * 5e-7)


def test_header_axes_select_a_subset(tmp_path, samples):
    fs, t, data = samples
    path = _write(tmp_path / "a.csv", "t,x,y,z", np.column_stack([t, data]))
    recording = measured.read_accelerometer(path, axes=["z"])
    assert list(recording.channels) == ["z"]
    with pytest.raises(ModelError, match="no column for axis roll"):
        measured.read_accelerometer(path, axes=["roll"])


def test_npz_and_npy_fast_paths(tmp_path, samples):
    fs, t, data = samples
    np.savez(tmp_path / "a.npz", fs=fs, x=data[:, 0], z=data[:, 2])
    recording = measured.read_accelerometer(tmp_path / "a.npz")
    assert recording.fs == fs and list(recording.channels) == ["x", "z"]
    np.save(tmp_path / "a.npy", np.column_stack([t, data]))
    assert measured.read_accelerometer(tmp_path / "a.npy").fs == pytest.approx(fs)


def test_decreasing_time_stamps_are_refused_with_the_row(tmp_path, samples):
    _, t, data = samples
    t = t.copy()
    t[100] = t[98]
    path = _write(tmp_path / "a.csv", "time,x,y,z", np.column_stack([t, data]))
    with pytest.raises(ModelError, match=r"time stamps must increase: sample 100"):
        measured.read_accelerometer(path)


def test_non_uniform_time_stamps_are_refused(tmp_path, samples):
    _, t, data = samples
    t = t.copy()
    t[200:] += 0.5 / 200.0  # a half-step gap
    path = _write(tmp_path / "a.csv", "time,x,y,z", np.column_stack([t, data]))
    with pytest.raises(ModelError, match="not uniform.*resample_uniform"):
        measured.read_accelerometer(path)


def test_nan_sample_is_refused_with_row_and_column(tmp_path, samples):
    _, t, data = samples
    data = data.copy()
    data[10, 1] = np.nan
    path = _write(tmp_path / "a.csv", "time,x,y,z", np.column_stack([t, data]))
    with pytest.raises(ModelError, match="row 11 column 3 holds nan"):
        measured.read_accelerometer(path)


def test_missing_rate_unknown_axis_and_column_mismatch(tmp_path, samples):
    _, t, data = samples
    path = _write(tmp_path / "a.csv", "a1,a2,a3", data)
    with pytest.raises(ModelError, match="no time column.*--fs"):
        measured.read_accelerometer(path)
    with pytest.raises(ModelError, match=r"unknown axis 'zz' \(did you mean 'z'\?\)"):
        measured.read_accelerometer(path, fs=200.0, axes=["x", "y", "zz"])
    with pytest.raises(ModelError, match="2 axes given"):
        measured.read_accelerometer(path, fs=200.0, axes=["x", "y"])
    with pytest.raises(ModelError, match="file not found"):
        measured.read_accelerometer(tmp_path / "missing.csv")
    with pytest.raises(ModelError, match="unknown file type '.xlsx'"):
        (tmp_path / "a.xlsx").write_text("x")
        measured.read_accelerometer(tmp_path / "a.xlsx")


def test_welch_psd_integrates_to_the_variance():
    """White noise of variance 1: the Welch PSD (mean removed per segment) integrates to 1
    within the estimator's spread (60 segments of 10 s: about 1 % standard error)."""
    rng = np.random.default_rng(5)
    fs = 100.0
    a = rng.standard_normal(int(600 * fs))
    f, psd = measured.welch_psd(a, fs, segment_duration=10.0)
    assert iso2631.rms_from_psd(f, psd) ** 2 == pytest.approx(np.var(a), rel=0.02)


def test_resample_keeps_a_low_frequency_sine():
    fs = 1024.0
    t = np.arange(int(10 * fs)) / fs
    a = np.sin(2 * np.pi * 5.0 * t)
    b = measured.resample(a, fs, 1000.0)
    assert b.size == 10_000
    t_new = np.arange(b.size) / 1000.0
    # polyphase filter edge effects only in the first/last filter lengths
    np.testing.assert_allclose(b[200:-200], np.sin(2 * np.pi * 5.0 * t_new[200:-200]), atol=1e-3)
    with pytest.raises(ModelError, match="not a ratio of integers"):
        measured.resample(a, fs, 1000.123456)


def test_resample_uniform_puts_jittered_samples_on_a_grid():
    rng = np.random.default_rng(8)
    t = np.sort(np.arange(2000) / 1000.0 + rng.uniform(0, 2e-4, 2000))
    a = np.sin(2 * np.pi * 3.0 * t)
    uniform, b = measured.resample_uniform(t, a, 1000.0)
    # linear interpolation of a 3 Hz sine at 1 kHz: error below (2 pi 3 / 1000)^2 / 8
    np.testing.assert_allclose(b, np.sin(2 * np.pi * 3.0 * uniform), atol=5e-5)
