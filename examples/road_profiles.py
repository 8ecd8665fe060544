"""Road and track excitations with ridecomfort: make, check, classify, feed a model.

Writes its files to a temporary directory, or to the directory given:

    .venv/bin/python examples/road_profiles.py [OUTPUT_DIR]
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

import ridecomfort as rc

ex = rc.excitation


def main(output: Path) -> None:
    output.mkdir(parents=True, exist_ok=True)

    # 1. An ISO 8608 class C road: PSD, r.m.s., a realisation and its classification
    road = ex.ISO8608("C")
    print(
        f"class C: Gd(n0) = {road.gd_n0:.3g} m^3, r.m.s. over 0.011–2.83 cycles/m "
        f"{road.rms() * 1e3:.2f} mm"
    )
    profile = road.profile(length=2000.0, spacing=0.05, seed=0, method="harmonic")
    print(f"realised profile r.m.s. {profile.rms() * 1e3:.2f} mm")
    result = ex.classify_iso8608(profile, fit_waviness=True)
    print(
        f"classified back: class {result.road_class}, Gd(n0) = {result.gd_n0:.3g} m^3, "
        f"w = {result.waviness:.2f}"
    )

    # 2. Two coherent tracks written as a 'scan', read back with units, classified
    tracks = ex.road_profiles(road, 1000.0, 0.05, {"left": 0.8, "right": -0.8}, seed=1)
    scan = ex.write_profiles_csv(
        output / "scan.csv", tracks, unit="mm", comment="synthetic class C road (example)"
    )
    measured = ex.read_profile_csv(scan, track_y={"left": 0.8, "right": -0.8})
    for track in measured.profiles:
        print(f"{scan.name} {track.name}: class {ex.classify_iso8608(track).road_class}")

    # 3. The solver interface: cross-spectral density of a car's four inputs at 72 km/h ...
    car = {
        "axle1.left": (1.3, 0.8),
        "axle1.right": (1.3, -0.8),
        "axle2.left": (-1.6, 0.8),
        "axle2.right": (-1.6, -0.8),
    }
    f = np.linspace(0.5, 30.0, 60)
    spectra = road.cross_spectral_density(car, speed=20.0, f=f)
    print(
        f"cross-spectral density: shape {spectra.shape}, S[rear, front] phase at 5 Hz "
        f"{np.angle(spectra[9, 2, 0]):.3f} rad"
    )
    # ... and a consistent time realisation at every input
    signals = road.realise(car, speed=20.0, duration=10.0, fs=1000.0, seed=2)
    print(
        f"time realisation: {signals.displacement.shape}, front-left velocity r.m.s. "
        f"{signals['axle1.left.vel'].std():.3f} m/s"
    )

    # 4. The quarter-truck seed's hump and pothole, and the BEV seed's rig sweep (front only)
    events = ex.quarter_truck_seed_events()
    bumps = events.realise({"wheel": (0.0, 0.0)}, speed=27 / 3.6, duration=12.0, fs=1000.0)
    print(
        f"seed eq. 7 events: peak {bumps['wheel.disp'].max() * 100:.1f} cm, "
        f"trough {bumps['wheel.disp'].min() * 100:.1f} cm"
    )
    rig = ex.ShakeRig(ex.LogSineSweep(velocity_amplitude=0.05, f_start=0.5), moving="front")
    sweep = rig.realise(car, fs=500.0)
    print(
        f"rig sweep 0.5–30 Hz in {sweep.t[-1]:.0f} s; rear inputs still: "
        f"{not sweep['axle2.left.disp'].any()}"
    )

    # 5. Railway: ORE B176 low-level rails, written as an irregularity file
    rails = ex.ORE_B176("low").rail_profiles(500.0, 0.1, seed=3)
    ex.write_profiles_csv(
        output / "rails.csv",
        rails.profiles,
        unit="mm",
        comment="ORE B176 low level, rails (example)",
    )
    print(f"rails: left vertical r.m.s. {rails['left.z'].rms() * 1e3:.2f} mm")

    # 6. Powertrain: third engine order over 1630–2040 rpm (commercial-vehicle seed)
    engine = ex.EngineOrderForce(
        "frame@engine_mount", order=3, rpm=(1630.0, 2040.0), unbalance=2e-3
    )
    print(f"engine order 3: {engine.frequency_range[0]:.1f}–{engine.frequency_range[1]:.1f} Hz")
    print(f"files written to {output}")


if __name__ == "__main__":
    if len(sys.argv) > 1:
        main(Path(sys.argv[1]))
    else:
        with tempfile.TemporaryDirectory() as directory:
            main(Path(directory))
