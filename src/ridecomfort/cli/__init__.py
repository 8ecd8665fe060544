"""The ``ridecomfort`` command line: parses, calls the library, writes. No physics here.

Each sub-command lives in its own module of this package with a ``register(subparsers)``
function that adds its parser and sets ``run`` (a function ``args -> int``) as default.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ridecomfort.errors import ModelError

#: sub-command modules, in the order ``ridecomfort --help`` lists them
COMMANDS = (
    "models",
    "modes",
    "frf",
    "comfort",
    "simulate",
    "rate",
    "road",
    "describe",
    "study",
    "validate",
    "rail",
    "report",
    "explore",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ridecomfort",
        description="Vehicle ride comfort: models, modes, transmissibility, ISO 2631-1 ratings.",
    )
    from ridecomfort import __version__

    parser.add_argument("--version", action="version", version=f"ridecomfort {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"ridecomfort.cli.{name}").register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit status (0 ok, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse exits 2 on bad usage, 0 on --help
        return int(exit_.code or 0)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
        return int(args.run(args) or 0)
    except ModelError as error:
        print(f"ridecomfort {args.command}: error: {error}", file=sys.stderr)
        return 2
    except (FileNotFoundError, IsADirectoryError, PermissionError) as error:
        print(f"ridecomfort {args.command}: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
