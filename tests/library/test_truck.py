"""truck_3axle_24dof against the truck seed (Guo, Lin et al. 2021).

The seed publishes the structure, the two chassis modal frequencies and the optimisation
bounds, not the model's masses, stiffnesses or damping: those are chosen (TOML comments).
Road: ISO 8608 class B, left and right tracks uncorrelated (tests/library/_road.py).
"""

import numpy as np
import pytest

import ridecomfort as rc
from tests.library._road import band_rms, left_right

G = 9.80665
BAND = (0.5, 80.0)  # Hz


def variant(modes):
    return rc.load_model("truck_3axle_24dof").with_parameters(
        {"chassis.flexible.modes_used": modes}
    )


@pytest.mark.parametrize(("modes", "dofs"), [(0, 15), (1, 16), (2, 17)])
def test_variants_have_the_seeds_vehicle_dof_counts(modes, dofs):
    system = variant(modes).assemble()
    vehicle = [d for d in system.dofs if not d.startswith(("driver_", "seat."))]
    assert len(vehicle) == dofs


def test_partial_frequencies_and_static_deflections_inside_the_seeds_bounds():
    """Seed 3.5: 0.8 < f_f < 1.15 Hz, 0.98 < f_r < 1.3 Hz, 150 < d_f < 300 mm,
    128 < d_r < 255 mm. Partial frequency from the static deflection of the suspension in
    series with the tyre: f = sqrt(g / (d_susp + d_tyre)) / (2 pi)."""
    system = variant(2).assemble()
    static = rc.static_equilibrium(system)
    for axle, tyre, f_bounds, d_bounds in (
        ("front", "front", (0.8, 1.15), (0.150, 0.300)),
        ("middle", "middle", (0.98, 1.3), (0.128, 0.255)),
        ("rear", "rear", (0.98, 1.3), (0.128, 0.255)),
    ):
        for side in ("left", "right"):
            spring = -static.deflection(f"{axle}_suspension_{side}")
            total = spring - static.deflection(f"{tyre}_tyre_{side}")
            frequency = np.sqrt(G / total) / (2 * np.pi)
            assert d_bounds[0] < spring < d_bounds[1]
            assert f_bounds[0] < frequency < f_bounds[1]


def carriage_rms(modes, speed_kmh, output="carriage_floor.z.acc"):
    system = variant(modes).assemble()
    return band_rms(system, output, speed_kmh / 3.6, BAND, tracks=left_right(system), points=4000)


@pytest.mark.xfail(
    strict=True,
    reason="not reproduced: with uniform free-free beam shapes at the seed's 28.71/35.45 Hz "
    "(the seed's FE shapes and modal masses are not published) the modes add response near "
    "their frequencies instead of suppressing the uppers; the seed's Table 1 reduction is "
    "not obtained, and the model was not tuned to obtain it",
)
def test_flexible_chassis_lowers_carriage_vertical_rms_after_table_1():
    """Seed 3.1 / Table 1 at 60 km/h: 15-DOF > 16-DOF > 17-DOF carriage vertical r.m.s."""
    rigid, one, two = (carriage_rms(m, 60.0) for m in (0, 1, 2))
    assert rigid > one > two


def test_driver_overall_weighted_rms_increases_with_speed():
    """Seed 3.3 factors: a_v = sqrt((1.0 a_sz)^2 + (0.4 a_bz)^2 + (0.8 a_bx)^2), with the
    ISO 2631-1 weightings Wk (seat z), Wd (back z) and Wc (back x). Seed Tables 3-4:
    driver vibration at 40-80 km/h rises with speed."""
    system = variant(2).assemble()
    tracks = left_right(system)
    values = []
    for speed in (40.0, 60.0, 80.0):
        v = speed / 3.6
        a_sz = band_rms(system, "driver_seat.z.acc", v, BAND, tracks, "Wk")
        a_bz = band_rms(system, "driver_back.z.acc", v, BAND, tracks, "Wd")
        a_bx = band_rms(system, "driver_back.x.acc", v, BAND, tracks, "Wc")
        values.append(np.sqrt(a_sz**2 + (0.4 * a_bz) ** 2 + (0.8 * a_bx) ** 2))
    assert values[0] < values[1] < values[2]
