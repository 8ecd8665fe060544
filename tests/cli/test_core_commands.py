"""The models, modes and frf commands, run in-process through ``ridecomfort.cli.main``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ridecomfort.cli import main


def run(capsys, *argv):
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_models_lists_the_bundled_models(capsys):
    status, out, _ = run(capsys, "models", "--json")
    assert status == 0
    names = [row["name"] for row in json.loads(out)]
    assert {"quarter_truck_4dof", "half_car_example"} <= set(names)


def test_modes_prints_the_modal_table(capsys):
    status, out, _ = run(capsys, "modes", "quarter_truck_4dof")
    assert status == 0
    assert "stable" in out
    assert "wheel.z 96%" in out


def test_modes_json_with_static_deflections(capsys):
    status, out, _ = run(capsys, "modes", "quarter_truck_4dof", "--static", "--json")
    assert status == 0
    result = json.loads(out)
    assert len(result["modes"]) == 4
    assert result["static"]["seat_suspension.force"] == pytest.approx(-120 * 9.80665)


def test_modes_with_a_parameter_change(capsys):
    _, base, _ = run(capsys, "modes", "quarter_truck_4dof", "--json")
    _, soft, _ = run(
        capsys, "modes", "quarter_truck_4dof", "--json", "--set", "seat_suspension.k=10 N/mm"
    )
    lowest = [json.loads(text)["modes"][0]["frequency_hz"] for text in (base, soft)]
    assert lowest[1] < lowest[0]


def test_frf_writes_plot_and_csv(capsys, tmp_path):
    plot, table = tmp_path / "bode.png", tmp_path / "bode.csv"
    status, out, _ = run(
        capsys,
        "frf",
        "quarter_truck_4dof",
        "--input",
        "road",
        "--output",
        "seat.z.acc",
        "--fmin",
        "0.05",
        "--fmax",
        "100",
        "--points",
        "500",
        "--plot",
        str(plot),
        "--csv",
        str(table),
    )
    assert status == 0
    assert plot.read_bytes().startswith(b"\x89PNG")
    data = np.loadtxt(table, delimiter=",", skiprows=1)
    assert data.shape == (500, 3)
    assert "46.8" in out  # the seed's seat peak gain [dB]


def test_frf_json_has_poles_and_zeros_for_one_path(capsys):
    status, out, _ = run(
        capsys,
        "frf",
        "quarter_truck_4dof",
        "--input",
        "road",
        "--output",
        "seat.z.acc",
        "--points",
        "50",
        "--json",
    )
    assert status == 0
    result = json.loads(out)
    assert len(result["poles"]) == 8
    assert len(result["f_hz"]) == 50
    assert "seat.z.acc/road" in result["paths"]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["modes", "no_such_model"], "unknown bundled model"),
        (["frf", "quarter_truck_4dof", "--output", "seat.z.accel"], "did you mean 'seat.z.acc'"),
        (
            ["frf", "quarter_truck_4dof", "--output", "seat.z.acc", "--fmin", "5", "--fmax", "1"],
            "--fmin",
        ),
        (["modes", "quarter_truck_4dof", "--set", "cabin.mass=-1"], "must be positive"),
        (["modes", "quarter_truck_4dof", "--set", "cabin.mass"], "NAME=VALUE"),
    ],
)
def test_bad_input_prints_one_line_and_exits_2(capsys, argv, words):
    status, _, err = run(capsys, *argv)
    assert status == 2
    assert words in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def test_bad_model_file_names_the_file(capsys, tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('[bodies.a]\nmass = "1 kg"\ndofs = ["z"]\n')
    status, _, err = run(capsys, "modes", str(path))
    assert status == 2
    assert "mine.toml: bodies.a: body is connected to nothing" in err


def test_frf_pole_zero_map(capsys, tmp_path):
    path = tmp_path / "pz.png"
    status, _, _ = run(
        capsys,
        "frf",
        "quarter_truck_4dof",
        "--input",
        "road",
        "--output",
        "seat.z.acc",
        "--points",
        "50",
        "--pzmap",
        str(path),
    )
    assert status == 0
    assert path.read_bytes().startswith(b"\x89PNG")
    status, _, err = run(
        capsys, "frf", "half_car_example", "--output", "body.z.acc", "--pzmap", str(path)
    )
    assert status == 2 and "exactly one --input" in err


def test_models_counts_every_assembled_dof(capsys):
    from ridecomfort import load_model

    _, out, _ = run(capsys, "models", "--json")
    for row in json.loads(out):
        assert row["dofs"] == load_model(row["name"]).assemble().n_dofs
