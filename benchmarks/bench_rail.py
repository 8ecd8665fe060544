"""Railway coach along a line: simulated seconds per wall second (issue 7).

The railway seed's multibody model (Simpack, flexible coach) ran 1.15 times slower than real
time on an i5-4670. Here the railway_coach_double_deck model (42 DOF, 16 track inputs, 8
carbody modes) runs 10 km at 160 km/h (225 s) on ORE B176 irregularities (low and high
level, wavelengths 0.5-80 m), sampled at 500 Hz, by the exact linear solver (modal recursion;
bump stops inside their clearance), with the ISO index and N_MV of four floor sensors and
their seats computed per section. The wall time counts everything: assembly at the speed,
realising the 16 rail inputs, simulation, seat filtering and the ratings.

A second run integrates the nonlinear bump stops (HHT with Newton iterations) over 20 s; it
needs fs >= 10 x the stiffest mode (the wheelsets' bounce on their Hertz contacts, ~190 Hz).

Target: >= 50x real time for the linear run on a 2-core machine.

Run: .venv/bin/python benchmarks/bench_rail.py
"""

from __future__ import annotations

import time

import ridecomfort as rc
from ridecomfort.rail.line import run_line

SPEED = 160 / 3.6


def main() -> None:
    model = rc.load_model("railway_coach_double_deck")
    run_line(model, "ore-b176-low", speed=SPEED, length=500.0, fs=500.0, seed=0)  # warm-up
    for track in ("ore-b176-low", "ore-b176-high"):
        result = run_line(model, track, speed=SPEED, length=10_000.0, fs=500.0, seed=1)
        factor = result.simulated_seconds / result.wall_seconds
        print(
            f"{track}: {result.simulated_seconds:.0f} s simulated in {result.wall_seconds:.2f} s "
            f"wall = {factor:.0f}x real time (seed's Simpack model: 0.87x; target 50x)"
        )
        for row in result.rows():
            print(
                f"    {row['sensor']:14s} ISO floor {row['floor_iso_index']:.4f} seat "
                f"{row['seat_iso_index']:.4f} ({row['seat_improvement_percent']:+.0f} %), "
                f"N_MV floor {row['floor_n_mv']:.2f}"
            )
    started = time.perf_counter()
    try:
        result = run_line(
            model,
            "ore-b176-high",
            speed=SPEED,
            length=20 * SPEED,
            section_length=20 * SPEED,
            fs=2000.0,
            seed=1,
            bump_stops=True,
            lead_in=2.0,
        )
        factor = result.simulated_seconds / (time.perf_counter() - started)
        print(f"bump stops (nonlinear, fs 2000 Hz): {factor:.1f}x real time, {result.solver}")
    except rc.ModelError as error:
        print(f"bump stops: not run: {error}")


if __name__ == "__main__":
    main()
