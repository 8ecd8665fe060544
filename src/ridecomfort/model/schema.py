"""Model files: the validated, SI-normalised description of a ride model.

:func:`parse_model` reads a TOML document (already loaded as a dict) into a
:class:`ModelSpec`. The keys are those of ``DESIGN.md`` ("Model files"): ``name``,
``description``, ``source``, ``gravity``, and the tables ``bodies``, ``inputs``, ``elements``
and ``positions``. Bodies, inputs, elements and positions share one namespace, because their
names start the dotted parameter and output names (``cabin.mass``, ``seat_suspension.k``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from ridecomfort.errors import ModelError, unknown
from ridecomfort.model.elements import (
    ELEMENT_KINDS,
    BodyInfo,
    Element,
    ModelContext,
)
from ridecomfort.model.kinematics import RIGID_DOFS, ROTATIONS, TRANSLATIONS
from ridecomfort.model.reader import ParameterSlot, Reader

STANDARD_GRAVITY = 9.80665  # m/s^2, the conventional value (CGPM 1901)

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "source",
    "notes",
    "gravity",
    "bodies",
    "inputs",
    "elements",
    "positions",
    "sources",
)
BODY_KEYS = ("mass", "inertia", "position", "dofs", "points", "source", "notes", "description")
INPUT_KEYS = ("position", "direction", "source", "notes", "description")
POSITION_KEYS = ("kind", "point", "axes", "source", "notes", "description")

#: ISO 2631-1 measuring positions a model may declare (DESIGN.md "Model files")
POSITION_KINDS = (
    "seat_surface",
    "seat_back",
    "feet",
    "floor",
    "recumbent_pelvis",
    "recumbent_head",
)


@dataclass(frozen=True)
class Body:
    """A rigid body with a subset of the six rigid-body DOFs.

    Attributes
    ----------
    mass
        [kg].
    inertia
        Moments of inertia about the reference point [kg m^2], by rotation name.
    position
        Reference point (centre of gravity) in the vehicle frame [m].
    dofs
        The DOFs the body has, in the order x, y, z, roll, pitch, yaw.
    points
        Named points in the vehicle frame [m].
    """

    name: str
    mass: float
    inertia: Mapping[str, float]
    position: NDArray[np.float64]
    dofs: tuple[str, ...]
    points: Mapping[str, NDArray[np.float64]]


@dataclass(frozen=True)
class Input:
    """A road or track contact point whose motion is prescribed.

    ``direction`` is the unit vector the prescribed displacement acts along (vertical road
    input: ``z``); ``position`` [m] sets the wheelbase delay (x) and the track (y).
    """

    name: str
    position: NDArray[np.float64]
    direction: NDArray[np.float64]


@dataclass(frozen=True)
class Position:
    """An ISO 2631-1 measuring position: a point on a body and what the standard calls it."""

    name: str
    kind: str
    body: str
    at: NDArray[np.float64]
    axes: tuple[str, ...]


@dataclass(frozen=True)
class ModelSpec:
    """A validated model: everything assembly needs, in SI units."""

    name: str
    description: str
    source: str
    gravity: float
    bodies: Mapping[str, Body]
    inputs: Mapping[str, Input]
    elements: Mapping[str, Element]
    positions: Mapping[str, Position]
    parameters: Mapping[str, ParameterSlot] = field(repr=False)
    vectors: Mapping[str, tuple] = field(repr=False)


def _names(reader: Reader, document: dict, section: str) -> dict:
    table = document.get(section, {})
    table = reader.table(table, section)
    for name, entry in table.items():
        if "." in name or "@" in name or not name:
            raise reader.error(
                f"{section}.{name}",
                "names may not be empty or contain '.' or '@' (they start "
                "the dotted parameter and output names)",
            )
        reader.table(entry, f"{section}.{name}")
    return table


def _parse_body(reader: Reader, name: str, table: dict) -> Body:
    field_name = f"bodies.{name}"
    path = ("bodies", name)
    reader.check_keys(table, field_name, BODY_KEYS)
    if "mass" not in table:
        raise reader.error(f"{field_name}.mass", "missing required key 'mass' (kg)")
    mass = reader.quantity(
        table,
        "mass",
        "mass",
        field_name=field_name,
        parameter=f"{name}.mass",
        path=path,
        positive=True,
    )
    raw_dofs = table.get("dofs")
    if raw_dofs is None:
        raise reader.error(
            f"{field_name}.dofs", "missing 'dofs': a list of any of " + ", ".join(RIGID_DOFS)
        )
    if not isinstance(raw_dofs, list) or not raw_dofs:
        raise reader.error(f"{field_name}.dofs", "expected a non-empty list, e.g. ['z', 'pitch']")
    for dof in raw_dofs:
        if dof not in RIGID_DOFS:
            raise reader.error(f"{field_name}.dofs", unknown("DOF", str(dof), RIGID_DOFS))
    if len(set(raw_dofs)) != len(raw_dofs):
        raise reader.error(f"{field_name}.dofs", f"repeated DOF in {raw_dofs}")
    dofs = tuple(dof for dof in RIGID_DOFS if dof in raw_dofs)
    inertia_table = reader.table(table.get("inertia", {}), f"{field_name}.inertia")
    reader.check_keys(inertia_table, f"{field_name}.inertia", ROTATIONS)
    inertia = {}
    for rotation in ROTATIONS:
        if rotation in dofs and rotation not in inertia_table:
            raise reader.error(
                f"{field_name}.inertia.{rotation}",
                f"body has DOF '{rotation}' but no inertia.{rotation} (kg m^2)",
            )
        if rotation in inertia_table:
            inertia[rotation] = reader.quantity(
                inertia_table,
                rotation,
                "inertia",
                field_name=f"{field_name}.inertia",
                parameter=f"{name}.inertia.{rotation}",
                path=path + ("inertia",),
                positive=True,
            )
    position = reader.vector(
        table,
        "position",
        field_name=field_name,
        parameter=f"{name}.position",
        path=path,
        default=np.zeros(3),
    )
    points_table = reader.table(table.get("points", {}), f"{field_name}.points")
    points = {}
    for point in points_table:
        points[point] = reader.vector(
            points_table,
            point,
            field_name=f"{field_name}.points",
            parameter=f"{name}.points.{point}",
            path=path + ("points",),
        )
    return Body(name, mass, MappingProxyType(inertia), position, dofs, MappingProxyType(points))


def _parse_input(reader: Reader, name: str, table: dict) -> Input:
    field_name = f"inputs.{name}"
    reader.check_keys(table, field_name, INPUT_KEYS)
    position = reader.vector(
        table,
        "position",
        field_name=field_name,
        parameter=f"{name}.position",
        path=("inputs", name),
    )
    direction = reader.direction(table.get("direction", "z"), f"{field_name}.direction")
    return Input(name, position, direction)


def _parse_position(reader: Reader, name: str, table: dict, bodies: Mapping[str, Body]) -> Position:
    field_name = f"positions.{name}"
    reader.check_keys(table, field_name, POSITION_KEYS, required=("kind", "point"))
    kind = reader.string(table, "kind", field_name)
    if kind not in POSITION_KINDS:
        raise reader.error(f"{field_name}.kind", unknown("position kind", kind, POSITION_KINDS))
    point = reader.table(table["point"], f"{field_name}.point")
    reader.check_keys(point, f"{field_name}.point", ("body", "at", "point"), required=("body",))
    body_name = point["body"]
    if body_name not in bodies:
        raise reader.error(f"{field_name}.point.body", unknown("body", str(body_name), bodies))
    body = bodies[body_name]
    if "point" in point:
        if point["point"] not in body.points:
            raise reader.error(
                f"{field_name}.point.point",
                unknown(f"point of body '{body_name}'", str(point["point"]), body.points),
            )
        at = np.array(body.points[point["point"]])
    else:
        at = reader.vector(
            point,
            "at",
            field_name=f"{field_name}.point",
            parameter=f"{name}.point.at",
            path=("positions", name, "point"),
            default=body.position,
        )
    axes = table.get("axes", ["z"])
    if not isinstance(axes, list) or not axes:
        raise reader.error(f"{field_name}.axes", "expected a non-empty list such as ['z']")
    for axis in axes:
        if axis not in RIGID_DOFS:
            raise reader.error(f"{field_name}.axes", unknown("axis", str(axis), RIGID_DOFS))
        if axis in ROTATIONS and axis not in body.dofs:
            raise reader.error(
                f"{field_name}.axes",
                f"axis '{axis}' needs DOF '{axis}' of body '{body_name}', which has only "
                + ", ".join(body.dofs),
            )
    return Position(name, kind, body_name, at, tuple(axes))


def parse_model(document: Mapping, source: str = "<model>") -> ModelSpec:
    """Validate a model document and return its :class:`ModelSpec`.

    The document is modified in place: every quantity is replaced by its SI float, so the
    caller should pass a copy. Raises :class:`~ridecomfort.errors.ModelError` on any bad
    input, naming `source`, the field and what would be valid.
    """
    reader = Reader(source)
    document = reader.table(document, "")
    reader.check_keys(document, "", TOP_LEVEL_KEYS)
    name = reader.string(document, "name", "name", default="unnamed")
    description = reader.string(document, "description", "description", default="")
    origin = reader.string(document, "source", "source", default="")
    gravity = reader.quantity(
        document,
        "gravity",
        "acceleration",
        field_name="model",
        parameter="gravity",
        path=(),
        default=STANDARD_GRAVITY,
        minimum=0.0,
    )

    sections = {
        section: _names(reader, document, section)
        for section in ("bodies", "inputs", "elements", "positions")
    }
    seen: dict[str, str] = {}
    for section, table in sections.items():
        for entry in table:
            if entry in seen:
                raise reader.error(
                    f"{section}.{entry}",
                    f"name '{entry}' is already used in [{seen[entry]}]; bodies, inputs, "
                    "elements and positions share one namespace",
                )
            seen[entry] = section
    if not sections["bodies"]:
        raise reader.error("bodies", "a model needs at least one body")

    bodies = {body: _parse_body(reader, body, table) for body, table in sections["bodies"].items()}
    inputs = {
        entry: _parse_input(reader, entry, table) for entry, table in sections["inputs"].items()
    }
    context = ModelContext(
        bodies={
            body.name: BodyInfo(body.position, body.dofs, body.points) for body in bodies.values()
        },
        inputs={entry.name: entry.position for entry in inputs.values()},
    )
    elements = {}
    for element_name, table in sections["elements"].items():
        field_name = f"elements.{element_name}"
        kind = table.get("kind")
        if kind is None:
            raise reader.error(
                f"{field_name}.kind", "missing 'kind'; valid: " + ", ".join(ELEMENT_KINDS)
            )
        if kind not in ELEMENT_KINDS:
            raise reader.error(
                f"{field_name}.kind", unknown("element kind", str(kind), ELEMENT_KINDS)
            )
        elements[element_name] = ELEMENT_KINDS[kind](
            reader, element_name, table, ("elements", element_name), context
        )
    _check_elements_act(reader, bodies, inputs, elements)
    positions = {
        entry: _parse_position(reader, entry, table, bodies)
        for entry, table in sections["positions"].items()
    }
    return ModelSpec(
        name=name,
        description=description,
        source=origin,
        gravity=gravity,
        bodies=MappingProxyType(bodies),
        inputs=MappingProxyType(inputs),
        elements=MappingProxyType(elements),
        positions=MappingProxyType(positions),
        parameters=MappingProxyType(dict(reader.parameters)),
        vectors=MappingProxyType(dict(reader.vectors)),
    )


def _check_elements_act(
    reader: Reader,
    bodies: Mapping[str, Body],
    inputs: Mapping[str, Input],
    elements: Mapping[str, Element],
) -> None:
    """Every body is connected to something, and every element can deflect."""
    connected: set[str] = set()
    for element in elements.values():
        for coordinate in element.coordinates:
            movable = False
            for end in (coordinate.a, coordinate.b):
                if end.body is None:
                    if end.input is not None:
                        along = coordinate.direction @ inputs[end.input].direction
                        movable |= bool(abs(along) > 1e-12)
                    continue
                connected.add(end.body)
                body = bodies[end.body]
                if coordinate.rotational:
                    movable |= any(rotation in body.dofs for rotation in ROTATIONS)
                else:
                    movable |= _moves_along(body, end.at, coordinate.direction)
            if not movable:
                raise reader.error(
                    f"elements.{element.name}",
                    f"acts along {np.round(coordinate.direction, 6).tolist()} but neither "
                    f"{coordinate.a.describe()} nor {coordinate.b.describe()} has a DOF that "
                    "moves its end in that direction",
                )
    for body in bodies:
        if body not in connected:
            raise reader.error(
                f"bodies.{body}", "body is connected to nothing: no element has it as an end"
            )


def _moves_along(body: Body, at: NDArray[np.float64], direction: NDArray[np.float64]) -> bool:
    from ridecomfort.model.kinematics import point_translation_matrix

    columns = [RIGID_DOFS.index(dof) for dof in body.dofs]
    row = direction @ point_translation_matrix(at - body.position)[:, columns]
    return bool(np.any(np.abs(row) > 1e-12))


__all__ = [
    "Body",
    "Input",
    "Position",
    "ModelSpec",
    "parse_model",
    "POSITION_KINDS",
    "TRANSLATIONS",
    "ModelError",
]
