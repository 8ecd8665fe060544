"""half_car_ice_8dof and half_car_bev_9dof against the BEV seed's qualitative findings.

The seed (bev_choppiness_seat_thesis.txt) publishes no parameter values; the models' values
are chosen (see the TOML files). These tests check trends and frequency regions only.
Road: ``rc.excitation.ISO8608("B")`` at 50 km/h, through ``rc.random_response`` (one track:
every input of these pitch-plane models is at y = 0, so the rear sees the front's road
delayed by the wheelbase).
"""

import numpy as np
import pytest

import ridecomfort as rc

SPEED = 50 / 3.6  # m/s
CHOPPINESS, SHAKE = (3.0, 8.0), (8.0, 20.0)  # Hz, seed sections 2.7 and 5.1
ROAD = rc.excitation.ISO8608("B")
SEAT = "driver_seat.z.acc"


def seat_rms(model, band, **changes):
    if changes:
        base = model.parameters
        model = model.with_parameters({k: base[k] * v for k, v in changes.items()})
    spectra = rc.random_response(model.assemble(), ROAD, SPEED, outputs=[SEAT])
    return spectra.rms(SEAT, band=band)


@pytest.mark.parametrize("name", ["half_car_ice_8dof", "half_car_bev_9dof"])
def test_seat_resonance_in_the_choppiness_band(name):
    """Seed 4.2.1: the seat's resonance 'around 6 Hz', in the 3-8 Hz choppiness region."""
    system = rc.load_model(name).assemble()
    f = np.linspace(2.0, 20.0, 1801)
    frf = rc.frequency_response(system, f, outputs=["driver_seat.z.disp", "seat_rail.z.disp"])
    seat_over_rail = np.abs(frf.H[:, 0, 0] / frf.H[:, 1, 0])
    assert 3.0 <= f[np.argmax(seat_over_rail)] <= 8.0


def test_bev_choppiness_above_ice_on_the_same_road():
    """Seed 2.7 and 5.3.1: BEV seat r.m.s. at 3-8 Hz above the ICE's baseline."""
    ice = seat_rms(rc.load_model("half_car_ice_8dof"), CHOPPINESS)
    bev = seat_rms(rc.load_model("half_car_bev_9dof"), CHOPPINESS)
    assert bev > ice


@pytest.mark.parametrize("name", ["half_car_ice_8dof", "half_car_bev_9dof"])
def test_soft_well_damped_seat_lowers_choppiness_and_shake(name):
    """Seed 5.2.2, 5.2.4, 5.4: half stiffness, double damping beats the baseline in both bands."""
    model = rc.load_model(name)
    for band in (CHOPPINESS, SHAKE):
        soft_damped = seat_rms(model, band, **{"seat_suspension.k": 0.5, "seat_suspension.c": 2.0})
        assert soft_damped < seat_rms(model, band)


@pytest.mark.parametrize("name", ["half_car_ice_8dof", "half_car_bev_9dof"])
def test_stiff_lightly_damped_seat_is_worst_in_shake(name):
    """Seed 5.2.2: highest shake r.m.s. with high seat stiffness and very low damping."""
    model = rc.load_model(name)
    corners = {
        (k, c): seat_rms(model, SHAKE, **{"seat_suspension.k": k, "seat_suspension.c": c})
        for k in (0.5, 2.0)
        for c in (0.5, 2.0)
    }
    assert max(corners, key=corners.get) == (2.0, 0.5)


def test_powertrain_bounce_and_wheel_hop_where_the_seed_places_them():
    """Seed 4.2.1/4.2.3: engine bounce in the secondary ride region below wheel hop (ICE);
    EFAD bounce near 15 Hz (BEV); wheel hop in the secondary ride region (8-20 Hz)."""
    f = np.linspace(2.0, 30.0, 2801)
    for name, mover in (("half_car_ice_8dof", "engine"), ("half_car_bev_9dof", "motor")):
        system = rc.load_model(name).assemble()
        frf = rc.frequency_response(
            system, f, inputs=["front"], outputs=[f"{mover}.z.disp", "front_unsprung.z.disp"]
        )
        hop = f[np.argmax(np.abs(frf.H[:, 1, 0]))]
        assert 8.0 <= hop <= 20.0
        mover_over_body = rc.frequency_response(
            system, f, inputs=["front"], outputs=["body.z.disp"]
        ).H[:, 0, 0]
        ratio = np.abs(frf.H[:, 0, 0] / mover_over_body)
        bounce = f[np.argmax(ratio)]
        if mover == "engine":
            assert 3.0 <= bounce < hop
        else:
            assert 12.0 <= bounce <= 18.0
