"""Frequency response: analytic SDOF, the quarter-truck seed's Bode figures, and
cross-checks between the modal, direct and python-control / scipy evaluations."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

import ridecomfort as rc
from ridecomfort.model import Model
from tests.helpers import sdof_document


def test_sdof_transmissibility_matches_the_analytic_form():
    """|X/Z| = sqrt((k^2 + (c w)^2) / ((k - m w^2)^2 + (c w)^2)) for base excitation."""
    mass, stiffness, damping = 100.0, 4e4, 400.0
    system = Model(sdof_document(mass, stiffness, damping)).assemble()
    f = np.linspace(0.0, 20.0, 401)
    w = 2 * np.pi * f
    frf = rc.frequency_response(system, f, inputs=["road"], outputs=["mass.z.disp", "mass.z.acc"])
    expected = (stiffness + 1j * damping * w) / (stiffness - mass * w**2 + 1j * damping * w)
    np.testing.assert_allclose(frf["mass.z.disp", "road"], expected, rtol=1e-10)
    np.testing.assert_allclose(
        frf["mass.z.acc", "road"], -(w**2) * expected, rtol=1e-10, atol=1e-12
    )
    assert frf.H.shape == (401, 2, 1)


def test_element_force_and_deflection_include_the_input():
    mass, stiffness, damping = 100.0, 4e4, 400.0
    system = Model(sdof_document(mass, stiffness, damping)).assemble()
    f = np.array([0.5, 3.0, 10.0])
    w = 2 * np.pi * f
    frf = rc.frequency_response(
        system, f, outputs=["mass.z.disp", "support.deflection", "support.force"]
    )
    x = frf["mass.z.disp", "road"]
    np.testing.assert_allclose(frf["support.deflection", "road"], x - 1.0, rtol=1e-12)
    np.testing.assert_allclose(
        frf["support.force", "road"], (stiffness + 1j * w * damping) * (x - 1.0), rtol=1e-12
    )


QUARTER_TRUCK_PATHS = ["seat.z.acc", "cabin.z.acc", "chassis.z.acc"]


@pytest.fixture(scope="module")
def quarter_truck_bode():
    system = rc.load_model("quarter_truck_4dof").assemble()
    f = np.geomspace(0.01, 2000.0, 40001)
    return rc.frequency_response(system, f, inputs=["road"], outputs=QUARTER_TRUCK_PATHS)


# Quarter-truck seed, section 3.3 and abstract: peak gain [dB] at frequency [Hz] and the
# 0 dB (gain crossover) frequencies [Hz] of acceleration per unit road displacement.
SEED_BODE = {
    "seat.z.acc": (46.8, 1.4, [0.154, 8.69]),
    "cabin.z.acc": (43.7, 1.4, [0.155, 15.5]),
    "chassis.z.acc": (49.0, 1.46, [0.158, 385.0]),
}


@pytest.mark.parametrize("output", ["seat.z.acc", "cabin.z.acc", "chassis.z.acc"])
def test_quarter_truck_peak_gain_after_seed_section_3_3(quarter_truck_bode, output):
    gain_db, frequency, _ = SEED_BODE[output]
    peak_f, peak = quarter_truck_bode.peak(output, "road")
    # the seed prints 3 significant figures (46.8 dB) and frequencies to 0.01-0.1 Hz
    assert 20 * np.log10(peak) == pytest.approx(gain_db, abs=0.05)
    assert peak_f == pytest.approx(frequency, abs=0.03)


@pytest.mark.parametrize("output", ["seat.z.acc", "cabin.z.acc"])
def test_quarter_truck_zero_db_crossings_after_seed_section_3_3(quarter_truck_bode, output):
    _, _, crossings = SEED_BODE[output]
    found = quarter_truck_bode.crossings(output, "road")
    # printed to 3 significant figures
    np.testing.assert_allclose(found, crossings, rtol=0.005)


def test_quarter_truck_chassis_high_crossing_needs_the_displacement_only_reading():
    """The seed's chassis crossing at 385 Hz is not reproduced with the tyre damping's
    velocity input (j omega z) included, which the seed's own eq. (4) contains: then the
    chassis acceleration tends to c_v c_t / (m_u m_v) = -0.595 dB and crosses 0 dB near
    1.08 kHz. Dropping the velocity input, as a Bode plot of the displacement channel of a
    state-space model with separate z and z' inputs does, gives 384 Hz. So the seed plotted
    that channel; the low crossing (0.158 Hz) is the same either way."""
    system = rc.load_model("quarter_truck_4dof").assemble()
    f = np.geomspace(0.01, 3000.0, 40001)
    full = rc.frequency_response(system, f, inputs=["road"], outputs=["chassis.z.acc"])
    displacement_only = rc.frequency_response(
        system, f, inputs=["road"], outputs=["chassis.z.acc"], input_velocity=False
    )
    p = rc.load_model("quarter_truck_4dof").parameters
    asymptote = p["wheel_suspension.c"] * p["tyre.c"] / (p["wheel.mass"] * p["chassis.mass"])
    far = rc.frequency_response(system, [1e6], inputs=["road"], outputs=["chassis.z.acc"])
    assert abs(far.H[0, 0, 0]) == pytest.approx(asymptote, rel=1e-4)
    high_full = full.crossings("chassis.z.acc", "road")
    high_displacement = displacement_only.crossings("chassis.z.acc", "road")
    assert high_full[0] == pytest.approx(0.158, rel=0.005)
    assert 1000 < high_full[-1] < 1150
    assert high_displacement[-1] == pytest.approx(385.0, rel=0.01)


def test_quarter_truck_seat_zeros_include_the_double_zero_of_acceleration():
    system = rc.load_model("quarter_truck_4dof").assemble()
    zeros = rc.solve.transfer_zeros(system, "road", "seat.z.acc")
    assert np.sum(np.abs(zeros) < 1e-5) == 2  # s^2: acceleration per displacement
    assert np.all(zeros.real <= 1e-6)  # minimum phase otherwise


def test_modal_and_direct_evaluations_agree():
    system = rc.load_model("half_car_example").assemble()
    f = np.geomspace(0.05, 200.0, 3001)
    modal = rc.frequency_response(system, f, method="modal")
    direct = rc.frequency_response(system, f, method="direct")
    # compare each path relative to its own largest value (some paths are identically 0)
    scale = np.maximum(np.abs(direct.H).max(axis=0, keepdims=True), 1e-300)
    np.testing.assert_allclose(modal.H / scale, direct.H / scale, atol=1e-10)


def test_against_python_control_frequency_response():
    """python-control's state-space response with inputs [u, u']: H = H_u + j w H_u'."""
    control = pytest.importorskip("control")
    system = rc.load_model("quarter_truck_4dof").assemble()
    outputs = ["seat.z.acc", "tyre.force", "cabin_suspension.deflection"]
    f = np.geomspace(0.1, 100.0, 200)
    w = 2 * np.pi * f
    ours = rc.frequency_response(system, f, inputs=["road"], outputs=outputs)
    plant = system.to_control(outputs=outputs, inputs=["road"])
    response = control.frequency_response(plant, w)
    theirs = response.complex[:, 0, :] + 1j * w * response.complex[:, 1, :]
    np.testing.assert_allclose(ours.H[:, :, 0], theirs.T, rtol=1e-9)


