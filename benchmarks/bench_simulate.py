"""Linear time simulation, 60 s at 1 kHz: ridecomfort.simulate beside scipy.signal.lsim and
python-control's forced_response, for the quarter truck (8 states) and a 24-DOF chain
(48 states). Same input signals for all; outputs compared.

Run: ``python benchmarks/bench_simulate.py``. Target (issue 5): >= 20x faster than lsim.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import scipy.signal

sys.path.insert(0, str(Path(__file__).parent))
from bench_frequency_response import chain_document  # noqa: E402

import ridecomfort as rc  # noqa: E402
from ridecomfort.model import Model  # noqa: E402

DURATION, FS = 60.0, 1000.0


def timed(function, repeats=3):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def compare(label, system, output, signals):
    space = system.state_space(outputs=[output])
    w = np.vstack([signals.displacement, signals.velocity])
    t_ours, ours = timed(lambda: rc.simulate(system, signals, outputs=[output])[output])
    t_lsim, (_, via_lsim, _) = timed(
        lambda: scipy.signal.lsim((space.A, space.B, space.C, space.D), w.T, signals.t), 1
    )
    difference = np.abs(ours - via_lsim).max() / np.abs(via_lsim).max()
    line = (
        f"{label}: ridecomfort {t_ours * 1e3:7.1f} ms | lsim {t_lsim * 1e3:7.0f} ms "
        f"({t_lsim / t_ours:5.1f}x, max diff {difference:.1e})"
    )
    try:
        import control

        plant = control.ss(space.A, space.B, space.C, space.D)
        t_control, response = timed(lambda: control.forced_response(plant, signals.t, w), 1)
        diff = np.abs(ours - response.outputs).max() / np.abs(via_lsim).max()
        line += f" | control {t_control * 1e3:7.0f} ms ({t_control / t_ours:5.1f}x, {diff:.1e})"
    except ImportError:
        line += " | control not installed"
    print(line)
    return t_lsim / t_ours


def main() -> None:
    road = rc.excitation.ISO8608("C")
    quarter = rc.load_model("quarter_truck_4dof").assemble()
    from ridecomfort.solve.spectral import excitation_inputs

    signals = road.realise(excitation_inputs(quarter), 12.5, DURATION, FS, seed=0)
    rc.simulate(quarter, signals)  # warm up
    print(f"60 s at {FS:g} Hz ({signals.t.size} samples), best of 3 for ridecomfort")
    ratios = [compare("quarter truck  (8 states)", quarter, "seat.z.acc", signals)]
    chain = Model(chain_document(24)).assemble()
    base = road.realise(excitation_inputs(chain), 12.5, DURATION, FS, seed=0)
    ratios.append(compare("24-DOF chain  (48 states)", chain, "m23.z.acc", base))
    from ridecomfort.solve import _newmark_kernel

    if _newmark_kernel.available():
        import os

        os.environ["RIDECOMFORT_DISABLE_NUMBA"] = "1"
        _newmark_kernel.available.cache_clear()
        print("without numba (scipy.signal.lfilter per mode):")
        compare("quarter truck  (8 states)", quarter, "seat.z.acc", signals)
        compare("24-DOF chain  (48 states)", chain, "m23.z.acc", base)
        del os.environ["RIDECOMFORT_DISABLE_NUMBA"]
        _newmark_kernel.available.cache_clear()
    worst = min(ratios)
    print(
        f"target >= 20x faster than lsim: {'met' if worst >= 20 else 'MISSED'} (worst {worst:.0f}x)"
    )


if __name__ == "__main__":
    main()
