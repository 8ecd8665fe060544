"""Spectral comfort of the quarter truck at 6 speeds beside 60 s time simulations with
``scipy.signal.lsim`` (one per speed, then ISO weighting and r.m.s.).

Both give the Wk-weighted seat r.m.s. on an ISO 8608 class C road at 30-80 km/h; the
spectral answer is exact for the stationary road, the time answer scatters by a few %.

Run: ``python benchmarks/bench_spectral_comfort.py``. Target (issue 5): >= 100x faster.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.signal

import ridecomfort as rc
from ridecomfort.solve.spectral import excitation_inputs

SPEEDS = np.array([30.0, 40.0, 50.0, 60.0, 70.0, 80.0]) / 3.6
DURATION, FS = 60.0, 1000.0
CHANNEL = "driver_seat.z.acc"


def main() -> None:
    system = rc.load_model("quarter_truck_4dof").assemble()
    road = rc.excitation.ISO8608("C")
    rc.random_response(system, road, SPEEDS, outputs=[CHANNEL])  # warm the imports

    repeats = 20
    start = time.perf_counter()
    for _ in range(repeats):
        spectral = rc.random_response(system, road, SPEEDS, outputs=[CHANNEL]).rms(
            CHANNEL, weighting="Wk"
        )
    t_spectral = (time.perf_counter() - start) / repeats

    space = system.state_space(outputs=[CHANNEL])
    inputs = excitation_inputs(system)
    start = time.perf_counter()
    timed = []
    for i, speed in enumerate(SPEEDS):
        signals = road.realise(inputs, speed, DURATION, FS, seed=i)
        w = np.vstack([signals.displacement, signals.velocity]).T
        _, y, _ = scipy.signal.lsim((space.A, space.B, space.C, space.D), w, signals.t)
        weighted = rc.iso2631.weight(y, FS, "Wk")
        timed.append(np.sqrt(np.mean(weighted[int(5 * FS) :] ** 2)))
    t_time = time.perf_counter() - start

    print("quarter truck, class C, Wk seat r.m.s. at 30-80 km/h")
    print("  km/h     spectral  lsim 60 s   diff")
    for speed, a, b in zip(SPEEDS * 3.6, spectral, timed, strict=True):
        print(f"  {speed:4.0f}   {a:8.4f}  {b:8.4f}  {100 * (b / a - 1):+5.1f} %")
    print(f"spectral, 6 speeds: {t_spectral * 1e3:7.2f} ms")
    print(f"lsim 60 s x 6     : {t_time * 1e3:7.0f} ms")
    ratio = t_time / t_spectral
    print(f"ratio {ratio:.0f}x (target >= 100x: {'met' if ratio >= 100 else 'MISSED'})")


if __name__ == "__main__":
    main()
