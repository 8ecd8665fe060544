"""``ridecomfort rate FILE``: the table a report needs, JSON, and one-line errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ridecomfort.cli import main
from ridecomfort.evaluate import iso8041


@pytest.fixture
def seat_file(tmp_path):
    """60 s at 500 Hz: x 0.3 m/s^2 sine at 2 Hz, z gravity + 0.5 m/s^2 sine at 5 Hz, in g."""
    fs = 500.0
    t = np.arange(int(60 * fs)) / fs
    g = 9.80665
    x = 0.3 * np.sin(2 * np.pi * 2.0 * t) / g
    y = 0.05 * np.sin(2 * np.pi * 1.0 * t) / g
    z = 1.0 + 0.5 * np.sin(2 * np.pi * 5.0 * t) / g
    path = tmp_path / "seat.csv"
    np.savetxt(
        path,
        np.column_stack([t, x, y, z]),
        fmt="%.9g",
        delimiter=",",
        header="time_s,x,y,z",
        comments="",
    )
    return path


def test_rate_json_reports_the_iso2631_rating(seat_file, capsys):
    status = main(
        [
            "rate",
            str(seat_file),
            "--position",
            "seat",
            "--units",
            "g",
            "--duration-per-day",
            "4h",
            "--json",
        ]
    )
    assert status == 0
    data = json.loads(capsys.readouterr().out)
    by_axis = {axis["axis"]: axis for axis in data["axes"]}
    awz = 0.5 * abs(iso8041.weighting("Wk", 5.0)) / math.sqrt(2)
    # gravity removed; 500 Hz realisation within 0.01 % at 5 Hz; start-up < 0.5 % over 60 s
    assert by_axis["z"]["rms"] == pytest.approx(awz, rel=5e-3)
    assert by_axis["z"]["weighting"] == "Wk" and by_axis["x"]["weighting"] == "Wd"
    assert data["daily_duration"] == 4 * 3600.0
    assert data["position"] == "seat_surface"
    assert data["comfort"] == ["a little uncomfortable"]
    assert data["health_zone_b1"] == "below"
    assert data["a8"] == pytest.approx(data["health_value"] * math.sqrt(0.5))


def test_rate_table_has_every_column_a_report_needs(seat_file, capsys):
    assert main(["rate", str(seat_file), "--units", "g", "--axes", "x,z"]) == 0
    out = capsys.readouterr().out
    for text in (
        "a_w [m/s^2]",
        "MTVV [m/s^2]",
        "VDV [m/s^1.75]",
        "crest factor",
        "vibration total value",
        "A(8)",
        "caution zone",
    ):
        assert text in out
    assert "\ny " not in out  # only the axes asked for


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--axes", "x,q"], "unknown axis 'q'"),
        (["--position", "sofa"], "unknown position kind 'sofa'"),
        (["--duration-per-day", "8 kg"], "expected time"),
        (["--units", "furlong"], "units"),
    ],
)
def test_rate_errors_are_one_line_with_status_2(seat_file, capsys, arguments, message):
    assert main(["rate", str(seat_file), *arguments]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ridecomfort rate: error:") and "\n" not in err
    assert message in err


def test_rate_of_a_missing_file(tmp_path, capsys):
    assert main(["rate", str(tmp_path / "nothing.csv")]) == 2
    assert "file not found" in capsys.readouterr().err


def test_rate_of_a_file_sampled_too_slowly(tmp_path, capsys):
    t = np.arange(1000) / 100.0
    path = tmp_path / "slow.csv"
    np.savetxt(path, np.column_stack([t, np.sin(t)]), delimiter=",", header="t,z", comments="")
    assert main(["rate", str(path)]) == 2
    assert "sample at 200 Hz or more" in capsys.readouterr().err
