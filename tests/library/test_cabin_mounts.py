"""cabin_mounts_commercial against the commercial-vehicle seed (Wang, Zhao, Li, Ding).

The cab mounts are the seed's (Table 5, initial design); masses, suspensions, tyres and the
powertrain come from the Chrono Kraz 64431 data or are chosen (see the TOML). The tests check
the seed's trend directions (its sections 4.1-4.5: a +-20 % change of one parameter at
30-70 km/h on an ISO 8608 class B road, seat acceleration r.m.s.), its frequency statement
and its sensor ordering; none of the model's values was adjusted to obtain them.
Road: ``rc.excitation.ISO8608("B")`` with its default isotropic left/right coherence (the
inputs' y positions set the tracks). Seat r.m.s.: Wk-weighted vertical, the ISO 2631-1
seat-surface weighting (the seed's objective is a weighted acceleration, its eq. 5).
"""

import numpy as np
import pytest

import ridecomfort as rc

MODEL = "cabin_mounts_commercial"
SPEEDS_KMH = np.array([30.0, 40.0, 50.0, 60.0, 70.0])  # seed section 2 and 4: 30-70 km/h
ROAD = rc.excitation.ISO8608("B")  # seed section 2: "B-level road"
SEAT = "driver_seat.z.acc"
OBJECTIVES = (  # the seed's sensors (Fig. 1) and optimisation objectives (eq. 5)
    SEAT,
    "cab@steering_wheel.z.acc",
    "cab@cab_top.z.acc",
    "cab.pitch.acc",
    "cab.roll.acc",
)
G = 9.80665


def model():
    return rc.load_model(MODEL)


def seat_rms(changes=None, factor=1.0):
    """Wk seat r.m.s. [m/s^2] at the seed's speeds, the named parameters scaled by `factor`."""
    base = model()
    if changes:
        base = base.with_parameters({name: base.parameters[name] * factor for name in changes})
    spectra = rc.random_response(base.assemble(), ROAD, SPEEDS_KMH / 3.6, outputs=[SEAT])
    return spectra.rms(SEAT, weighting="Wk")


def parameters(prefix, suffix):
    return sorted(
        name for name in model().parameters if name.startswith(prefix) and name.endswith(suffix)
    )


def assert_rises_with(names):
    """Seat r.m.s. at -20 % < baseline < +20 % at every speed (the seed's 'increases with
    the increase ... and drops with the decrease')."""
    low, base, high = (seat_rms(names, factor) for factor in (0.8, 1.0, 1.2))
    assert np.all(low < base), low / base
    assert np.all(high > base), high / base


def test_outputs_are_the_seeds_sensors_and_objectives():
    """Seed Fig. 1 sensors (seat, steering system, cab top) and eq. 5 objectives (cab
    comprehensive weighted acceleration, pitch and roll angular acceleration)."""
    system = model().assemble()
    assert set(OBJECTIVES) <= set(system.outputs)
    rating = rc.ride_comfort(system, ROAD, SPEEDS_KMH / 3.6)
    seat = rating.positions["driver_seat"]
    assert seat.kind == "seat_surface"
    assert seat.weightings == {"z": "Wk", "roll": "We", "pitch": "We"}  # ISO 2631-1 Table 1
    assert np.all(seat.total_value > seat.weighted_rms["z"])  # rotations add to the total


def test_cab_mounts_are_the_seeds_table_5_initial_design():
    """Seed Table 5, initial values: 206 / 55 N/mm, 7.2 / 7.3 N s/mm per mount, front
    mounts 1836 mm ahead of the rear ones (X -1201 vs 635 mm), Y +-546 and +-520 mm."""
    p = model().parameters
    for side in ("left", "right"):
        assert p[f"cab_mount_front_{side}.k"] == pytest.approx(206e3)
        assert p[f"cab_mount_rear_{side}.k"] == pytest.approx(55e3)
        assert p[f"cab_mount_front_{side}.c"] == pytest.approx(7.2e3)
        assert p[f"cab_mount_rear_{side}.c"] == pytest.approx(7.3e3)
    elements = model().document["elements"]
    front = elements["cab_mount_front_left"]["a"]["at"]
    rear = elements["cab_mount_rear_left"]["a"]["at"]
    assert front[0] - rear[0] == pytest.approx(1.201 + 0.635)
    assert (front[1], rear[1]) == pytest.approx((0.546, 0.520))


