"""``ridecomfort describe``: parameters with units and sources, DOFs, occupants."""

import json

from ridecomfort.cli import main


def test_describe_truck_lists_modes_units_sources_and_occupant(capsys):
    assert main(["describe", "truck_3axle_24dof", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["n_dofs"] == 25
    assert "chassis.mode2" in info["dofs"]
    parameters = {p["name"]: p for p in info["parameters"]}
    assert parameters["chassis.mode1.frequency"]["value"] == 28.71
    assert parameters["chassis.mode1.frequency"]["unit"] == "Hz"
    assert "seed section 2.3" in parameters["chassis.mode1.frequency"]["source"]
    assert parameters["front_suspension_left.k"]["unit"] == "N/m"
    assert info["occupants"]["driver"]["model"] == "seated_7dof"
    assert info["positions"]["driver_back"]["kind"] == "seat_back"


def test_describe_unknown_model_is_an_error_not_a_traceback(capsys):
    assert main(["describe", "no_such_model"]) == 2
    assert "bundled model" in capsys.readouterr().err
