"""Excitations named on the command line: ``--road C``, ``--events quarter_truck``,
``--profile FILE.csv``, and speeds ``--speed 45km/h`` / ``--speeds 30:80:10``."""

from __future__ import annotations

import argparse

import numpy as np

from ridecomfort.errors import ModelError
from ridecomfort.units import to_si

EVENT_SETS = ("quarter_truck",)


def add_excitation_arguments(parser: argparse.ArgumentParser, events: bool = True) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--road", metavar="CLASS", help="ISO 8608 road class A..H (random road)")
    if events:
        group.add_argument(
            "--events",
            choices=EVENT_SETS,
            help="deterministic events: quarter_truck = the quarter-truck seed's eq. 7 hump "
            "(6.7 cm) and pothole (5 cm)",
        )
        group.add_argument(
            "--profile",
            metavar="CSV",
            help="measured road profile: distance and one elevation column per track",
        )
    parser.add_argument("--speed", metavar="V", help="speed with unit, e.g. 45km/h or 12.5 m/s")
    parser.add_argument(
        "--speeds",
        metavar="A:B:STEP",
        help="several speeds in km/h, e.g. 30:80:10 (inclusive) or 30,45,60",
    )


def parse_speeds(args: argparse.Namespace, default_kmh: float | None = None) -> np.ndarray:
    """Speeds [m/s] from --speed / --speeds."""
    if args.speed and args.speeds:
        raise ModelError("give --speed or --speeds, not both")
    if args.speed:
        text = args.speed.strip()
        value = to_si(
            text if any(c.isalpha() for c in text) else float(text), "speed", field="--speed"
        )
        speeds = np.array([value])
    elif args.speeds:
        text = args.speeds.replace(" ", "")
        try:
            if ":" in text:
                start, stop, step = (float(part) for part in text.split(":"))
                if step <= 0 or stop < start:
                    raise ValueError
                speeds = np.arange(start, stop + 0.5 * step, step) / 3.6
            else:
                speeds = np.array([float(part) for part in text.split(",")]) / 3.6
        except ValueError:
            raise ModelError(
                f"--speeds expects START:STOP:STEP or a comma list in km/h, got '{args.speeds}'"
            ) from None
    elif default_kmh is not None:
        speeds = np.array([default_kmh / 3.6])
    else:
        raise ModelError("give a speed: --speed 45km/h or --speeds 30:80:10")
    if np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ModelError(f"speeds must be positive, got {speeds * 3.6} km/h")
    return speeds


def build_excitation(args: argparse.Namespace, speed: float | None = None):
    """The excitation object the options describe."""
    from ridecomfort import excitation

    if getattr(args, "events", None):
        return excitation.quarter_truck_seed_events(speed if speed is not None else 7.5)
    if getattr(args, "profile", None):
        return excitation.read_profile_csv(args.profile)
    road = args.road or "C"
    return excitation.ISO8608(road.strip().upper())