# scipy converts the state space to a polynomial ratio and warns about its conditioning;
# the comparison below shows the result is still accurate to 1e-9 for this 4-DOF model
@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_against_scipy_freqresp_of_a_single_path():
    system = rc.load_model("half_car_example").assemble()
    space = system.state_space(outputs=["body.pitch.acc"], inputs=["front"])
    f = np.geomspace(0.1, 50.0, 100)
    w = 2 * np.pi * f
    _, displacement_path = scipy.signal.freqresp(
        scipy.signal.StateSpace(space.A, space.B[:, :1], space.C, space.D[:, :1]), w
    )
    _, velocity_path = scipy.signal.freqresp(
        scipy.signal.StateSpace(space.A, space.B[:, 1:], space.C, space.D[:, 1:]), w
    )
    ours = rc.frequency_response(system, f, inputs=["front"], outputs=["body.pitch.acc"])
    np.testing.assert_allclose(
        ours["body.pitch.acc", "front"], displacement_path + 1j * w * velocity_path, rtol=1e-9
    )


def test_rigid_body_model_falls_back_to_direct_solve():
    document = {
        "bodies": {"a": {"mass": 1.0, "dofs": ["x", "z"]}},
        "inputs": {"road": {"position": [0.0, 0.0, 0.0]}},
        "elements": {
            "tyre": {
                "kind": "spring_damper",
                "a": {"body": "a"},
                "b": {"input": "road"},
                "direction": "z",
                "k": 100.0,
                "c": 1.0,
            },
        },
    }
    system = Model(document).assemble()  # x is free: a double zero pole, A defective
    f = np.array([0.5, 1.0, 2.0])
    frf = rc.frequency_response(system, f, outputs=["a.z.disp"])
    w = 2 * np.pi * f
    np.testing.assert_allclose(
        frf["a.z.disp", "road"], (100 + 1j * w) / (100 - w**2 + 1j * w), rtol=1e-10
    )


@pytest.mark.parametrize(
    ("grid", "message"),
    [([], "non-empty"), ([1.0, np.nan], "NaN"), ([-1.0, 2.0], ">= 0")],
)
def test_bad_frequency_grid(grid, message):
    system = Model(sdof_document()).assemble()
    with pytest.raises(rc.ModelError, match=message):
        rc.frequency_response(system, grid)


def test_unknown_output_suggests_the_nearest():
    system = rc.load_model("quarter_truck_4dof").assemble()
    with pytest.raises(rc.ModelError, match="did you mean 'seat.z.acc'"):
        rc.frequency_response(system, [1.0], outputs=["seat.z.accel"])
