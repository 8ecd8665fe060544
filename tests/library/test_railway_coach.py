"""railway_coach_double_deck: the seed's published values, Table 7 modes, stability, a run."""

from __future__ import annotations

import csv
import math
from dataclasses import replace

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.evaluate.iso8041 import weight
from ridecomfort.excitation import ORE_B176
from ridecomfort.library import bundled_path
from ridecomfort.rail.line import apply_transfer, run_line
from ridecomfort.rail.stability import critical_speed

SPEED = 160 / 3.6  # the seed's maximum operating speed [m/s]
TABLE_7_HZ = (6.3, 8.06, 9.08, 10.67, 12.07, 14.13, 16.5, 19.5)
WHEELSETS = [f"wheelset_{b}{k}" for b in ("front", "rear") for k in "12"]


@pytest.fixture(scope="module")
def model():
    return rc.load_model("railway_coach_double_deck")


def test_dofs_and_inputs(model):
    system = model.assemble(speed=SPEED)
    # carbody 6 + 8 modes, two bogie frames 6 each, four wheelsets y z roll yaw
    assert system.n_dofs == 6 + 8 + 12 + 16
    assert len(system.inputs) == 16


def test_helical_spring_after_table_1_carries_the_coach():
    # k = G d^4 / (8 D^3 n), Table 1 (D = 0.2047 m read as mean coil diameter, G of Table 5)
    k = 78.5e9 * 0.036**4 / (8 * 0.2047**3 * 3.5)
    assert k == pytest.approx(548_995, rel=1e-5)
    # Table 1's unloaded-to-nominal height drop, on 16 springs, carries the tare 50 t less
    # the four wheelsets (Manchester 1813 kg each): a check of that reading, to 3 %
    carried = 16 * k * (0.2806 - 0.234)
    assert carried == pytest.approx((50_000 - 4 * 1813) * 9.80665, rel=0.03)


def test_primary_springs_in_series_after_eq_1(model):
    element = model.spec.elements["wheelset_front1_primary_springs_left"]
    k = {c.suffix: c.stiffness for c in element.coordinates}
    helical = 2 * 78.5e9 * 0.036**4 / (8 * 0.2047**3 * 3.5)
    assert k[".z"] == pytest.approx(1 / (1 / helical + 1 / (2 * 3.5e6)), rel=1e-4)
    assert k[".y"] == pytest.approx(1 / (1 / helical + 1 / (2 * 250e3)), rel=1e-4)


def test_anti_roll_bar_after_eq_2():
    # k_theta = G pi d^4 / (32 l) with Table 5: the seed prints 22 473 N m/rad
    assert 78.5e9 * math.pi * 0.051**4 / (32 * 2.32) == pytest.approx(22_473, abs=0.5)


def test_traction_rod_after_eq_3(model):
    # eq. 3 with Table 6: the seed prints 111 000 N/m (rounded)
    rod = model.spec.elements["traction_rod_front_a"].coordinates[0]
    assert rod.stiffness == pytest.approx(111_000, rel=5e-4)
    assert rod.damping == 12_400


def test_carbody_modes_at_table_7_frequencies(model):
    modes = rc.modal_analysis(model.assemble(speed=SPEED).linearised())
    for number, expected in enumerate(TABLE_7_HZ, start=1):
        dof = modes.dofs.index(f"carbody.mode{number}")
        mode = int(np.argmax(modes.energy_shares[dof]))
        # the suspension couples each mode to the rigid motion and the bogies; with modal
        # masses of 2-21 t on 300 kN/m air springs that moves them by well under 2 %
        assert modes.frequencies_hz[mode] == pytest.approx(expected, rel=0.02)
        assert modes.energy_shares[dof, mode] > 0.5


def test_stable_at_its_maximum_speed(model):
    # the coach runs at 160 km/h (seed); its linear critical speed lies above
    result = critical_speed(model, 20.0, 120.0, points=12, tolerance=0.5)
    assert result.speed_kmh > 160.0


def test_critical_speed_falls_as_conicity_rises_with_a_flexible_primary(model):
    # classical bogie hunting: with a softer primary longitudinal stiffness (5 MN/m per
    # axle box in place of Table 3's two 24.3 MN/m guides) the linear critical speed falls
    # as conicity rises. With Table 3's stiff guides the bogie is nearly rigid in yaw and
    # the computed critical speed instead rises from 269 km/h (0.1) to 315 km/h (0.4):
    # rigid-bogie hunting, limited by the weak secondary yaw restraint (no yaw dampers).
    guides = {
        f"{w}_axlebox_guides_{side}.k.x": 5e6 for w in WHEELSETS for side in ("left", "right")
    }
    speeds = []
    for lam in (0.1, 0.2, 0.4):
        changes = dict(guides, **{f"{w}_contact.conicity": lam for w in WHEELSETS})
        speeds.append(critical_speed(model.with_parameters(changes), 20.0, 150.0, 10, 0.5).speed)
    assert speeds[0] > speeds[1] > speeds[2]


