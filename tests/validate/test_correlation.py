"""Model-vs-test correlation: FRAC, peak errors per band, the seeds' r.m.s. tables."""

from __future__ import annotations

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.model import Model
from ridecomfort.validate import Transmissibility, compare_frf, compare_rms, frac, peak
from tests.helpers import sdof_document


def _as_measured(frf, output, input_, coherence=1.0):
    h = frf[output, input_]
    return Transmissibility(
        f=frf.f,
        H1=h,
        H2=h,
        coherence=np.full(frf.f.size, coherence),
        n_averages=50.0,
        input=input_,
        output=output,
    )


def test_frac_is_one_for_identical_and_scaled_frfs():
    frf = rc.frequency_response(
        rc.load_model("quarter_truck_4dof").assemble(), np.linspace(0.5, 25.0, 300)
    )
    h = frf.H[:, 0, 0]
    assert frac(h, h) == pytest.approx(1.0, abs=1e-12)
    assert frac(h, 3.7 * h) == pytest.approx(1.0, abs=1e-12)


def test_frac_of_orthogonal_and_of_shifted_peaks():
    f = np.linspace(0.0, 1.0, 101)
    assert frac(np.sin(2 * np.pi * f[:-1]), np.cos(2 * np.pi * f[:-1])) == pytest.approx(
        0.0, abs=1e-12
    )
    # two real Lorentzian peaks 1/(x^2 + g^2), d apart: the convolution of two Cauchy
    # densities is Cauchy of twice the width, so the sums integrate to
    # FRAC = ((2g)^2 / (d^2 + (2g)^2))^2
    x = np.linspace(-400.0, 400.0, 400001)
    g, d = 1.0, 1.0
    a, b = 1 / (x**2 + g**2), 1 / ((x - d) ** 2 + g**2)
    assert frac(a, b) == pytest.approx((4 * g**2 / (d**2 + 4 * g**2)) ** 2, rel=1e-3)


def test_peak_errors_of_a_detuned_sdof():
    # f_n = sqrt(k/m)/(2 pi): 4e4 -> 3.183 Hz, 3.6e4 -> 3.020 Hz (light damping so that
    # the displacement transmissibility peaks within 0.1 % of f_n)
    f = np.linspace(0.2, 25.0, 2500)
    test = Model(sdof_document(stiffness=4.0e4, damping=40.0))
    model = Model(sdof_document(stiffness=3.6e4, damping=40.0))
    frf = rc.frequency_response(test.assemble(), f, ["road"], ["mass.z.disp"])
    measured = _as_measured(frf, "mass.z.disp", "road")
    result = compare_frf(
        measured, model, bands={"primary": (0.0, 3.0 + 2.0), "secondary": (5.0, 25.0)}
    )
    primary = result.bands[0]
    fn_test = np.sqrt(4.0e4 / 100.0) / (2 * np.pi)
    fn_model = np.sqrt(3.6e4 / 100.0) / (2 * np.pi)
    assert primary.measured_peak_hz == pytest.approx(fn_test, rel=1e-3)
    assert primary.model_peak_hz == pytest.approx(fn_model, rel=1e-3)
    assert primary.peak_frequency_error == pytest.approx(fn_model - fn_test, rel=1e-2)
    # peak |T| ~ 1/(2 zeta) with zeta = c / (2 sqrt(k m)): model/test = sqrt(3.6e4/4e4)
    assert primary.peak_magnitude_error_db == pytest.approx(
        20 * np.log10(np.sqrt(3.6e4 / 4.0e4)), abs=0.02
    )
    assert compare_frf(measured, test).frac == pytest.approx(1.0, abs=1e-12)
    assert result.frac < 0.9


def test_peak_refined_between_grid_points():
    f = np.linspace(0.0, 10.0, 11)
    h = 1.0 / (1.0 + (f - 4.3) ** 2)
    f_peak, _ = peak(f, h)
    assert abs(f_peak - 4.3) < abs(4.0 - 4.3)


def test_rms_table_reproduces_cab_seed_table_2():
    # commercial_vehicle_cabin_doe_ga.txt Table 2 (steering system): the seed prints the
    # relative error rounded to 0.1 % (+-0.05) from r.m.s. values printed to 4 decimals
    # (+-0.00005 each, up to +-0.01 % on the error): atol 0.06. Its "Velocity (m/s)"
    # column is km/h (the text says 30-70 km/h).
    speeds = np.array([30.0, 40.0, 50.0, 60.0, 70.0]) / 3.6
    measured = {
        "steering": [0.7182, 0.8334, 0.9437, 1.0032, 1.1057],
        "seat": [0.5205, 0.6328, 0.6936, 0.7752, 0.9583],
    }
    simulated = {
        "steering": [0.6924, 0.7995, 0.8939, 0.9792, 1.0576],
        "seat": [0.5067, 0.6098, 0.6613, 0.7496, 0.9263],
    }
    table = compare_rms(speeds, measured, simulated)
    np.testing.assert_allclose(
        table.relative_error_percent[0], [3.6, 4.1, 5.3, 2.4, 4.3], atol=0.06
    )
    # Table 1 (seat): 2.6, 3.5, 4.6, 3.3, 3.3 % printed; the 40 and 50 km/h rows' own
    # numbers give 3.63 % and 4.66 %, so those two printed errors are not reproduced
    np.testing.assert_allclose(
        table.relative_error_percent[1][[0, 3, 4]], [2.6, 3.3, 3.3], atol=0.06
    )
    assert table.max_relative_error_percent < 6.0  # the seed's acceptance
    assert table.rows()[0][:2] == ["steering", pytest.approx(30.0)]


def test_rms_table_bad_input():
    with pytest.raises(rc.ModelError, match="not simulated: cabin_top"):
        compare_rms([10.0], {"seat": [1.0], "cabin_top": [1.0]}, {"seat": [1.0]})
    with pytest.raises(rc.ModelError, match="measured 'seat' has 2 values for 1 speeds"):
        compare_rms([10.0], {"seat": [1.0, 2.0]}, {"seat": [1.0]})
    with pytest.raises(rc.ModelError, match="relative error is undefined"):
        compare_rms([10.0], {"seat": [0.0]}, {"seat": [1.0]})


def test_band_outside_the_grid_is_refused():
    f = np.linspace(4.0, 25.0, 100)
    frf = rc.frequency_response(Model(sdof_document()).assemble(), f, ["road"], ["mass.z.disp"])
    measured = _as_measured(frf, "mass.z.disp", "road")
    with pytest.raises(rc.ModelError, match=r"band 'primary' \(0-3 Hz\) holds 0 measured"):
        compare_frf(measured, Model(sdof_document()))
