"""Modal analysis against closed forms; rigid-body modes; stability verdicts."""

from __future__ import annotations

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.model import Model
from tests.helpers import sdof_document


def test_sdof_natural_frequency_and_damping_ratio():
    mass, stiffness, damping = 100.0, 4e4, 400.0
    modes = rc.modal_analysis(Model(sdof_document(mass, stiffness, damping)).assemble())
    omega_n = np.sqrt(stiffness / mass)
    zeta = damping / (2 * np.sqrt(stiffness * mass))
    assert modes.frequencies_hz[0] == pytest.approx(omega_n / (2 * np.pi), rel=1e-12)
    assert modes.damping_ratios[0] == pytest.approx(zeta, rel=1e-10)
    assert modes.damped_frequencies_hz[0] == pytest.approx(
        omega_n * np.sqrt(1 - zeta**2) / (2 * np.pi), rel=1e-10
    )
    assert modes.stability == "stable"


def test_overdamped_sdof_reports_damping_ratio_above_one():
    mass, stiffness = 10.0, 1e3
    damping = 4 * np.sqrt(stiffness * mass)  # zeta = 2
    modes = rc.modal_analysis(Model(sdof_document(mass, stiffness, damping)).assemble())
    assert modes.damping_ratios[0] == pytest.approx(2.0, rel=1e-9)
    assert modes.damped_frequencies_hz[0] == 0.0


def test_bounce_pitch_frequencies_match_the_closed_form():
    """Body on springs at x = a, -b (no unsprung masses): the 2-DOF quadratic in omega^2."""
    m, inertia, a, b, kf, kr = 1200.0, 2100.0, 1.2, 1.5, 30e3, 25e3
    document = {
        "bodies": {"body": {"mass": m, "inertia": {"pitch": inertia}, "dofs": ["z", "pitch"]}},
        "elements": {
            name: {
                "kind": "spring_damper",
                "a": {"body": "body", "at": [x, 0.0, 0.0]},
                "b": {"ground": True},
                "direction": "z",
                "k": k,
            }
            for name, x, k in (("front", a, kf), ("rear", -b, kr))
        },
    }
    # closed form: det([[k11 - m w2, k12], [k12, k22 - I w2]]) = 0 with
    # k11 = kf + kr, k12 = kr b - kf a, k22 = kf a^2 + kr b^2
    k11, k12, k22 = kf + kr, kr * b - kf * a, kf * a**2 + kr * b**2
    coefficients = [m * inertia, -(k11 * inertia + k22 * m), k11 * k22 - k12**2]
    expected = np.sqrt(np.sort(np.roots(coefficients).real)) / (2 * np.pi)
    modes = rc.modal_analysis(Model(document).assemble())
    np.testing.assert_allclose(modes.frequencies_hz, expected, rtol=1e-10)
    assert modes.stability == "marginally stable"  # undamped


def test_energy_shares_sum_to_one_and_name_the_mode():
    modes = rc.modal_analysis(rc.load_model("quarter_truck_4dof").assemble())
    np.testing.assert_allclose(modes.energy_shares.sum(axis=0), 1.0, rtol=1e-12)
    # the highest mode of the quarter truck is wheel hop
    assert modes.dominant_dofs(3, share=0.5) == ["wheel.z"]
    # the seat mode: seat.z carries most of the energy of one mode
    assert any(modes.dominant_dofs(i, share=0.8) == ["seat.z"] for i in range(4))


def test_rigid_body_mode_is_reported_not_crashed_on():
    """Two masses joined by a spring, floating: one zero-frequency mode."""
    document = {
        "bodies": {"a": {"mass": 1.0, "dofs": ["z"]}, "b": {"mass": 3.0, "dofs": ["z"]}},
        "elements": {
            "link": {
                "kind": "spring_damper",
                "a": {"body": "a"},
                "b": {"body": "b"},
                "direction": "z",
                "k": 300.0,
                "c": 1.0,
            },
        },
    }
    modes = rc.modal_analysis(Model(document).assemble())
    assert modes.rigid_body.tolist() == [True, False]
    assert modes.frequencies_hz[0] == 0.0
    assert np.isnan(modes.damping_ratios[0])
    reduced_mass = 1.0 * 3.0 / 4.0
    assert modes.frequencies_hz[1] == pytest.approx(np.sqrt(300.0 / reduced_mass) / (2 * np.pi))
    assert modes.stability == "marginally stable"


def test_quarter_truck_poles_are_in_the_left_half_plane():
    """The seed's pole-zero map (Fig. 19): all poles on the left, the system is stable."""
    modes = rc.modal_analysis(rc.load_model("quarter_truck_4dof").assemble())
    assert np.all(modes.poles.real < 0)
    assert modes.stability == "stable"
