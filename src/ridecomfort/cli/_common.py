"""Arguments and loaders shared by the sub-commands."""

from __future__ import annotations

import argparse

from ridecomfort.errors import ModelError


def add_model_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", help="bundled model name or path to a .toml file")


def add_json_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def parse_set(values: list[str] | None) -> dict[str, str]:
    """``--set seat_suspension.k=25N/mm`` pairs as a dict (values parsed by the model)."""
    changes: dict[str, str] = {}
    for item in values or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ModelError(f"--set expects NAME=VALUE, got '{item}'")
        text = value.strip()
        try:
            changes[name.strip()] = float(text)  # type: ignore[assignment]
        except ValueError:
            changes[name.strip()] = text
    return changes


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="change a parameter, e.g. --set seat_suspension.k='25 N/mm' (repeatable)",
    )


def load(args: argparse.Namespace):
    """The model named on the command line, with any ``--set`` changes applied."""
    from ridecomfort.model import load_model

    model = load_model(args.model)
    changes = parse_set(getattr(args, "set", None))
    return model.with_parameters(changes) if changes else model