def test_sprung_mass_frequency_near_2_73_hz_from_the_ride_rates():
    """Seed 4.3: 'the natural frequency of the sprung mass was 2.73 Hz', the one-mass
    estimate sqrt(K / M) / (2 pi) with K the sum of the axles' ride rates (suspension in
    series with the tyres) and M the sprung mass (cab + frame + powertrain). 'Near':
    within 20 %. The model's value (2.74 Hz)
    comes from the Chrono Kraz spring rates and mass, not from fitting the seed's number."""
    p = model().parameters
    ride_rate = 0.0
    for side in ("left", "right"):
        front_tyre = p[f"front_tyre_{side}.k"]
        tandem_tyres = p[f"axle2_tyres_{side}.k"] + p[f"axle3_tyres_{side}.k"]
        for spring, tyre in (
            ("front_suspension", front_tyre),
            ("balanced_suspension", tandem_tyres),
        ):
            k = p[f"{spring}_{side}.k"]
            ride_rate += k * tyre / (k + tyre)  # spring in series with its tyres
    sprung = p["cab.mass"] + p["frame.mass"] + p["powertrain.mass"]
    frequency = np.sqrt(ride_rate / sprung) / (2 * np.pi)
    assert frequency == pytest.approx(2.73, rel=0.2)


@pytest.mark.xfail(
    strict=True,
    raises=AssertionError,
    reason="not reproduced as a mode: the Kraz tractor's mass sits over a soft front axle "
    "(1.7 Hz uncoupled) and a stiff tandem (3.8 Hz), so bounce and pitch couple and the "
    "frame's two modes fall at about 1.7 Hz (bounce, with the cab) and 4.5 Hz (pitch), "
    "either side of 2.73 Hz; the seed's vehicle mass distribution is not published",
)
def test_a_frame_mode_lies_near_2_73_hz():
    """Seed 4.3 read as a mode: a mode with the frame's bounce dominant within 20 %."""
    modes = rc.modal_analysis(model().assemble())
    index = list(model().assemble().dofs).index("frame.z")
    bounce = modes.energy_shares[index] > 0.3
    assert np.any(np.abs(modes.frequencies_hz[bounce] / 2.73 - 1.0) < 0.2)


def test_seat_rms_rises_with_cab_mount_stiffness_after_4_1():
    """Seed 4.1: front and rear cab-mount stiffness +-20 % (all four mounts)."""
    assert_rises_with(parameters("cab_mount_", ".k"))


def test_seat_rms_rises_with_cab_mount_damping_after_4_2():
    """Seed 4.2: front and rear cab-mount damping +-20 % (all four mounts)."""
    assert_rises_with(parameters("cab_mount_", ".c"))


@pytest.mark.parametrize("suspension", ["front_suspension", "balanced_suspension"])
def test_seat_rms_rises_with_suspension_stiffness_after_4_3(suspension):
    """Seed 4.3, Fig. 9(a) front and 9(b) balanced suspension stiffness +-20 %."""
    assert_rises_with(parameters(f"{suspension}_", ".k"))


def test_seat_rms_rises_when_front_damping_drops_after_4_4():
    """Seed 4.4, first half: front suspension damping -20 % raises the seat r.m.s."""
    names = parameters("front_suspension_", ".c")
    assert np.all(seat_rms(names, 0.8) > seat_rms())


@pytest.mark.xfail(
    strict=True,
    raises=AssertionError,
    reason="half reproduced: +20 % front damping lowers the seat r.m.s. at 30, 40 and "
    "70 km/h but raises it by less than 0.2 % at 50 and 60 km/h. Its Wk r.m.s. falls below "
    "3 Hz (the front bounce, about 1.7 Hz, is better damped) and rises at 3-15 Hz (more "
    "damper force passes above the bounce); at 50 and 60 km/h the rise wins. The seed's "
    "front damping is not published (damping ratio 0.25 chosen here)",
)
def test_seat_rms_drops_when_front_damping_rises_after_4_4():
    """Seed 4.4, second half: front suspension damping +20 % lowers the seat r.m.s."""
    names = parameters("front_suspension_", ".c")
    assert np.all(seat_rms(names, 1.2) < seat_rms())


