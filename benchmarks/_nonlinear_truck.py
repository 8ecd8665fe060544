"""The quarter truck with the nonlinear elements the seeds found they needed: seat friction
(BEV seed: 40 N), and bump stops on the seat and wheel suspensions. Shared by the
nonlinear benchmark and its test."""

from __future__ import annotations

import ridecomfort as rc
from ridecomfort.model import Model


def nonlinear_quarter_truck() -> Model:
    document = rc.load_model("quarter_truck_4dof").document
    document["name"] = "quarter_truck_nonlinear"
    document["elements"]["seat_friction"] = {
        "kind": "friction_damper",
        "a": {"body": "seat"},
        "b": {"body": "cabin"},
        "direction": "z",
        "friction": "40 N",
        "regularisation_velocity": "5 mm/s",
    }
    document["elements"]["seat_stop"] = {
        "kind": "bump_stop",
        "a": {"body": "seat"},
        "b": {"body": "cabin"},
        "direction": "z",
        "clearance": "10 mm",
        "stop_stiffness": "300 N/mm",
    }
    document["elements"]["wheel_stop"] = {
        "kind": "bump_stop",
        "a": {"body": "chassis"},
        "b": {"body": "wheel"},
        "direction": "z",
        "clearance": "30 mm",
        "stop_stiffness": "5000 N/mm",
    }
    return Model(document, "benchmarks/_nonlinear_truck.py")
