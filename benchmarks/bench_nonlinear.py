"""Nonlinear quarter truck (seat friction, seat and wheel bump stops) over the quarter-truck
seed's hump and pothole, 10 s: ridecomfort's implicit Newmark/HHT beside
``scipy.integrate.solve_ivp`` (Radau, LSODA) at equal accuracy.

Accuracy is measured against a reference run of Radau at rtol 1e-10 (not timed): the
maximum error of the seat acceleration relative to its peak. Each method runs at several
settings; the ratio compares the fastest run of each that reaches the same error.

Run: ``python benchmarks/bench_nonlinear.py``. Target (issue 5): >= 20x faster than
solve_ivp at equal accuracy.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import scipy.integrate
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).parent))
from _nonlinear_truck import nonlinear_quarter_truck  # noqa: E402

import ridecomfort as rc  # noqa: E402
from ridecomfort.solve.spectral import excitation_inputs  # noqa: E402

DURATION, SPEED = 10.0, 7.5  # s, m/s (27 km/h, the seed's speed)
CHANNEL = "seat.z.acc"
# starting from rest on a flat road an adaptive solver would step over the hump (0.27 s
# long, at 1 s) unless its step is capped
MAX_STEP = 0.01


def ivp_runner(system, events, method, rtol):
    """solve_ivp of the same equations: M q'' + C q' + K q + sum G^T F = B_d u + B_v u'."""
    inputs = excitation_inputs(system)
    position = np.array([value["position"][0] for value in inputs.values()])
    laws = system.nonlinear
    rows = np.array([force.deflection_row for force in laws])
    input_rows = np.array([force.input_row for force in laws])
    mass_inverse = np.linalg.inv(system.M)
    out = system.output_indices([CHANNEL])[0]
    n = system.n_dofs

    def road(time_s):
        # exact event shape and slope at each input (the same events ridecomfort samples)
        where = SPEED * time_s + position
        height, slope = events.elevation(where)
        return np.atleast_1d(height), np.atleast_1d(slope) * SPEED

    def acceleration(time_s, state):
        q, v = state[:n], state[n:]
        u, du = road(time_s)
        delta = rows @ q + input_rows @ u
        rate = rows @ v + input_rows @ du
        law = np.array(
            [force.law.scalar(d, r)[0] for force, d, r in zip(laws, delta, rate, strict=True)]
        )
        force = system.input_stiffness @ u + system.input_damping @ du
        force = force - system.C @ v - system.K @ q - rows.T @ law
        return mass_inverse @ force

    def rhs(time_s, state):
        return np.concatenate([state[n:], acceleration(time_s, state)])

    def run(t_eval):
        solution = scipy.integrate.solve_ivp(
            rhs,
            (0.0, DURATION),
            np.zeros(2 * n),
            method=method,
            t_eval=t_eval,
            rtol=rtol,
            atol=rtol * 1e-3,
            max_step=MAX_STEP,
        )
        accelerations = np.array(
            [
                acceleration(time_s, state)
                for time_s, state in zip(solution.t, solution.y.T, strict=True)
            ]
        ).T
        return system.output_acceleration[out] @ accelerations

    return run


def timed(function):
    start = time.perf_counter()
    result = function()
    return time.perf_counter() - start, result


def main() -> None:
    system = nonlinear_quarter_truck().assemble()
    events = rc.excitation.quarter_truck_seed_events(SPEED)
    t_eval = np.arange(0.0, DURATION, 1e-3)
    with threadpool_limits(1):
        print("reference: Radau, rtol 1e-10 (not timed) ...")
        reference = ivp_runner(system, events, "Radau", 1e-10)(t_eval)
        scale = np.abs(reference).max()
        compile_time, _ = timed(
            lambda: rc.simulate(
                system, events, speed=SPEED, duration=0.1, fs=1000.0, scheme="newmark"
            )
        )
        print(f"first call (numba compilation, cached on disk afterwards): {compile_time:.2f} s")
        rows = []
        for fs in (1000.0, 2000.0, 5000.0, 10000.0):
            elapsed, response = timed(
                lambda fs=fs: rc.simulate(
                    system,
                    events,
                    speed=SPEED,
                    duration=DURATION - 1e-9,
                    fs=fs,
                    outputs=[CHANNEL],
                    scheme="newmark",
                )
            )
            every = int(round(fs / 1000.0))
            ours = response[CHANNEL][::every][: t_eval.size]
            error = np.abs(ours - reference[: ours.size]).max() / scale
            rows.append(("ridecomfort newmark", f"fs {fs:g} Hz", elapsed, error))
        for method in ("Radau", "LSODA"):
            for rtol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-8):
                elapsed, theirs = timed(
                    lambda m=method, r=rtol: ivp_runner(system, events, m, r)(t_eval)
                )
                error = np.abs(theirs - reference).max() / scale
                rows.append((f"solve_ivp {method}", f"rtol {rtol:g}", elapsed, error))
    print(f"\n{'solver':22s} {'setting':14s} {'time [s]':>9s} {'max error / peak':>17s}")
    for name, setting, elapsed, error in rows:
        print(f"{name:22s} {setting:14s} {elapsed:9.3f} {error:17.2e}")
    ours = [row for row in rows if row[0].startswith("ridecomfort")]
    theirs = [row for row in rows if row[0].startswith("solve_ivp")]
    print("\nat equal accuracy (fastest solve_ivp run at least as accurate as each of ours):")
    for _, setting, elapsed, error in ours:
        rivals = [row for row in theirs if row[3] <= error]
        if rivals:
            best = min(rivals, key=lambda row: row[2])
            print(
                f"  ridecomfort {setting:12s} error {error:.1e}: {elapsed:.3f} s vs "
                f"{best[0]} {best[1]} {best[2]:.3f} s -> ratio {best[2] / elapsed:.1f}x"
            )
        else:
            print(f"  ridecomfort {setting:12s} error {error:.1e}: no solve_ivp run as accurate")


if __name__ == "__main__":
    main()
