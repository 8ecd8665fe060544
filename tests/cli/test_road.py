"""``ridecomfort road``: generate an ISO 8608 profile, classify a profile file."""

from __future__ import annotations

import json

from ridecomfort.cli import main
from ridecomfort.excitation import read_profile_csv


def test_generate_then_classify_round_trip(tmp_path, capsys):
    out = tmp_path / "road.csv"
    assert (
        main(
            [
                "road",
                "generate",
                "--class",
                "D",
                "--length",
                "1 km",
                "--seed",
                "3",
                "--csv",
                str(out),
            ]
        )
        == 0
    )
    assert "class D" in capsys.readouterr().out
    profile = read_profile_csv(out).profiles[0]
    assert profile.x[-1] == 1000.0 and profile.spacing == 0.05
    assert main(["road", "classify", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["tracks"][0]["road_class"] == "D"
    assert 512e-6 < report["tracks"][0]["gd_n0_m3"] < 2048e-6


def test_two_tracks_and_a_table(tmp_path, capsys):
    out = tmp_path / "two.csv"
    assert (
        main(
            [
                "road",
                "generate",
                "--class",
                "B",
                "--length",
                "500",
                "--seed",
                "1",
                "--tracks",
                "0.8,-0.8",
                "--csv",
                str(out),
            ]
        )
        == 0
    )
    capsys.readouterr()
    assert main(["road", "classify", str(out), "--fit-waviness"]) == 0
    table = capsys.readouterr().out
    assert "left" in table and "right" in table and " B " in table


def test_bad_input_is_one_line_and_status_2(tmp_path, capsys):
    out = tmp_path / "x.csv"
    assert (
        main(
            ["road", "generate", "--class", "J", "--length", "10", "--seed", "1", "--csv", str(out)]
        )
        == 2
    )
    error = capsys.readouterr().err
    assert "unknown ISO 8608 road class 'J'" in error and "Traceback" not in error
    assert (
        main(
            [
                "road",
                "generate",
                "--class",
                "C",
                "--length",
                "10",
                "--spacing",
                "0.5",
                "--seed",
                "1",
                "--csv",
                str(out),
            ]
        )
        == 2
    )
    assert "0.176678 m" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    bad.write_text("distance [m],z [mm]\n0,1\n1,\n2,3\n")
    assert main(["road", "classify", str(bad)]) == 2
    assert "gaps='interpolate'" in capsys.readouterr().err
    assert main(["road", "classify", str(tmp_path / "missing.csv")]) == 2
