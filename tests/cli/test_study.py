"""``ridecomfort study``: runs a study file in-process, writes tables and plots, exits 2
with a one-line message on bad input."""

import json

from ridecomfort.cli import main

STUDY = """
model = "quarter_truck_4dof"
[variables.seat_k]
parameter = "seat_suspension.k"
range = "50-200 %"
[variables.seat_c]
parameter = "seat_suspension.c"
range = "50-200 %"
[load_cases.B]
road = "B"
speeds = ["40 km/h", "70 km/h"]
[responses.aw]
kind = "weighted_rms"
position = "driver_seat"
axis = "z"
[solver]
points = 300
[oat]
percent = 20
[grid]
points = 5
[doe]
design = "full_factorial"
levels = 3
"""


def test_study_writes_tables_and_plots(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    # baseline + 4 OAT + 25 grid; the 3-level factorial's levels (0.5, 1.25, 2) are grid
    # points, so its 9 designs come from the store
    assert summary["evaluations_stored"] == 1 + 4 + 25
    assert summary["evaluated_this_run"] == 1 + 4 + 25
    for name in (
        "oat.csv",
        "grid.csv",
        "doe.csv",
        "contributions_mean_aw.csv",
        "effects_mean_aw.csv",
        "evaluations.csv",
        "oat_aw.png",
        "grid_max_aw.png",
        "contributions_mean_aw.png",
        "effects_mean_aw.png",
        "summary.json",
    ):
        assert (out / name).is_file(), name
    contributions = summary["methods"]["doe"]["contributions"]["mean(aw)"]
    assert set(contributions) == {"seat_k", "seat_c"}
    assert 0 < sum(contributions.values()) <= 100 + 1e-9


def test_study_bad_input_exits_2(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(STUDY.replace('"seat_suspension.k"', '"seat_suspension.kk"'))
    assert main(["study", str(path)]) == 2
    error = capsys.readouterr().err
    assert "variables.seat_k.parameter" in error and "did you mean 'seat_suspension.k'" in error
