"""The batched kernel reproduces the reference path design by design:
model.with_parameters(...).assemble(), rc.random_response, rc.modal_analysis and
rc.static_equilibrium; failed designs are flagged with a reason."""

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.study.files import parse_study
from ridecomfort.study.kernel import MATRICES, BatchedModel

SPEEDS_KMH = [40.0, 60.0, 80.0]


def study(model, variables, responses, points=1200):
    return parse_study(
        {
            "model": model,
            "variables": variables,
            "load_cases": {"B": {"road": "B", "speeds": [f"{v} km/h" for v in SPEEDS_KMH]}},
            "responses": responses,
            "solver": {"points": points},
            "oat": {},
        }
    )


@pytest.mark.parametrize(
    ("names", "expect_general"),
    [
        (["seat_suspension.k", "cabin.mass", "tyre.c"], False),
        (["seat.position.z", "seat_suspension.k"], False),
    ],
)
def test_batched_matrices_equal_the_reference_assembly(names, expect_general):
    model = rc.load_model("quarter_truck_4dof")
    p = model.parameters
    bounds = {n: (0.7 * p[n], 1.3 * p[n]) for n in names}
    batched = BatchedModel(model, names, bounds)
    assert bool(batched.general) is expect_general
    rng = np.random.default_rng(4)
    theta = np.array([[rng.uniform(*bounds[n]) for n in names] for _ in range(5)])
    matrices = batched.matrices(theta)
    for d, row in enumerate(theta):
        reference = model.with_parameters(dict(zip(names, row, strict=True))).assemble()
        for key, mine in zip(
            MATRICES,
            (
                matrices.M,
                matrices.C,
                matrices.K,
                matrices.Bd,
                matrices.Bv,
                matrices.Yd,
                matrices.Yv,
                matrices.Ya,
                matrices.Dd,
                matrices.Dv,
                matrices.g,
            ),
            strict=True,
        ):
            np.testing.assert_allclose(
                mine[d],
                getattr(reference, key),
                rtol=1e-10,
                atol=1e-9 * np.abs(getattr(reference, key)).max(),
            )


def test_geometry_variable_takes_the_general_path():
    model = rc.load_model("half_car_example")
    names = ["front_suspension.a.at.x", "front_suspension.k"]
    p = model.parameters
    batched = BatchedModel(
        model, names, {names[0]: (1.0, 1.4), names[1]: (0.8 * p[names[1]], 1.2 * p[names[1]])}
    )
    # K holds k x^2 terms for a pitch DOF: the mount position is not affine
    assert names[0] in batched.general
    theta = np.array([[1.1, 30e3], [1.35, 40e3]])
    matrices = batched.matrices(theta)
    for d, row in enumerate(theta):
        reference = model.with_parameters(dict(zip(names, row, strict=True))).assemble()
        np.testing.assert_allclose(matrices.K[d], reference.K, rtol=1e-12)


@pytest.mark.parametrize("model_name", ["quarter_truck_4dof", "truck_3axle_24dof"])
def test_responses_equal_the_reference_solvers(model_name):
    s = study(
        model_name,
        {
            "k": {"parameter": "seat_suspension.k", "percent": [50, 200]},
            "c": {"parameter": "seat_suspension.c", "percent": [50, 200]},
        },
        {
            "aw": {"kind": "weighted_rms", "position": "driver_seat", "axis": "z"},
            "chop": {"kind": "band_rms", "channel": "driver_seat.z.acc", "band": [3, 8]},
            "travel": {"kind": "travel", "element": "seat_suspension"},
            "vdv": {"kind": "vdv", "position": "driver_seat", "axis": "z", "duration": "1 h"},
            "f1": {"kind": "frequency", "mode": 1},
            "static": {"kind": "static_deflection", "element": "seat_suspension"},
            "partial": {"kind": "partial_frequency", "element": "seat_suspension"},
        },
    )
    evaluator = s.evaluator()
    X = np.array([[1.0, 1.0], [0.5, 2.0], [2.0, 0.6]])
    result = evaluator.evaluate(X)
    assert result.ok.all()
    model = s.model
    speeds = np.array(SPEEDS_KMH) / 3.6
    for x, row in zip(X, result.values, strict=True):
        changes = {
            "seat_suspension.k": x[0] * model.parameters["seat_suspension.k"],
            "seat_suspension.c": x[1] * model.parameters["seat_suspension.c"],
        }
        system = model.with_parameters(changes).assemble()
        spectra = rc.random_response(
            system,
            rc.excitation.ISO8608("B"),
            speeds,
            outputs=["driver_seat.z.acc", "seat_suspension.deflection"],
        )
        get = {c: v for c, v in zip(evaluator.columns, row, strict=True)}
        aw = spectra.rms("driver_seat.z.acc", weighting="Wk")
        # the reference grid is adaptive and converged to 0.1 % (tests/solve); the study's
        # fixed 1200-point grid agrees with it to that order
        np.testing.assert_allclose([get[f"aw@B/{v:g}kmh"] for v in SPEEDS_KMH], aw, rtol=1e-3)
        np.testing.assert_allclose(
            [get[f"chop@B/{v:g}kmh"] for v in SPEEDS_KMH],
            spectra.rms("driver_seat.z.acc", band=(3, 8)),
            rtol=1e-3,
        )
        np.testing.assert_allclose(
            [get[f"travel@B/{v:g}kmh"] for v in SPEEDS_KMH],
            spectra.rms("seat_suspension.deflection"),
            rtol=1e-3,
        )
        np.testing.assert_allclose(
            [get[f"vdv@B/{v:g}kmh"] for v in SPEEDS_KMH],
            rc.iso2631.gaussian_vdv(aw, 3600.0),
            rtol=1e-3,
        )
        assert get["f1"] == pytest.approx(rc.modal_analysis(system).frequencies_hz[0], rel=1e-9)
        static = abs(rc.static_equilibrium(system).deflection("seat_suspension"))
        assert get["static"] == pytest.approx(static, rel=1e-9)
        assert get["partial"] == pytest.approx(np.sqrt(9.80665 / static) / (2 * np.pi), rel=1e-9)


def test_failed_designs_are_flagged_with_a_reason():
    s = study(
        "quarter_truck_4dof",
        {"k": {"parameter": "seat_suspension.k", "percent": [50, 200]}},
        {"aw": {"kind": "weighted_rms", "position": "driver_seat", "axis": "z"}},
        200,
    )
    result = s.evaluator().evaluate(np.array([[1.0], [-1.0], [1.5]]))
    assert list(result.ok) == [True, False, True]
    assert "stiffness matrix" in result.reason[1]
    assert np.all(np.isnan(result.values[1])) and np.all(np.isfinite(result.values[[0, 2]]))
