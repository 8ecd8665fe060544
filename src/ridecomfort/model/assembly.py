"""Assembly of a :class:`~ridecomfort.model.schema.ModelSpec` into a LinearSystem.

Each element deflection coordinate is a row ``delta = G q + G_u u`` built from the kinematics
of its two ends; the element then contributes ``k G^T G`` to K, ``c G^T G`` to C and
``-k G^T G_u``, ``-c G^T G_u`` to the input matrices. M, C and K are symmetric by
construction and K is positive semi-definite for non-negative stiffnesses. Elements with a
``speed_terms(layout, spec, speed)`` method (the wheel-rail contact) add their terms at the
speed given to :func:`assemble`; those may make C and K non-symmetric.
"""

from __future__ import annotations

import numpy as np

from ridecomfort.errors import ModelError
from ridecomfort.model.elements import DeflectionCoordinate, End
from ridecomfort.model.frequency_dependent import FrequencyDependentTerm
from ridecomfort.model.kinematics import (
    RIGID_DOFS,
    ROTATIONS,
    TRANSLATIONS,
    point_translation_matrix,
    rotation_matrix,
)
from ridecomfort.model.schema import ModelSpec
from ridecomfort.model.system import LinearSystem, NonlinearForce

QUANTITIES = ("disp", "vel", "acc")
_UNITS = {
    "translation": {"disp": "m", "vel": "m/s", "acc": "m/s^2"},
    "rotation": {"disp": "rad", "vel": "rad/s", "acc": "rad/s^2"},
}


class _Layout:
    """DOF numbering and the kinematic rows of points and rotations.

    A rigid body's point at ``r`` moves by ``u + theta x (r - r0)``; a flexible body's adds
    ``sum_n phi_n(r) eta_n`` over its modes; a jointed body's point moves with its parent's
    joint point plus ``theta x (r - r_joint)``.
    """

    def __init__(self, spec: ModelSpec):
        self.spec = spec
        self.dofs: list[str] = []
        self.columns: dict[str, list[int]] = {}  # body -> global indices of its rigid dofs
        self.local: dict[str, list[int]] = {}  # body -> indices of its dofs in RIGID_DOFS
        self.modal: dict[str, list[int]] = {}  # body -> global indices of its modal coordinates
        for body in spec.bodies.values():
            start = len(self.dofs)
            self.dofs.extend(f"{body.name}.{dof}" for dof in body.dofs)
            self.columns[body.name] = list(range(start, len(self.dofs)))
            self.local[body.name] = [RIGID_DOFS.index(dof) for dof in body.dofs]
            start = len(self.dofs)
            self.dofs.extend(f"{body.name}.{mode.name}" for mode in body.modes)
            self.modal[body.name] = list(range(start, len(self.dofs)))
        self.inputs = list(spec.inputs)

    def translation(self, body: str, at: np.ndarray, modes: bool = True) -> np.ndarray:
        """(3, n_dofs): translation of a point of `body` in the vehicle frame.

        ``modes=False`` leaves out a flexible body's modal part (its rigid motion only).
        """
        info = self.spec.bodies[body]
        rows = np.zeros((3, len(self.dofs)))
        if info.joint is not None:
            parent, joint_at = info.joint
            rows += self.translation(parent, joint_at)
            offset = at - joint_at
        else:
            offset = at - info.position
        rows[:, self.columns[body]] += point_translation_matrix(offset)[:, self.local[body]]
        if modes:
            for column, mode in zip(self.modal[body], info.modes, strict=True):
                try:
                    rows[:, column] += mode.shape_at(np.asarray(at, dtype=float))
                except ModelError as error:
                    raise ModelError(
                        f"flexible body '{body}': {error.args[0]}", source=self.spec.name
                    ) from None
        return rows

    def rotation(self, body: str) -> np.ndarray:
        """(3, n_dofs): small rotation vector of `body` (rigid part; absolute angles)."""
        rows = np.zeros((3, len(self.dofs)))
        rows[:, self.columns[body]] = rotation_matrix()[:, self.local[body]]
        return rows

    def end_rows(self, end: End, rotational: bool) -> tuple[np.ndarray, np.ndarray]:
        """(3, n_dofs) and (3, n_inputs): motion of an element end."""
        motion = np.zeros((3, len(self.dofs)))
        prescribed = np.zeros((3, len(self.inputs)))
        if end.body is not None:
            motion = self.rotation(end.body) if rotational else self.translation(end.body, end.at)
        elif end.input is not None:
            prescribed[:, self.inputs.index(end.input)] = self.spec.inputs[end.input].direction
        return motion, prescribed

    def deflection_rows(self, coordinate: DeflectionCoordinate) -> tuple[np.ndarray, np.ndarray]:
        """``G`` (n_dofs,) and ``G_u`` (n_inputs,) with ``delta = G q + G_u u``."""
        motion_a, input_a = self.end_rows(coordinate.a, coordinate.rotational)
        motion_b, input_b = self.end_rows(coordinate.b, coordinate.rotational)
        direction = coordinate.direction
        return direction @ (motion_a - motion_b), direction @ (input_a - input_b)


