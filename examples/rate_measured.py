"""Rate an accelerometer file by ISO 2631-1, from Python and from the command line.

Writes a synthetic 2-minute tri-axial seat recording (in g, with gravity on z, as a logger
would store it) to a temporary directory, then

1. reads it with :func:`ridecomfort.evaluate.measured.read_accelerometer`,
2. rates it at the seat surface with :func:`ridecomfort.iso2631.rate` (4 h per day),
3. rates the same signal's Welch PSD by the spectral route (:func:`rate_spectra`) and the
   3-8 Hz choppiness / 8-20 Hz shake bands of the BEV seed,
4. runs ``ridecomfort rate FILE --position seat --duration-per-day 4h``.

Run: ``.venv/bin/python examples/rate_measured.py``
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

import ridecomfort as rc
from ridecomfort.cli import main as cli
from ridecomfort.evaluate import bands
from ridecomfort.evaluate.measured import read_accelerometer, welch_psd

FS = 500.0  # [Hz]
DURATION = 120.0  # [s]
GRAVITY_IN_G = 1.0


def synthetic_seat(seed: int = 1) -> np.ndarray:
    """Columns t [s], x, y, z [g]: random vibration with a 1.5 Hz bounce and a 5 Hz seat mode."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(FS * DURATION)) / FS
    noise = rng.standard_normal((3, t.size))
    smooth = np.exp(-0.5 * (np.arange(-50, 51) / 10.0) ** 2)
    smooth /= np.sqrt(np.sum(smooth**2))
    x, y, z = (np.convolve(row, smooth, mode="same") * 0.02 for row in noise)
    z = z + 0.03 * np.sin(2 * np.pi * 1.5 * t) + 0.04 * np.sin(2 * np.pi * 5.0 * t)
    return np.column_stack([t, x, y, z + GRAVITY_IN_G])


def main() -> None:
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "seat.csv"
        np.savetxt(
            path, synthetic_seat(), fmt="%.6f", delimiter=",", header="time [s],x,y,z", comments=""
        )
        recording = read_accelerometer(path, units="g")
        rating = rc.iso2631.rate(recording.channels, recording.fs, "seat", 4 * 3600.0)
        for axis in rating.axes:
            print(
                f"{axis.axis}: {axis.weighting} a_w = {axis.rms:.4f} m/s^2, "
                f"MTVV = {axis.mtvv:.4f}, VDV = {axis.vdv:.4f}, CF = {axis.crest_factor:.2f}"
            )
        print(
            f"a_v = {rating.total_value:.4f} m/s^2 -> {' / '.join(rating.comfort)}; "
            f"A(8) = {rating.a8:.4f} m/s^2 ({rating.health_zone_b1} the caution zone)"
        )

        psd = {}
        for axis, a in recording.channels.items():
            f, psd[axis] = welch_psd(a, recording.fs, segment_duration=10.0)
        spectral = rc.iso2631.rate_spectra("seat_surface", f, psd)
        print(f"spectral route: a_v = {spectral.total_value:.4f} m/s^2 (Welch, 10 s segments)")
        z = recording.channels["z"]
        print(
            f"z choppiness 3-8 Hz: {bands.band_rms(z - z.mean(), FS, bands.CHOPPINESS_BAND):.4f}"
            f" m/s^2, shake 8-20 Hz: {bands.band_rms(z, FS, bands.SHAKE_BAND):.4f} m/s^2"
        )

        print()
        cli(["rate", str(path), "--position", "seat", "--units", "g", "--duration-per-day", "4h"])


if __name__ == "__main__":
    main()