def engine_path_seat_amplitude(factor, dof):
    """Wk-weighted seat acceleration per unit generalised force on the powertrain `dof`
    at the seed's third engine order over 1630-2040 rpm (81.5-102 Hz)."""
    base = model()
    names = parameters("powertrain_mount_", ".k")
    system = base.with_parameters({n: base.parameters[n] * factor for n in names}).assemble()
    engine = rc.excitation.powertrain.COMMERCIAL_VEHICLE_SEED_ENGINE
    rpm = np.linspace(*engine["rpm"], 21)
    f = rc.excitation.powertrain.order_frequency(rpm, engine["order"])
    omega = 2 * np.pi * f
    force = np.zeros(system.n_dofs)
    force[system.dofs.index(dof)] = 1.0  # N, or N m about the crankshaft (x) axis
    row = system.output_indices([SEAT])[0]
    y_d, y_v, y_a = (
        matrix[row]
        for matrix in (
            system.output_displacement,
            system.output_velocity,
            system.output_acceleration,
        )
    )
    amplitude = []
    for w in omega:
        motion = np.linalg.solve(system.K - w**2 * system.M + 1j * w * system.C, force)
        amplitude.append(abs((y_d + 1j * w * y_v - w**2 * y_a) @ motion))
    return np.array(amplitude) * np.abs(rc.iso2631.weighting("Wk", f))


@pytest.mark.parametrize("dof", ["powertrain.roll", "powertrain.z"])
def test_engine_path_seat_vibration_rises_with_powertrain_mount_stiffness_after_4_5(dof):
    """Seed 4.5: powertrain-mount stiffness +-20 %; its reason is the third engine order
    (81.5-102 Hz at 1630-2040 rpm) above the mounts' natural frequency, so this checks the
    engine path: the seat's response to that order. For a six-cylinder four-stroke the
    third order is the firing order, a torque about the crankshaft (roll); a vertical force
    is checked too. The road path alone shows no consistent trend (+-2 %, mixed signs over
    30-70 km/h): the seed's combined road + engine record is not reproducible without its
    engine force amplitude, which it does not give."""
    low, base, high = (engine_path_seat_amplitude(factor, dof) for factor in (0.8, 1.0, 1.2))
    assert np.all(low < base)
    assert np.all(high > base)


def road_rms_unweighted():
    system = model().assemble()
    spectra = rc.random_response(system, ROAD, SPEEDS_KMH / 3.6, outputs=list(OBJECTIVES[:3]))
    return {name: spectra.rms(name) for name in OBJECTIVES[:3]}


def test_steering_above_seat_above_cab_top_after_tables_1_3():
    """Seed section 2 and 6: 'the vibration in the steering system is more than the other
    positions'; Tables 1-3 also have the seat above the cab top at every speed."""
    rms = road_rms_unweighted()
    assert np.all(rms["cab@steering_wheel.z.acc"] > rms[SEAT])
    assert np.all(rms[SEAT] > rms["cab@cab_top.z.acc"])


@pytest.mark.xfail(
    strict=True,
    raises=AssertionError,
    reason="not reproduced for the unweighted seat and cab top: both dip between 40 and "
    "50 km/h, in the 1-2 Hz band of the 1.66 Hz frame bounce: the first bounce-cancelling "
    "frequency of the 4.78 m front-to-tandem delay, v / (2 x 4.78 m), moves from 1.16 to "
    "1.45 Hz, towards the bounce (wheelbase filtering), while the seed's "
    "Tables 1-3 rise at every step; the Wk-weighted seat r.m.s. does rise at every step",
)
def test_acceleration_rms_rises_with_speed_after_tables_1_3():
    """Seed Tables 1-3: seat, steering and cab-top r.m.s. rise from 30 to 70 km/h."""
    for values in road_rms_unweighted().values():
        assert np.all(np.diff(values) > 0)
