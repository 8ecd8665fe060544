"""Errors raised for bad input anywhere in ridecomfort."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class ModelError(ValueError):
    """Bad input: a model file, a study file, a signal or an argument.

    The message names where the problem is (file and field, when known) and what would be
    valid. The command line prints it as one line and exits with status 2.

    Parameters
    ----------
    message
        What is wrong and what would be valid.
    source
        The file (or other origin) the bad value came from, if any.
    field
        The dotted key of the bad value, if any (``elements.front_tyre.k``).
    """

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None):
        self.source = source
        self.field = field
        self.reason = message
        where = ": ".join(part for part in (source, field) if part)
        super().__init__(f"{where}: {message}" if where else message)


def nearest(name: str, valid: Iterable[str]) -> str:
    """Return a " (did you mean 'x'?)" hint for a misspelt name, or ``""`` if none is close."""
    matches = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.6)
    return f" (did you mean '{matches[0]}'?)" if matches else ""


def unknown(kind: str, name: str, valid: Iterable[str]) -> str:
    """Message for an unknown name: says the nearest valid one and lists the valid ones."""
    valid = sorted(valid)
    listed = ", ".join(valid) if len(valid) <= 30 else ", ".join(valid[:30]) + ", ..."
    return f"unknown {kind} '{name}'{nearest(name, valid)}; valid: {listed or 'none'}"
