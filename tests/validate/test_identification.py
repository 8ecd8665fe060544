"""Parameter identification from simulated, noisy rig data of the model itself.

Tolerance: each fitted value must lie within its own 99.9 % confidence interval
(t quantile x the standard error from s^2 (J'J)^-1 with the Welch bin correlation) of the
true value, for every seed. During development 30 seeds gave normalised errors
(fitted - true) / sigma with standard deviation 0.9-1.1, so the interval is calibrated;
the resolution bias of the peak (df / B_r = 0.1: -0.3 %) is a third of sigma.
"""

from __future__ import annotations

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.model import Model
from ridecomfort.validate import FRFTarget, RmsTarget, identify, transmissibility
from tests.helpers import sdof_document
from tests.validate._rig import rig_record

TRUE = {"support.k": 4.0e4, "support.c": 800.0}  # f_n = 3.18 Hz, zeta = 0.2
FS, DURATION, SEGMENT = 500.0, 240.0, 8.0
CONFIDENCE = 0.999


def _sdof(**values):
    return Model(sdof_document(mass=100.0, stiffness=values["k"], damping=values["c"]))


def _measured(model, seed, output="mass.z.acc", noise=1.0):
    x, ys, _ = rig_record(
        model, "road", [output], fs=FS, duration=DURATION, seed=seed, output_noise=noise
    )
    return transmissibility(
        x, ys[output], FS, segment_duration=SEGMENT, input="road", output=output
    )


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
@pytest.mark.parametrize("scale,by_coherence", [("db", True), ("linear", False)])
def test_recovers_stiffness_and_damping_of_sdof(seed, scale, by_coherence):
    true_model = _sdof(k=TRUE["support.k"], c=TRUE["support.c"])
    measured = _measured(true_model, seed)
    guess = _sdof(k=2.5e4, c=1500.0)  # 37 % and 88 % off
    fit = identify(
        guess,
        {"support.k": (5e3, 2e5), "support.c": (50.0, 5e3)},
        FRFTarget(measured, bands={(0.5, 20.0): 1.0}, by_coherence=by_coherence),
        scale=scale,
        confidence=CONFIDENCE,
    )
    for name, truth in TRUE.items():
        low, high = fit.intervals[name]
        assert low <= truth <= high, (name, fit.values[name], fit.standard_errors[name])
        # and the interval is informative: a few per cent, not the bounds
        assert fit.standard_errors[name] < 0.05 * truth
    assert fit.residual_rms < fit.residual_rms_initial
    assert fit.model.parameters["support.k"] == fit.values["support.k"]
    assert fit.model_initial is guess


def test_two_paths_front_and_rear_at_once():
    # half car on a rig: front axle moved in one test, rear in another; fit both
    # suspension stiffnesses from wheel and body responses of the two tests together
    true_model = rc.load_model("half_car_example")
    names = ["front_suspension.k", "rear_suspension.k"]
    truth = {name: true_model.parameters[name] for name in names}
    targets = []
    for seed, moving in ((10, "front"), (11, "rear")):
        out = "body.z.disp"
        x, ys, _ = rig_record(
            true_model,
            moving,
            [out],
            fs=100.0,
            duration=400.0,
            seed=seed,
            output_noise=0.5,
            band=(0.2, 20.0),
        )
        measured = transmissibility(
            x, ys[out], 100.0, segment_duration=8.0, input=moving, output=out
        )
        targets.append(FRFTarget(measured, bands={(0.3, 8.0): 1.0}, by_coherence=True))
    guess = true_model.with_parameters({name: 0.6 * value for name, value in truth.items()})
    fit = identify(guess, {name: None for name in names}, targets, confidence=CONFIDENCE)
    for name in names:
        low, high = fit.intervals[name]
        assert low <= truth[name] <= high
    # one path alone cannot separate them as well: both paths shrink the intervals
    alone = identify(guess, {name: None for name in names}, targets[:1], confidence=CONFIDENCE)
    assert all(fit.standard_errors[n] < alone.standard_errors[n] for n in names)


