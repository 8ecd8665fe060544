"""``ridecomfort rail``: a run on ORE B176 and on the bundled track file, and bad input."""

from __future__ import annotations

import json

from ridecomfort.cli import main
from ridecomfort.library import bundled_path


def test_rail_json_on_ore_b176(capsys):
    code = main(
        [
            "rail",
            "railway_coach_double_deck",
            "--track",
            "ore-b176-high",
            "--speed",
            "160km/h",
            "--length",
            "1km",
            "--section",
            "500m",
            "--json",
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["simulated_seconds"] == 22.5
    rows = data["sections"]
    assert len(rows) == 2 * 4  # two sections, four sensors
    assert {row["section_start_km"] for row in rows} == {0.0, 0.5}
    for row in rows:
        expected = 100 * (row["floor_iso_index"] - row["seat_iso_index"]) / row["floor_iso_index"]
        assert abs(row["seat_improvement_percent"] - expected) < 1e-9


def test_rail_track_file_with_its_speed_profile(capsys):
    track = bundled_path("railway_coach_double_deck").with_name("railway_track_example.csv")
    code = main(["rail", "railway_coach_double_deck", "--track", str(track), "--section", "200m"])
    assert code == 0
    out = capsys.readouterr().out
    assert "ground_middle" in out and "speed varies" in out


def test_rail_bad_track_and_speed(capsys):
    assert main(["rail", "railway_coach_double_deck", "--track", "ore-b176-medium"]) == 2
    assert main(["rail", "railway_coach_double_deck", "--track", "ore-b176-low"]) == 2
    assert "give a speed" in capsys.readouterr().err
