"""Design matrices: one-at-a-time, grids, full factorials, Taguchi arrays, optimal LHS,
Sobol and Morris samples. Each function takes the :class:`DesignSpace` and returns the
design matrix ``X`` (n_designs, n_variables) in variable units.

Libraries: Taguchi arrays from ``pydoe`` 1.7.0 (``get_orthogonal_array``; pyDOE3 mislabels
L27/L36 and lacks the classic L18, shared/research/design_exploration.md §3), the optimal
Latin hypercube from ``scipy.stats.qmc.LatinHypercube(optimization="random-cd")`` (§4),
Sobol and Morris samples from SALib (§6). All are imported inside the functions.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from ridecomfort.errors import ModelError, unknown
from ridecomfort.study.space import DesignSpace

Array = NDArray[np.float64]

#: Taguchi array names accepted -> pydoe 1.7.0 names
TAGUCHI = {
    "L4": "L4(2^3)",
    "L8": "L8(2^7)",
    "L9": "L9(3^4)",
    "L12": "L12(2^11)",
    "L16": "L16(2^15)",
    "L18": "L18(2^1 3^7)",
    "L27": "L27(3^13)",
    "L36": "L36(2^11 3^12)",
}


def one_at_a_time(space: DesignSpace, percent: float = 20.0) -> tuple[Array, list[tuple]]:
    """Baseline plus each variable at ``baseline * (1 -/+ percent/100)``, others at baseline.

    Returns
    -------
    X
        (1 + 2 n_variables, n_variables); row 0 is the baseline.
    labels
        ``(variable, relative change)`` per row (``(None, 0.0)`` for the baseline).
    """
    base = space.baseline
    rows, labels = [base.copy()], [(None, 0.0)]
    for column, variable in enumerate(space.variables):
        for sign in (-1.0, 1.0):
            row = base.copy()
            row[column] = base[column] * (1.0 + sign * percent / 100.0)
            rows.append(row)
            labels.append((variable.name, sign * percent / 100.0))
    return np.array(rows), labels


def grid(space: DesignSpace, names: list[str], points: int = 21) -> tuple[Array, list[Array]]:
    """Full grid over 1-2 variables (others at baseline), ``points`` per variable.

    Returns X (points**k, n_variables) and the axis values of each gridded variable.
    """
    if not 1 <= len(names) <= 2:
        raise ModelError("a grid sweeps 1 or 2 variables", field="grid.variables")
    for name in names:
        if name not in space.names:
            raise ModelError(unknown("variable", name, space.names), field="grid.variables")
    axes = [
        np.linspace(
            space.variables[space.names.index(n)].lower,
            space.variables[space.names.index(n)].upper,
            points,
        )
        for n in names
    ]
    mesh = np.meshgrid(*axes, indexing="ij")
    X = np.tile(space.baseline, (mesh[0].size, 1))
    for name, values in zip(names, mesh, strict=True):
        X[:, space.names.index(name)] = values.ravel()
    return X, axes


def full_factorial(space: DesignSpace, levels: int = 3) -> tuple[Array, NDArray[np.intp]]:
    """All combinations of `levels` levels per variable: X and the level indices."""
    if levels not in (2, 3):
        raise ModelError(f"full factorial levels must be 2 or 3, got {levels}", field="doe.levels")
    codes = np.array(list(itertools.product(range(levels), repeat=len(space.variables))))
    return _from_codes(space, codes, [levels] * len(space.variables)), codes


def taguchi_array(name: str) -> NDArray[np.intp]:
    """The Taguchi orthogonal array `name` (``"L9"``, ``"L18"``, ``"L27"`` ...), 0-based."""
    if name not in TAGUCHI:
        raise ModelError(unknown("orthogonal array", name, TAGUCHI), field="doe.array")
    import pydoe

    return np.asarray(pydoe.get_orthogonal_array(TAGUCHI[name]), dtype=int)


def taguchi(space: DesignSpace, array: str = "L27") -> tuple[Array, NDArray[np.intp]]:
    """Variables assigned to the first columns of an orthogonal array with room for them.

    For L18 the first column has 2 levels: a variable lands there only if the array has
    no other room (variables take the 3-level columns first).
    """
    table = taguchi_array(array)
    n_var = len(space.variables)
    level_counts = [int(column.max()) + 1 for column in table.T]
    order = sorted(range(table.shape[1]), key=lambda j: -level_counts[j])
    if n_var > table.shape[1]:
        raise ModelError(
            f"{array} has {table.shape[1]} columns, the study {n_var} variables",
            field="doe.array",
        )
    columns = sorted(order[:n_var])
    codes = table[:, columns]
    return _from_codes(space, codes, [level_counts[j] for j in columns]), codes


def _from_codes(space: DesignSpace, codes: NDArray[np.intp], levels: list[int]) -> Array:
    X = np.empty(codes.shape)
    for column, (variable, count) in enumerate(zip(space.variables, levels, strict=True)):
        X[:, column] = variable.level_values(count)[codes[:, column]]
    return X


def latin_hypercube(space: DesignSpace, samples: int, seed: int = 1) -> Array:
    """Optimal (centred-discrepancy optimised) Latin hypercube of `samples` designs."""
    from scipy.stats import qmc

    sampler = qmc.LatinHypercube(d=len(space.variables), optimization="random-cd", rng=seed)
    return space.unit_scale(sampler.random(samples))


def salib_problem(space: DesignSpace) -> dict:
    """The SALib problem dict of the space."""
    return {
        "num_vars": len(space.variables),
        "names": space.names,
        "bounds": [[v.lower, v.upper] for v in space.variables],
    }


def sobol_sample(
    space: DesignSpace, samples: int, seed: int = 1, second_order: bool = False
) -> Array:
    """Saltelli/Sobol sample of SALib: ``samples (D + 2)`` rows (``2D + 2`` with second
    order); `samples` should be a power of 2."""
    from SALib.sample import sobol

    return sobol.sample(salib_problem(space), samples, calc_second_order=second_order, seed=seed)


def morris_sample(space: DesignSpace, trajectories: int, seed: int = 1, levels: int = 4) -> Array:
    """Morris elementary-effects sample of SALib, ``trajectories (D + 1)`` rows."""
    from SALib.sample import morris

    return morris.sample(salib_problem(space), trajectories, num_levels=levels, seed=seed)
