"""Road generation speed: a 10 km two-track ISO 8608 profile at 0.05 m spacing.

ridecomfort's "harmonic" synthesis is a sum of cosines with random phases (the
commercial-vehicle seed's eqs. 1–4), but its spatial frequencies lie on the grid
n_k = k / (N Δx) of the record. On that grid the sum at every sample *is* an inverse real
FFT, so it is evaluated by one ``irfft`` per track (O(N log N)) instead of the direct sum
(O(N × harmonics)). This script times both on the same harmonics, amplitudes and phases
and checks they give the same profile.

The direct sum over all 200 001 samples × ~28 000 harmonics × 2 tracks takes minutes; by
default it is timed on a slice of the samples and scaled linearly (its cost is exactly
proportional to the number of samples), which the output says. ``--full`` times it all.

Run: ``.venv/bin/python benchmarks/bench_roads.py [--full] [--slice 4000]``
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ridecomfort.excitation import ISO8608, road_profiles
from ridecomfort.excitation._base import (
    InputPoints,
    band_power,
    harmonic_bins,
    matrix_square_root,
    random_unit_coefficients,
)

LENGTH = 10_000.0  # m
SPACING = 0.05  # m
TRACKS = {"left": 0.8, "right": -0.8}  # m
SEED = 2024


def library(road):
    return road_profiles(road, LENGTH, SPACING, TRACKS, seed=SEED)


def harmonics(road):
    """The same harmonics the library draws: frequencies, amplitudes, phases per track."""
    n_samples = int(round(LENGTH / SPACING)) + 1
    points = InputPoints(
        names=tuple(TRACKS), x=np.zeros(2), y=np.array(list(TRACKS.values())), directions=("z", "z")
    )
    channel_of_track, channel_psd, n_channels = road.channels(points)
    k, lower, upper = harmonic_bins(n_samples, SPACING, road.spatial_frequency_range)
    factor = matrix_square_root(band_power(channel_psd, lower, upper))
    xi = random_unit_coefficients(np.random.default_rng(SEED), (k.size, n_channels), "harmonic")
    coefficients = math.sqrt(2.0) * np.einsum("kab,kb->ka", factor, xi)
    coefficients = coefficients[:, channel_of_track]  # in the order of TRACKS
    return k / (n_samples * SPACING), np.abs(coefficients), np.angle(coefficients)


def plain_sum(x, n, amplitude, phase, block=64):
    """Σ_k A_k cos(2π n_k x + φ_k) for each track, plain numpy, in blocks of samples."""
    out = np.empty((amplitude.shape[1], x.size))
    for start in range(0, x.size, block):
        xs = x[start : start + block]
        argument = 2.0 * np.pi * np.outer(xs, n)  # (block, K)
        for track in range(amplitude.shape[1]):
            out[track, start : start + block] = (
                np.cos(argument + phase[:, track]) @ amplitude[:, track]
            )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="time the plain sum on all samples")
    parser.add_argument("--slice", type=int, default=4000, help="samples for the plain sum")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    road = ISO8608("C")
    library(road)  # warm-up (imports, FFT plans)
    times = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        profiles = library(road)
        times.append(time.perf_counter() - start)
    fast = min(times)
    x = profiles[0].x
    n, amplitude, phase = harmonics(road)

    count = x.size if args.full else min(args.slice, x.size)
    start = time.perf_counter()
    direct = plain_sum(x[:count], n, amplitude, phase)
    measured = time.perf_counter() - start
    slow = measured * x.size / count
    difference = max(np.max(np.abs(direct[i] - profiles[i].z[:count])) for i in range(2))

    print(
        f"10 km two-track ISO 8608 class C profile, spacing {SPACING} m: "
        f"{x.size} samples x 2 tracks, {n.size} harmonics per track"
    )
    print(
        f"ridecomfort road_profiles (harmonic on the FFT grid): {fast * 1e3:8.1f} ms "
        f"(best of {args.repeat})"
    )
    how = "all samples" if args.full else f"{count} samples, scaled x{x.size / count:.1f}"
    print(f"plain numpy sum of cosines, same harmonics:          {slow:8.2f} s  ({how})")
    print(f"ratio plain / ridecomfort: {slow / fast:,.0f}x")
    print(
        f"largest difference between the two: {difference:.2e} m "
        f"(profile r.m.s. {profiles[0].rms():.4f} m)"
    )
    target_ok = fast < 0.5 and slow / fast >= 20
    print("target (< 0.5 s and >= 20x faster):", "met" if target_ok else "NOT met")


if __name__ == "__main__":
    main()
