"""Identify a wrongly guessed motor-bushing stiffness from a simulated shake-rig sweep.

The BEV seed (bev_choppiness_seat_thesis.txt, sections 3.4 and 4.2.3-4.2.4) puts the car on
a shake rig, sweeps the front axle with a logarithmic sine sweep (eqs. 3.1-3.2, 75 s),
overlays model and rig transmissibilities (wheel, body, seat rail, motor) in primary and
secondary ride panels, and retunes the motor (EFAD) bushings by hand until the peaks match.
Here:

1. "measure": the bundled ``half_car_bev_9dof`` (motor_mount.k = 799 N/mm) on a simulated
   rig, four repeated 0.5-30 Hz sweeps of the front axle after a settling one (the seed's
   test ran 15 minutes),
   with white noise of 1 % of each accelerometer's r.m.s., written to a CSV (rig
   displacement and accelerations, so the paths are acceleration per input displacement);
2. start from a model whose motor bushing is guessed at 450 N/mm and damping at 3000 N s/m;
3. estimate H1 from the CSV with one sweep per Welch segment (boxcar, no overlap, so the
   coherence and its confidence are meaningful: n_d = 4 sweeps), compare per band;
4. fit motor_mount.k and motor_mount.c to the four measured paths in dB and report the
   values with 95 % intervals, the residual, and the overlay before/after;
5. do the same through the command line ``ridecomfort validate``.

Run: ``python examples/identify_bushing.py [OUTPUT_FOLDER]`` (default: a temporary folder).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import cumulative_simpson

import ridecomfort as rc
from ridecomfort.cli import main as cli
from ridecomfort.excitation._base import InputSignals
from ridecomfort.report.validation_plots import transmissibility_overlay
from ridecomfort.validate import FRFTarget, compare_frf, identify, measured_transmissibility

FS = 1000.0  # Hz: the simulation's first-order hold then biases |H| by (pi f / fs)^2 / 3 < 0.1 %
SWEEPS = 4
NOISE = 0.01  # white noise on each accelerometer, fraction of its r.m.s.
#: the seed's four transfer functions (wheel, body, seat rail, electric motor)
PATHS = {
    "wheel_acc": "front_unsprung.z.acc",
    "body_acc": "body.z.acc",
    "seat_rail_acc": "seat_rail.z.acc",
    "motor_acc": "motor.z.acc",
}
#: the seed's panels, the primary one from the sweep's start (no input below 0.5 Hz)
BANDS = {"primary": (0.5, 3.0), "secondary": (3.0, 25.0)}


def rig_measurement(model, folder: Path, seed: int = 2024) -> Path:
    """Simulate the rig test of `model` and write it as a measurement CSV."""
    sweep = rc.excitation.LogSineSweep(velocity_amplitude=0.05, f_start=0.5, f_end=30.0)
    _, _, velocity = sweep.signal(FS)
    # back-to-back sweeps, one period each; the mean velocity is taken out so that the
    # displacement returns to its start after every sweep (a periodic input: a segment of
    # one period then holds the steady state, Y = H X exactly at every bin); one sweep
    # more is run first and dropped, to let the start-up transient die out
    period = velocity[:-1] - velocity[:-1].mean()
    velocity = np.tile(period, SWEEPS + 1)
    displacement = cumulative_simpson(velocity, dx=1.0 / FS, initial=0.0)
    n = velocity.size
    t = np.arange(n) / FS
    system = model.assemble()
    moving = np.array([name == "front" for name in system.inputs])[:, None]
    signals = InputSignals(
        t,
        tuple(system.inputs),
        np.where(moving, displacement, 0.0),
        np.where(moving, velocity, 0.0),
        np.zeros(n),
        np.zeros(n),
    )
    response = rc.simulate(system, signals, fs=FS, outputs=list(PATHS.values()))
    rng = np.random.default_rng(seed)
    keep = slice(period.size, None)  # drop the settling sweep
    columns = {"time_s": t[keep] - t[period.size], "rig_front": displacement[keep]}
    for column, output in PATHS.items():
        y = response[output][keep]
        columns[column] = y + NOISE * y.std() * rng.standard_normal(y.size)
    path = folder / "rig_front_sweep.csv"
    np.savetxt(
        path,
        np.column_stack(list(columns.values())),
        delimiter=",",
        header=",".join(columns),
        comments="# simulated shake rig: front axle, 4 x 75 s log sweeps 0.5-30 Hz, SI units\n",
        fmt="%.9g",
    )
    return path


def main(folder: Path) -> None:
    truth = rc.load_model("half_car_bev_9dof")
    true_values = {name: truth.parameters[name] for name in ("motor_mount.k", "motor_mount.c")}
    guess = truth.with_parameters({"motor_mount.k": 450e3, "motor_mount.c": 3000.0})

    started = time.perf_counter()
    csv = rig_measurement(truth, folder)
    print(f"rig test simulated and written to {csv} ({time.perf_counter() - started:.1f} s)")

    sweep_period = 75.0
    measured = measured_transmissibility(
        csv,
        "rig_front=front",
        [f"{column}={output}" for column, output in PATHS.items()],
        segment_duration=sweep_period,
        window="boxcar",
        overlap=0.0,
    )
    first = next(iter(measured.values()))
    print(f"H1 at {1 / sweep_period:.4f} Hz resolution, n_d = {first.n_averages:g} sweeps")

    print("\nbefore the fit (guess: motor_mount.k = 450 N/mm):")
    for estimate in measured.values():
        comparison = compare_frf(estimate, guess, BANDS)
        cells = "  ".join(
            f"{b.band}: peak {b.measured_peak_hz:.2f} Hz test / {b.model_peak_hz:.2f} Hz model,"
            f" FRAC {b.frac:.3f}"
            for b in comparison.bands
        )
        print(f"  {estimate.output:24s} {cells}")

    started = time.perf_counter()
    targets = [
        FRFTarget(m, bands={(0.5, 3.0): 1.0, (3.0, 25.0): 1.0}, min_coherence=0.5)
        for m in measured.values()
    ]
    fit = identify(
        guess,
        {"motor_mount.k": (1e5, 5e6), "motor_mount.c": (100.0, 2e4)},
        targets,
        scale="db",
    )
    print(
        f"\nfit of {len(fit.names)} parameters to {fit.n_residuals} residuals in "
        f"{time.perf_counter() - started:.1f} s ({fit.nfev} model evaluations): residual "
        f"r.m.s. {fit.residual_rms_initial:.3f} dB -> {fit.residual_rms:.3f} dB"
    )
    for name in fit.names:
        low, high = fit.intervals[name]
        print(
            f"  {name:15s} guess {fit.initial[name]:10.6g}  fitted {fit.values[name]:10.6g}  "
            f"+- {fit.standard_errors[name]:.3g}  95 %: [{low:.6g}, {high:.6g}]  "
            f"true {true_values[name]:.6g}"
        )
    print(f"  correlation of the two estimates: {fit.correlation[0, 1]:+.3f}")
    errors = ", ".join(
        f"{name} {100 * (fit.values[name] / true_values[name] - 1):+.3f} %" for name in fit.names
    )
    print(
        f"  error against the truth: {errors}. The intervals carry the random error only; "
        "the simulated rig's first-order hold biases |H| by up to (pi f / fs)^2 / 3 = 0.07 % "
        "at 15 Hz, which is of that order."
    )

    pairs = fit.comparisons(BANDS)
    print("\nafter the fit:")
    for _, after in pairs:
        cells = "  ".join(
            f"{b.band}: peak {b.measured_peak_hz:.2f} / {b.model_peak_hz:.2f} Hz, FRAC {b.frac:.4f}"
            for b in after.bands
        )
        print(f"  {after.measured.output:24s} {cells}")
    figure = transmissibility_overlay(
        pairs,
        folder / "identify_bushing.png",
        BANDS,
        title="half_car_bev_9dof: front axle rig sweep",
    )
    print(f"\noverlay (primary/secondary ride panels, before/after): {figure}")

    print("\nthe same from the command line:")
    argv = [
        "validate",
        "half_car_bev_9dof",
        "--set",
        "motor_mount.k=450 N/mm",
        "--set",
        "motor_mount.c=3000",
        "--measured",
        str(csv),
        "--input",
        "rig_front=front",
        *[arg for c, o in PATHS.items() for arg in ("--output", f"{c}={o}")],
        "--resolution",
        f"{1 / sweep_period:.6g}",
        "--window",
        "boxcar",
        "--overlap",
        "0",
        "--fit",
        "motor_mount.k,motor_mount.c",
        "--bound",
        "motor_mount.k=1e5:5e6",
        "--bound",
        "motor_mount.c=100:2e4",
        "--fit-band",
        "0.5:3",
        "--fit-band",
        "3:25",
    ]
    print("  ridecomfort " + " ".join(f"'{a}'" if " " in a else a for a in argv))
    cli(argv)


if __name__ == "__main__":
    if len(sys.argv) > 1:
        out = Path(sys.argv[1])
        out.mkdir(parents=True, exist_ok=True)
        main(out)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            main(Path(tmp))