def test_rms_target_recovers_damping():
    # r.m.s. per speed on a random road (the cab/truck seeds' validation quantity): the
    # "measured" values are the model's own spectral r.m.s., so the fit must return the
    # true value up to the optimiser's tolerance
    true_model = _sdof(k=4.0e4, c=800.0)
    road = rc.excitation.ISO8608("C")
    speeds = np.array([10.0, 15.0, 20.0])
    f = np.geomspace(0.3, 40.0, 400)
    values = rc.random_response(
        true_model.assemble(), road, speeds, f=f, outputs=["mass.z.acc"]
    ).rms("mass.z.acc")
    target = RmsTarget(road, speeds, "mass.z.acc", values, f=f)
    fit = identify(_sdof(k=4.0e4, c=1300.0), {"support.c": (100.0, 5e3)}, target)
    assert fit.values["support.c"] == pytest.approx(800.0, rel=1e-6)


# --- unidentifiable parameter sets ----------------------------------------------------


def _parallel_springs():
    document = sdof_document()
    element = document["elements"]["support"]
    document["elements"]["support2"] = {**element, "k": 1.5e4, "c": 0.0}
    document["elements"]["support"] = {**element, "k": 2.5e4}
    return Model(document)


def test_two_springs_acting_as_their_sum_are_unidentifiable():
    model = _parallel_springs()
    measured = _measured(model, seed=0)
    with pytest.raises(rc.ModelError, match=r"support\.k and support2\.k cannot be told apart"):
        identify(model, ["support.k", "support2.k"], FRFTarget(measured))


def test_mass_stiffness_damping_acting_as_ratios_are_unidentifiable():
    # a base-excited SDOF's transmissibility depends on k/m and c/m only
    model = _sdof(k=4.0e4, c=800.0)
    measured = _measured(model, seed=1)
    with pytest.raises(
        rc.ModelError,
        match=r"singular Jacobian at the initial values: "
        r"mass\.mass and support\.k and support\.c cannot be told apart",
    ):
        identify(model, ["mass.mass", "support.k", "support.c"], FRFTarget(measured))


def test_parameter_that_changes_nothing():
    model = _sdof(k=4.0e4, c=800.0)
    measured = _measured(model, seed=2)
    with pytest.raises(rc.ModelError, match=r"mass\.position\.x changes none of the targets"):
        identify(model, {"support.k": None, "mass.position.x": (-1.0, 1.0)}, FRFTarget(measured))


# --- other bad input ------------------------------------------------------------------


def test_low_coherence_band_is_refused_saying_where():
    model = _sdof(k=4.0e4, c=800.0)
    measured = _measured(model, seed=3, noise=0.05)
    band = (30.0, 60.0)  # outside the 0.2-40 Hz excitation: no coherence
    with pytest.raises(
        rc.ModelError,
        match=r"coherence too low to trust the 30-60 Hz band "
        r"of mass\.z\.acc / road: \d+ of \d+ frequencies have gamma\^2 < 0\.8, "
        r"in [0-9.]+-60 Hz",
    ):
        identify(
            model,
            ["support.k"],
            FRFTarget(measured, bands={(1.0, 20.0): 1.0, band: 1.0}, min_coherence=0.8),
        )


def test_unknown_parameter_and_bounds():
    model = _sdof(k=4.0e4, c=800.0)
    measured = _measured(model, seed=4)
    target = FRFTarget(measured)
    with pytest.raises(
        rc.ModelError,
        match=r"unknown parameter 'support\.kk'.*did you mean "
        r"'support\.k'",
    ):
        identify(model, ["support.kk"], target)
    with pytest.raises(rc.ModelError, match=r"lies outside its bounds"):
        identify(model, {"support.k": (5e4, 1e5)}, target)
    with pytest.raises(rc.ModelError, match=r"give its bounds"):
        identify(model.with_parameters({"support.c": 0.0}), ["support.c"], target)
    with pytest.raises(rc.ModelError, match="unknown scale 'log'; valid: db, linear"):
        identify(model, ["support.k"], target, scale="log")
