"""Quantities with units at the boundary: parse once, check the dimension, return SI floats.

Model files, study files and the command line may write a quantity as a number (taken as SI)
or as a string with its unit (``"206 N/mm"``, ``"7.2 N*s/mm"``, ``"1.5 t"``, ``"45 km/h"``).
:func:`to_si` converts either to a float in SI units and refuses a wrong dimension, so the
physics kernels never see a unit. pint is imported only when a string has to be parsed.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

from ridecomfort.errors import ModelError, unknown

#: SI unit of each physical dimension used in ridecomfort; the unit string is what pint
#: converts to and what error messages show.
SI_UNITS: dict[str, str] = {
    "dimensionless": "dimensionless",
    "length": "m",
    "mass": "kg",
    "time": "s",
    "frequency": "Hz",
    "angle": "rad",
    "speed": "m/s",
    "acceleration": "m/s**2",
    "force": "N",
    "moment": "N*m",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "rotational_stiffness": "N*m/rad",
    "rotational_damping": "N*m*s/rad",
    "inertia": "kg*m**2",
    "spatial_frequency": "1/m",
    "road_psd": "m**3",
    "angular_velocity": "rad/s",
}


@lru_cache(maxsize=1)
def _registry():
    import pint

    registry = pint.UnitRegistry()
    # "t" is the tonne in vehicle data sheets; pint's default "t" is also the metric ton.
    return registry


@lru_cache(maxsize=4096)
def _parse(text: str, dimension: str) -> float:
    import pint

    registry = _registry()
    try:
        quantity = registry.Quantity(text)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError) as error:
        raise ValueError(f"cannot read '{text}' as a quantity ({error})") from None
    except Exception as error:  # pint raises assorted errors (tokenize, attribute) on junk
        raise ValueError(f"cannot read '{text}' as a quantity ({error})") from None
    target = registry.Unit(SI_UNITS[dimension])
    if not isinstance(quantity, registry.Quantity):  # a bare number parsed from a string
        quantity = registry.Quantity(float(quantity), "dimensionless")
    if quantity.dimensionality != target.dimensionality:
        raise ValueError(
            f"'{text}' has dimension {quantity.dimensionality}, expected {dimension} "
            f"(e.g. '{SI_UNITS[dimension]}')"
        )
    return float(quantity.to(target).magnitude)


def to_si(
    value: Any,
    dimension: str,
    *,
    source: str | None = None,
    field: str | None = None,
) -> float:
    """Convert a number (taken as SI) or a string with a unit to an SI float.

    Parameters
    ----------
    value
        A real number, already in SI units, or a string such as ``"206 N/mm"``.
    dimension
        One of :data:`SI_UNITS` (``"stiffness"``, ``"damping"``, ``"mass"`` ...).
    source, field
        Where the value came from, for the error message.

    Returns
    -------
    float
        The value in the SI unit of `dimension`.

    Raises
    ------
    ModelError
        If the value is not a finite number, cannot be parsed, or has another dimension.
    """
    if dimension not in SI_UNITS:
        raise ValueError(unknown("dimension", dimension, SI_UNITS))
    if isinstance(value, bool):
        raise ModelError(
            f"expected a number or a quantity in {SI_UNITS[dimension]}, got {value!r}",
            source=source,
            field=field,
        )
    if isinstance(value, int | float):
        number = float(value)
    elif isinstance(value, str):
        try:
            number = _parse(value.strip(), dimension)
        except ValueError as error:
            raise ModelError(str(error), source=source, field=field) from None
    else:
        raise ModelError(
            f"expected a number (SI, {SI_UNITS[dimension]}) or a string with a unit, "
            f"got {type(value).__name__} {value!r}",
            source=source,
            field=field,
        )
    if not math.isfinite(number):
        raise ModelError(f"value must be finite, got {value!r}", source=source, field=field)
    return number
