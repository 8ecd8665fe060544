"""Benchmark: ISO 2631-1 weighting of one hour of tri-axial 1 kHz data, and ``ridecomfort rate``.

Run with ``.venv/bin/python benchmarks/bench_weighting.py``. Prints

1. the time of :func:`ridecomfort.iso2631.weight` (Wk, 3 x 3.6 M samples) beside a plain
   :func:`scipy.signal.lfilter` of the same digital filter (its transfer-function form) and a
   single-threaded :func:`scipy.signal.sosfilt`, best of five, with the ratio and the largest
   difference between the outputs;
2. the wall time of the whole ``ridecomfort rate FILE --position seat`` command on that hour
   written as CSV (time column + x, y, z; about 130 MB) and as ``.npz``, in a fresh process
   (interpreter start and imports included) and in-process.

Targets (issue 3): weighting at least as fast as lfilter; the rate command under 2 s.
The CSV is written to a temporary directory and removed afterwards.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy import signal

from ridecomfort import iso2631
from ridecomfort.cli import main as cli_main
from ridecomfort.evaluate.iso8041 import design_filter

FS = 1000.0
DURATION = 3600.0
REPEATS = 5


def best_of(function, repeats: int = REPEATS) -> tuple[float, object]:
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    n = int(FS * DURATION)
    rng = np.random.default_rng(0)
    a = 0.3 * rng.standard_normal((3, n))
    realisation = design_filter("Wk", FS)
    b, a_coefficients = signal.sos2tf(realisation.sos)
    print(f"data: 3 x {n} samples ({DURATION / 3600:g} h at {FS:g} Hz), {os.cpu_count()} cores")

    t_rc, y_rc = best_of(lambda: iso2631.weight(a, FS, "Wk"))
    t_lf, y_lf = best_of(lambda: signal.lfilter(b, a_coefficients, a, axis=-1))
    t_sos, y_sos = best_of(lambda: signal.sosfilt(realisation.sos.copy(), a, axis=-1))
    print(f"ridecomfort iso2631.weight (sosfilt, one thread per axis): {t_rc:.3f} s")
    print(f"scipy.signal.lfilter, same filter as (b, a):               {t_lf:.3f} s")
    print(f"scipy.signal.sosfilt, one thread:                          {t_sos:.3f} s")
    print(f"ratio lfilter / ridecomfort: {t_lf / t_rc:.2f} (>= 1 means ridecomfort is faster)")
    scale = np.max(np.abs(y_rc))
    print(
        f"max |ridecomfort - lfilter| / max |y| = {np.max(np.abs(y_rc - y_lf)) / scale:.2e}"
        f" (lfilter's 8th-order polynomial form loses digits); vs sosfilt "
        f"{np.max(np.abs(y_rc - y_sos)) / scale:.1e}"
    )

    with tempfile.TemporaryDirectory() as directory:
        csv = Path(directory) / "hour.csv"
        t = np.arange(n) / FS
        start = time.perf_counter()
        np.savetxt(
            csv,
            np.column_stack([t, a.T]),
            fmt=["%.3f", "%.6f", "%.6f", "%.6f"],
            delimiter=",",
            header="time_s,x,y,z",
            comments="",
        )
        print(
            f"\nwrote {csv.stat().st_size / 1e6:.0f} MB CSV in {time.perf_counter() - start:.1f} s"
            " (not timed below)"
        )
        npz = Path(directory) / "hour.npz"
        np.savez(npz, fs=FS, x=a[0], y=a[1], z=a[2])
        command = [str(Path(sys.executable).with_name("ridecomfort")), "rate"]
        for path in (csv, npz):
            start = time.perf_counter()
            done = subprocess.run(
                [*command, str(path), "--position", "seat"], capture_output=True, text=True
            )
            wall = time.perf_counter() - start
            if done.returncode != 0:
                raise SystemExit(done.stderr)
            print(f"ridecomfort rate {path.name} --position seat (new process): {wall:.2f} s")
        start = time.perf_counter()
        table = np.loadtxt(csv, delimiter=",", skiprows=1)
        parse = time.perf_counter() - start
        start = time.perf_counter()
        iso2631.rate({"x": table[:, 1], "y": table[:, 2], "z": table[:, 3]}, FS, "seat")
        print(
            f"  of which: numpy.loadtxt {parse:.2f} s, iso2631.rate (warm) "
            f"{time.perf_counter() - start:.2f} s; importing scipy.signal costs about 0.6 s"
        )
        start = time.perf_counter()
        with open(os.devnull, "w") as sink:
            stdout, sys.stdout = sys.stdout, sink
            try:
                cli_main(["rate", str(csv), "--position", "seat"])
            finally:
                sys.stdout = stdout
        warm = time.perf_counter() - start
        print(f"ridecomfort rate hour.csv (in-process, imports warm): {warm:.2f} s")
        print("\nlast run's output:")
        print(done.stdout)


if __name__ == "__main__":
    main()
