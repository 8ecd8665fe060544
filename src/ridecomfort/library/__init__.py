"""The bundled ride models, as TOML files beside this module, each with its provenance."""

from __future__ import annotations

from pathlib import Path

_FOLDER = Path(__file__).resolve().parent


def bundled_models() -> list[str]:
    """Names of the bundled models (``ridecomfort models`` lists them)."""
    return sorted(path.stem for path in _FOLDER.glob("*.toml"))


def bundled_path(name: str) -> Path | None:
    """Path of a bundled model file, or ``None`` if there is no such model."""
    path = _FOLDER / f"{name}.toml"
    return path if path.is_file() else None
