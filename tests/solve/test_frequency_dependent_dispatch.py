"""The core solvers dispatch models with frequency-dependent mounts and transfer outputs."""

from __future__ import annotations

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.excitation import InputSignals
from tests.model.test_frequency_dependent import mount_document


def test_frequency_response_uses_the_dynamic_stiffness_table():
    k, m, loss = 2.0e5, 200.0, np.deg2rad(10.0)
    system = rc.Model(mount_document(stiffness=[k] * 6, loss=["10 deg"] * 6)).assemble()
    f = np.linspace(1.0, 50.0, 20)
    frf = rc.frequency_response(system, f, outputs=["engine.z.disp", "cushion"])
    complex_k = k * np.exp(1j * loss)
    np.testing.assert_allclose(
        frf["engine.z.disp", "frame"],
        complex_k / (complex_k - (2 * np.pi * f) ** 2 * m),
        rtol=1e-10,
    )
    assert frf.outputs == ("engine.z.disp", "cushion")


def test_time_solver_refuses_tables_and_transfer_outputs():
    system = rc.Model(mount_document()).assemble()
    t = np.arange(0.0, 0.5, 1e-3)
    signals = InputSignals(
        t=t,
        names=("frame",),
        displacement=np.zeros((1, t.size)),
        velocity=np.zeros((1, t.size)),
        distance=np.zeros_like(t),
        speed=np.zeros_like(t),
    )
    with pytest.raises(rc.ModelError, match="fit = 3"):
        rc.simulate(system, signals)


def test_fitted_mount_in_time_matches_its_frequency_response():
    """A 12 Hz sine through the fitted mount: the steady-state amplitude equals |H(12 Hz)|
    of the fitted model."""
    hydro = [1.5e5, 1.7e5, 2.2e5, 2.8e5, 3.1e5, 3.3e5]
    loss = [f"{angle} deg" for angle in (5, 12, 25, 20, 12, 8)]
    document = mount_document(fit=3, stiffness=hydro, loss=loss)
    del document["transfer_outputs"]
    model = rc.Model(document)
    system = model.assemble()
    frequency, amplitude = 12.0, 1e-3
    t = np.arange(0.0, 6.0, 1e-4)
    omega = 2 * np.pi * frequency
    signals = InputSignals(
        t=t,
        names=("frame",),
        displacement=amplitude * np.sin(omega * t)[None],
        velocity=amplitude * omega * np.cos(omega * t)[None],
        distance=np.zeros_like(t),
        speed=np.zeros_like(t),
    )
    response = rc.simulate(system, signals, outputs=["engine.z.disp"])
    steady = response["engine.z.disp"][t > 4.0]  # transients of the lightly damped mount gone
    k = model.spec.elements["mount"].fit(frequency)
    expected = amplitude * abs(k / (k - omega**2 * 200.0))
    assert np.abs(steady).max() == pytest.approx(expected, rel=1e-3)
