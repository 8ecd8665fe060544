"""Shared output helpers for the sub-commands: JSON, aligned text tables, CSV."""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np


def _plain(value: Any) -> Any:
    """Make numpy scalars/arrays and non-finite floats JSON-safe."""
    if isinstance(value, dict):
        return {str(key): _plain(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(item) for item in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return _plain(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


def print_json(data: Any, stream=None) -> None:
    """Write `data` as indented JSON (numpy values converted) to stdout."""
    stream = stream or sys.stdout
    json.dump(_plain(data), stream, indent=2)
    stream.write("\n")


def format_value(value: Any, digits: int = 4) -> str:
    if isinstance(value, float | np.floating):
        if not math.isfinite(value):
            return str(value)
        return f"{value:.{digits}g}"
    return str(value)


def print_table(
    header: Sequence[str], rows: Sequence[Sequence[Any]], stream=None, digits: int = 4
) -> None:
    """Print rows as a left-aligned plain-text table."""
    stream = stream or sys.stdout
    cells = [[format_value(value, digits) for value in row] for row in rows]
    widths = [len(name) for name in header]
    for row in cells:
        widths = [max(width, len(cell)) for width, cell in zip(widths, row, strict=True)]
    line = "  ".join(name.ljust(width) for name, width in zip(header, widths, strict=True))
    stream.write(line.rstrip() + "\n")
    stream.write("  ".join("-" * width for width in widths) + "\n")
    for row in cells:
        text = "  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True))
        stream.write(text.rstrip() + "\n")