def test_mode_shapes_follow_the_stated_formulas(model):
    carbody = model.spec.bodies["carbody"]
    point = carbody.points["airspring_front_left"]
    torsion = carbody.modes[0].shape_at(point)[2]
    xi = (point[0] + 13.0) / 26.0
    assert torsion == pytest.approx(point[1] / 1.4 * math.cos(math.pi * xi), abs=1e-4)
    # lower-floor mode: 1 at mid deck; the air springs move -0.08284 (mean axis)
    floor = carbody.modes[1]
    assert floor.shape_at(carbody.points["ground_middle"])[2] == pytest.approx(1.0)
    assert floor.shape_at(point)[2] == pytest.approx(-0.08284, abs=1e-4)  # TOML: 4 decimals


def test_seat_table_csv_is_the_models_transfer_function(model):
    path = bundled_path("railway_coach_double_deck").with_name("railway_coach_double_deck_seat.csv")
    with path.open(encoding="utf-8") as handle:
        rows = [row for row in csv.reader(line for line in handle if not line.startswith("#"))]
    data = np.array(rows[1:], dtype=float)
    system = model.assemble(speed=SPEED)
    for column, axis in ((1, "x"), (3, "y"), (5, "z")):
        transfer = system.transfer_outputs[f"seat_ground_middle.{axis}.acc"]
        assert transfer.f == pytest.approx(data[:, 0])
        assert transfer.magnitude == pytest.approx(data[:, column], rel=1e-5)
        assert np.degrees(transfer.phase) == pytest.approx(data[:, column + 1], abs=1e-4)
    # the seed's Figure 15 shape: amplifies 2-5 Hz, cuts above 7 Hz
    z = system.transfer_outputs["seat_ground_middle.z.acc"]
    assert np.all(np.abs(z(np.array([2.0, 3.0, 4.0, 4.9]))) > 1.0)
    assert np.all(np.abs(z(np.array([7.0, 10.0, 20.0]))) < 0.5)


@pytest.fixture(scope="module")
def floor_and_seat(model):
    system = replace(model.assemble(speed=SPEED).linearised(), transfer_outputs={})
    names = [
        f"floor_{s}.{a}.acc" for s in ("ground_middle", "ground_rear", "upper_middle") for a in "yz"
    ]
    response = rc.simulate(
        system, ORE_B176("low"), speed=SPEED, duration=120.0, fs=500.0, seed=3, outputs=names
    )
    seats = model.assemble(speed=SPEED).transfer_outputs
    out = {}
    for name in names:
        sensor, axis = name.removeprefix("floor_").split(".")[:2]
        floor = response[name][5000:]  # drop the first 10 s (start from rest)
        seat = apply_transfer(response[name], 500.0, seats[f"seat_{sensor}.{axis}.acc"])[5000:]
        weighting = "Wb" if axis == "z" else "Wd"
        out[(sensor, axis)] = tuple(
            float(np.std(weight(a, 500.0, weighting))) for a in (floor, seat)
        )
    return out


def test_seat_lowers_vertical_comfort_value_mid_coach_more_than_over_a_bogie(floor_and_seat):
    # the seed's explanation (its 4): the seat filters the carbody modes (7-20 Hz, mid
    # coach) but amplifies 2-5 Hz, where the bogie modes act (over the bogies)
    def gain(sensor, axis):
        floor, seat = floor_and_seat[(sensor, axis)]
        return (floor - seat) / floor

    assert gain("ground_middle", "z") > 0.0
    assert gain("upper_middle", "z") > 0.0
    assert gain("ground_rear", "z") < gain("ground_middle", "z")


def test_seat_raises_lateral_where_bogie_modes_dominate(floor_and_seat):
    # NOT the seed's Table 9: there the seat improves the whole ISO index by 14-46 %. In
    # this model the lateral floor response is dominated by the bogies' lateral-yaw mode
    # near 2.3 Hz (kinematic, at 160 km/h and conicity 0.15), which the illustrative seat
    # table amplifies ~1.5x; with the x 1.4 lateral factor of eq. 4 that outweighs the
    # vertical gain, so the seat raises the ISO index at every sensor. Reproducing Table 9
    # needs the seed's measured lateral seat function and measured track, not published.
    for sensor in ("ground_middle", "ground_rear"):
        floor, seat = floor_and_seat[(sensor, "y")]
        assert seat > floor


def test_ten_km_at_160_kmh_runs(model):
    result = run_line(model, "ore-b176-low", speed=SPEED, length=10_000.0, fs=500.0, seed=1)
    assert result.simulated_seconds == pytest.approx(225.0)
    assert {row["sensor"] for row in result.rows()} == {
        "ground_front",
        "ground_middle",
        "ground_rear",
        "upper_middle",
    }
    for row in result.rows():
        assert row["section_end_km"] == pytest.approx(10.0)
        # the seed's floor values on its measured line are 0.08-0.22 m/s^2 (Table 9); on
        # ORE B176 low the same order is expected, not the same numbers
        assert 0.03 < row["floor_iso_index"] < 0.5
        assert np.isfinite(row["floor_n_mv"]) and row["floor_n_mv"] > 0