def assemble(spec: ModelSpec, speed: float | None = None) -> LinearSystem:
    """Build the :class:`LinearSystem` of a validated model.

    Parameters
    ----------
    spec
        The validated model.
    speed
        Vehicle speed [m/s] for elements whose terms depend on it (a wheel-rail contact's
        creep damping, :mod:`ridecomfort.rail.wheelset`); ignored by every other element.
    """
    layout = _Layout(spec)
    n_dofs, n_inputs = len(layout.dofs), len(layout.inputs)

    # M = sum over bodies of m T^T T + R^T J R (T: translation rows of the centre of gravity,
    # R: rotation rows, J: principal inertias about it), plus the modal masses of flexible
    # bodies (modes uncoupled from rigid motion, see model/flexible.py) and point masses.
    mass = np.zeros((n_dofs, n_dofs))
    gravity_load = np.zeros(n_dofs)
    stiffness = np.zeros((n_dofs, n_dofs))
    damping = np.zeros((n_dofs, n_dofs))
    for body in spec.bodies.values():
        centre = layout.translation(body.name, body.position, modes=False)
        rotation = layout.rotation(body.name)
        inertia = np.diag([body.inertia.get(rotation_name, 0.0) for rotation_name in ROTATIONS])
        mass += body.mass * centre.T @ centre + rotation.T @ inertia @ rotation
        gravity_load -= body.mass * spec.gravity * centre[2]
        for column, mode in zip(layout.modal[body.name], body.modes, strict=True):
            mass[column, column] += mode.modal_mass
            stiffness[column, column] += mode.stiffness
            damping[column, column] += mode.damping
    for point_mass in spec.point_masses:
        rows = layout.translation(point_mass.body, point_mass.at)
        mass += point_mass.mass * rows.T @ rows
        gravity_load -= point_mass.mass * spec.gravity * rows[2]

    input_stiffness = np.zeros((n_dofs, n_inputs))
    input_damping = np.zeros((n_dofs, n_inputs))

    names: list[str] = []
    units: dict[str, str] = {}
    nonlinear: list[NonlinearForce] = []
    dependent: list[FrequencyDependentTerm] = []
    rows_d, rows_v, rows_a, feed_d, feed_v = [], [], [], [], []

    def add_output(name, unit, disp=None, vel=None, acc=None, input_d=None, input_v=None):
        names.append(name)
        units[name] = unit
        zero_q, zero_u = np.zeros(n_dofs), np.zeros(n_inputs)
        rows_d.append(zero_q if disp is None else disp)
        rows_v.append(zero_q if vel is None else vel)
        rows_a.append(zero_q if acc is None else acc)
        feed_d.append(zero_u if input_d is None else input_d)
        feed_v.append(zero_u if input_v is None else input_v)

    def add_motion(prefix: str, row: np.ndarray, kind: str) -> None:
        for quantity in QUANTITIES:
            add_output(f"{prefix}.{quantity}", _UNITS[kind][quantity], **{quantity: row})

    identity = np.eye(n_dofs)
    for index, dof in enumerate(layout.dofs):
        last = dof.rsplit(".", 1)[1]
        kind = "translation" if last in TRANSLATIONS or last.startswith("mode") else "rotation"
        add_motion(dof, identity[index], kind)

    for body in spec.bodies.values():
        for point, at in body.points.items():
            rows = layout.translation(body.name, at)
            for axis, row in zip(TRANSLATIONS, rows, strict=True):
                add_motion(f"{body.name}@{point}.{axis}", row, "translation")

    for position in spec.positions.values():
        translation = layout.translation(position.body, position.at)
        rotation = layout.rotation(position.body)
        for axis in position.axes:
            if axis in TRANSLATIONS:
                add_motion(
                    f"{position.name}.{axis}",
                    translation[TRANSLATIONS.index(axis)],
                    "translation",
                )
            else:
                add_motion(
                    f"{position.name}.{axis}", rotation[RIGID_DOFS.index(axis) - 3], "rotation"
                )

    for element in spec.elements.values():
        for coordinate in element.coordinates:
            g_q, g_u = layout.deflection_rows(coordinate)
            k, c = coordinate.stiffness, coordinate.damping
            stiffness += k * np.outer(g_q, g_q)
            damping += c * np.outer(g_q, g_q)
            input_stiffness -= k * np.outer(g_q, g_u)
            input_damping -= c * np.outer(g_q, g_u)
            label = f"{element.name}{coordinate.suffix}"
            rotational = coordinate.rotational
            add_output(f"{label}.deflection", "rad" if rotational else "m", disp=g_q, input_d=g_u)
            add_output(
                f"{label}.force",
                "N m" if rotational else "N",
                disp=k * g_q,
                vel=c * g_q,
                input_d=k * g_u,
                input_v=c * g_u,
            )
            if coordinate.law is not None:
                nonlinear.append(NonlinearForce(label, g_q, g_u, coordinate.law))
            if getattr(element, "table", None) is not None:
                dependent.append(
                    FrequencyDependentTerm(label, g_q, g_u, element.table, k, element.fit)
                )

    # speed-dependent elements (wheel-rail contact) add their own terms, which need not be
    # symmetric: creep forces couple lateral and yaw, the gravitational stiffness lateral
    # and roll
    for element in spec.elements.values():
        speed_terms = getattr(element, "speed_terms", None)
        if speed_terms is None:
            continue
        terms = speed_terms(layout, spec, speed)
        stiffness += terms.K
        damping += terms.C
        input_stiffness += terms.input_stiffness
        input_damping += terms.input_damping
        for name, unit, rows in terms.outputs:
            add_output(name, unit, **rows)

    def stack(rows, width):
        return np.array(rows).reshape(len(rows), width)

    return LinearSystem(
        name=spec.name,
        dofs=tuple(layout.dofs),
        inputs=tuple(layout.inputs),
        outputs=tuple(names),
        M=mass,
        C=damping,
        K=stiffness,
        input_stiffness=input_stiffness,
        input_damping=input_damping,
        output_displacement=stack(rows_d, n_dofs),
        output_velocity=stack(rows_v, n_dofs),
        output_acceleration=stack(rows_a, n_dofs),
        feedthrough_displacement=stack(feed_d, n_inputs),
        feedthrough_velocity=stack(feed_v, n_inputs),
        gravity_load=gravity_load,
        input_positions=np.array([spec.inputs[name].position for name in layout.inputs]).reshape(
            n_inputs, 3
        ),
        output_units=units,
        nonlinear=tuple(nonlinear),
        frequency_dependent=tuple(dependent),
        transfer_outputs=dict(spec.transfer_outputs),
        speed_range=spec.speed_range,
        positions={
            position.name: (position.kind, position.axes) for position in spec.positions.values()
        },
        input_directions=np.array([spec.inputs[name].direction for name in layout.inputs]).reshape(
            n_inputs, 3
        ),
    )
