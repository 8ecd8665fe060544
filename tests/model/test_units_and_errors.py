"""Quantities with units and the bad-input errors of model files (issue 2, item 8)."""

from __future__ import annotations

import copy
import math

import pytest

import ridecomfort as rc
from ridecomfort import ModelError
from ridecomfort.model import Model
from ridecomfort.units import to_si
from tests.helpers import sdof_document


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("206 N/mm", "stiffness", 206_000.0),
        ("7.2 N*s/mm", "damping", 7_200.0),
        ("1.5 t", "mass", 1_500.0),
        ("45 km/h", "speed", 12.5),
        ("22473 N*m/rad", "rotational_stiffness", 22_473.0),
        ("2500 kg*m**2", "inertia", 2_500.0),
        ("8 h", "time", 28_800.0),
    ],
)
def test_to_si_converts_units(text, dimension, expected):
    assert to_si(text, dimension) == pytest.approx(expected, rel=1e-12)


def test_to_si_passes_numbers_as_si():
    assert to_si(29000, "stiffness") == 29000.0


@pytest.mark.parametrize("bad", ["206 kg", "fast", "3 N/mm/"])
def test_to_si_refuses_wrong_dimension_or_junk(bad):
    with pytest.raises(ModelError):
        to_si(bad, "stiffness", source="m.toml", field="elements.x.k")


@pytest.mark.parametrize("bad", [math.nan, math.inf, True, [1.0]])
def test_to_si_refuses_non_finite_and_non_numbers(bad):
    with pytest.raises(ModelError):
        to_si(bad, "mass")


def _broken(change) -> dict:
    document = copy.deepcopy(sdof_document())
    change(document)
    return document


def _set(path, value):
    def change(document):
        container = document
        for key in path[:-1]:
            container = container[key]
        container[path[-1]] = value

    return change


def _delete(path):
    def change(document):
        container = document
        for key in path[:-1]:
            container = container[key]
        del container[path[-1]]

    return change


def _add_body(document):
    document["bodies"]["loose"] = {"mass": 10.0, "dofs": ["z"]}


# (change, field named in the message, words the message must contain)
BAD_MODELS = {
    "unknown top-level key": (_set(("elemnts",), {}), "elemnts", "did you mean 'elements'"),
    "unknown element key": (
        _set(("elements", "support", "stifness"), 1.0),
        "elements.support.stifness",
        "valid keys: a, b, c,",
    ),
    "missing mass": (_delete(("bodies", "mass", "mass")), "bodies.mass.mass", "missing"),
    "zero mass": (_set(("bodies", "mass", "mass"), 0.0), "bodies.mass.mass", "positive"),
    "negative mass": (_set(("bodies", "mass", "mass"), -3.0), "bodies.mass.mass", "positive"),
    "negative stiffness": (
        _set(("elements", "support", "k"), -1.0),
        "elements.support.k",
        ">= 0",
    ),
    "negative damping": (
        _set(("elements", "support", "c"), "-5 N*s/m"),
        "elements.support.c",
        ">= 0",
    ),
    "unknown body": (
        _set(("elements", "support", "a"), {"body": "mas"}),
        "elements.support.a.body",
        "did you mean 'mass'",
    ),
    "unknown input": (
        _set(("elements", "support", "b"), {"input": "raod"}),
        "elements.support.b.input",
        "did you mean 'road'",
    ),
    "unknown point": (
        _set(("elements", "support", "a"), {"body": "mass", "point": "top"}),
        "elements.support.a.point",
        "unknown point",
    ),
    "direction not unit": (
        _set(("elements", "support", "direction"), [0.0, 0.0, 2.0]),
        "elements.support.direction",
        "not a unit vector",
    ),
    "unknown direction": (
        _set(("elements", "support", "direction"), "up"),
        "elements.support.direction",
        "valid: x, y, z",
    ),
    "DOF the body lacks (element)": (
        _set(("elements", "support", "direction"), "x"),
        "elements.support",
        "has a DOF that moves",
    ),
    "DOF the body lacks (position)": (
        _set(("positions", "seat", "axes"), ["pitch"]),
        "positions.seat.axes",
        "needs DOF 'pitch'",
    ),
    "rotational DOF without inertia": (
        _set(("bodies", "mass", "dofs"), ["z", "roll"]),
        "bodies.mass.inertia.roll",
        "no inertia.roll",
    ),
    "unknown DOF": (
        _set(("bodies", "mass", "dofs"), ["z", "bounce"]),
        "bodies.mass.dofs",
        "unknown DOF 'bounce'",
    ),
    "body connected to nothing": (_add_body, "bodies.loose", "connected to nothing"),
    "unparseable unit": (
        _set(("elements", "support", "k"), "40 kN/blorb"),
        "elements.support.k",
        "cannot read",
    ),
    "wrong-dimension unit": (
        _set(("elements", "support", "k"), "40 N*s/m"),
        "elements.support.k",
        "expected stiffness",
    ),
    "NaN": (_set(("elements", "support", "k"), math.nan), "elements.support.k", "finite"),
    "inf": (_set(("bodies", "mass", "mass"), math.inf), "bodies.mass.mass", "finite"),
    "unknown element kind": (
        _set(("elements", "support", "kind"), "spring"),
        "elements.support.kind",
        "did you mean 'spring_damper'",
    ),
    "unknown position kind": (
        _set(("positions", "seat", "kind"), "seat"),
        "positions.seat.kind",
        "seat_surface",
    ),
    "position vector of wrong length": (
        _set(("bodies", "mass", "position"), [0.0, 1.0]),
        "bodies.mass.position",
        "[x, y, z]",
    ),
    "duplicate name across sections": (
        _set(("inputs", "mass"), {"position": [0.0, 0.0, 0.0]}),
        "inputs.mass",
        "already used",
    ),
}


@pytest.mark.parametrize("case", list(BAD_MODELS), ids=list(BAD_MODELS))
def test_bad_model_gives_model_error_naming_file_and_field(case):
    change, field_name, words = BAD_MODELS[case]
    with pytest.raises(ModelError) as raised:
        Model(_broken(change), source="truck.toml")
    message = str(raised.value)
    assert raised.value.source == "truck.toml"
    assert message.startswith("truck.toml: ")
    assert field_name in message
    assert words in message


def test_model_error_is_a_value_error():
    assert issubclass(ModelError, ValueError)


def test_load_model_unknown_name_lists_bundled():
    with pytest.raises(ModelError, match="quarter_truck_4dof"):
        rc.load_model("quarter_truck_4do")


def test_load_model_invalid_toml_names_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("name = 'x'\n[bodies.a\n")
    with pytest.raises(ModelError, match="broken.toml: not valid TOML"):
        rc.load_model(path)


def test_unit_strings_in_a_file_are_converted_once(tmp_path):
    path = tmp_path / "sdof.toml"
    path.write_text(
        """
name = "sdof"
[bodies.mass]
mass = "0.1 t"
dofs = ["z"]
[inputs.road]
position = [0, 0, 0]
[elements.support]
kind = "spring_damper"
a = { body = "mass" }
b = { input = "road" }
direction = "z"
k = "40 N/mm"
c = "0.4 N*s/mm"
"""
    )
    model = rc.load_model(path)
    assert model.parameters["mass.mass"] == 100.0
    assert model.parameters["support.k"] == pytest.approx(40_000.0)
    assert model.parameters["support.c"] == pytest.approx(400.0)
    assert "k = 40000.0" in model.to_toml().replace("40000.00000000001", "40000.0")
