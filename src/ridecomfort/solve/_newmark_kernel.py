"""Compiled inner loops (numba, optional dependency: ``pip install ridecomfort[fast]``): the
Newmark/HHT step loop of the nonlinear solver and the modal recursion of the linear one.

Same algorithm as the pure-Python loop in :mod:`ridecomfort.solve.time_nonlinear`, line for
line, on arrays; the force laws are the one implementation in
:func:`ridecomfort.model.nonlinear.law_force`, compiled here. ``available()`` says whether
numba can be imported; compiled code is cached on disk, so only the first run in a fresh
environment pays the compilation (a few seconds).
"""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np


@lru_cache(maxsize=1)
def available() -> bool:
    """numba importable and not disabled by the environment variable
    ``RIDECOMFORT_DISABLE_NUMBA=1`` (to compare or debug the numpy paths)."""
    if os.environ.get("RIDECOMFORT_DISABLE_NUMBA", "") not in ("", "0"):
        return False
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


@lru_cache(maxsize=1)
def compiled_loop():
    """The jitted step loop (compiled on first use)."""
    import numba

    from ridecomfort.model.nonlinear import law_force

    law = numba.njit(cache=True)(law_force)

    @numba.njit(cache=True)
    def evaluate(
        codes,
        parameters,
        table_velocity,
        table_force,
        offsets,
        static,
        delta,
        rate,
        forces,
        weights,
        velocity_factor,
    ):
        for j in range(codes.shape[0]):
            start, end = offsets[j], offsets[j + 1]
            value, k_j, c_j = law(
                codes[j],
                parameters[j, 0],
                parameters[j, 1],
                parameters[j, 2],
                parameters[j, 3],
                table_velocity[start:end],
                table_force[start:end],
                delta[j],
                rate[j],
                static[j],
            )
            forces[j] = value
            weights[j] = k_j + velocity_factor * c_j

    @numba.njit(cache=True)
    def laws_at(
        rows,
        q,
        v,
        input_deflection,
        input_rate,
        delta,
        rate,
        codes,
        parameters,
        table_velocity,
        table_force,
        offsets,
        static,
        forces,
        weights,
        velocity_factor,
    ):
        """Deflections and rates of the law coordinates at (q, v), then the laws there."""
        for j in range(rows.shape[0]):
            d = input_deflection[j]
            r = input_rate[j]
            for i in range(rows.shape[1]):
                d += rows[j, i] * q[i]
                r += rows[j, i] * v[i]
            delta[j] = d
            rate[j] = r
        evaluate(
            codes,
            parameters,
            table_velocity,
            table_force,
            offsets,
            static,
            delta,
            rate,
            forces,
            weights,
            velocity_factor,
        )

    @numba.njit(cache=True)
    def solve_in_place(matrix, vector):
        """Gaussian elimination with partial pivoting; `vector` becomes the solution.
        (Small systems: explicit loops beat a LAPACK call's overhead here.)"""
        n = vector.shape[0]
        for column in range(n):
            pivot = column
            for row in range(column + 1, n):
                if abs(matrix[row, column]) > abs(matrix[pivot, column]):
                    pivot = row
            if pivot != column:
                for j in range(n):
                    matrix[column, j], matrix[pivot, j] = matrix[pivot, j], matrix[column, j]
                vector[column], vector[pivot] = vector[pivot], vector[column]
            for row in range(column + 1, n):
                factor = matrix[row, column] / matrix[column, column]
                for j in range(column, n):
                    matrix[row, j] -= factor * matrix[column, j]
                vector[row] -= factor * vector[column]
        for row in range(n - 1, -1, -1):
            total = vector[row]
            for j in range(row + 1, n):
                total -= matrix[row, j] * vector[j]
            vector[row] = total / matrix[row, row]

    @numba.njit(cache=True)
    def loop(
        mass,
        damping,
        stiffness,
        rows,
        codes,
        parameters,
        table_velocity,
        table_force,
        offsets,
        static,
        law_input_deflection,
        law_input_rate,
        external,
        dt,
        alpha,
        beta,
        gamma,
        tolerance,
        q_scale,
        force_scale,
        max_iterations,
    ):
        n, n_steps = external.shape
        n_laws = codes.shape[0]
        q = np.zeros((n, n_steps))
        v = np.zeros((n, n_steps))
        a = np.zeros((n, n_steps))
        history = np.zeros((n_laws, n_steps))
        forces = np.zeros(n_laws)
        weights = np.zeros(n_laws)
        delta = np.zeros(n_laws)
        rate = np.zeros(n_laws)
        q_next = np.zeros(n)
        v_next = np.zeros(n)
        a_next = np.zeros(n)
        predictor_q = np.zeros(n)
        predictor_v = np.zeros(n)
        balance = np.zeros(n)
        previous_balance = np.zeros(n)
        residual = np.zeros(n)
        jacobian = np.zeros((n, n))
        velocity_factor = gamma / (beta * dt)
        acceleration_factor = 1.0 / (beta * dt * dt)
        linear_jacobian = mass * acceleration_factor + (1.0 + alpha) * (
            velocity_factor * damping + stiffness
        )
        for j in range(n_laws):
            delta[j] = law_input_deflection[j, 0]
            rate[j] = law_input_rate[j, 0]
        evaluate(
            codes,
            parameters,
            table_velocity,
            table_force,
            offsets,
            static,
            delta,
            rate,
            forces,
            weights,
            velocity_factor,
        )
        initial = external[:, 0] - rows.T @ forces
        a[:, 0] = np.linalg.solve(mass, initial)
        for j in range(n_laws):
            history[j, 0] = forces[j]
        for i in range(n):
            total = -external[i, 0]
            for j in range(n_laws):
                total += rows[j, i] * forces[j]
            previous_balance[i] = total
        for k in range(n_steps - 1):
            for i in range(n):
                predictor_q[i] = q[i, k] + dt * v[i, k] + dt * dt * (0.5 - beta) * a[i, k]
                predictor_v[i] = v[i, k] + dt * (1.0 - gamma) * a[i, k]
                q_next[i] = q[i, k] + dt * v[i, k] + 0.5 * dt * dt * a[i, k]
            converged = False
            for _ in range(max_iterations):
                for i in range(n):
                    a_next[i] = (q_next[i] - predictor_q[i]) * acceleration_factor
                    v_next[i] = predictor_v[i] + gamma * dt * a_next[i]
                laws_at(
                    rows,
                    q_next,
                    v_next,
                    law_input_deflection[:, k + 1],
                    law_input_rate[:, k + 1],
                    delta,
                    rate,
                    codes,
                    parameters,
                    table_velocity,
                    table_force,
                    offsets,
                    static,
                    forces,
                    weights,
                    velocity_factor,
                )
                largest_residual = 0.0
                for i in range(n):
                    total = -external[i, k + 1]
                    inertia = 0.0
                    for l in range(n):
                        total += damping[i, l] * v_next[l] + stiffness[i, l] * q_next[l]
                        inertia += mass[i, l] * a_next[l]
                    for j in range(n_laws):
                        total += rows[j, i] * forces[j]
                    balance[i] = total
                    residual[i] = -(inertia + (1.0 + alpha) * total - alpha * previous_balance[i])
                    largest_residual = max(largest_residual, abs(residual[i]))
                for i in range(n):
                    for l in range(n):
                        value = linear_jacobian[i, l]
                        for j in range(n_laws):
                            value += (1.0 + alpha) * weights[j] * rows[j, i] * rows[j, l]
                        jacobian[i, l] = value
                solve_in_place(jacobian, residual)  # residual now holds the correction
                largest_correction = 0.0
                for i in range(n):
                    q_next[i] += residual[i]
                    largest_correction = max(largest_correction, abs(residual[i]))
                if (
                    largest_correction <= tolerance * q_scale
                    and largest_residual <= 1e3 * tolerance * force_scale
                ):
                    converged = True
                    break
            if not converged:
                return q, v, a, history, k + 1
            for i in range(n):
                a_next[i] = (q_next[i] - predictor_q[i]) * acceleration_factor
                v_next[i] = predictor_v[i] + gamma * dt * a_next[i]
                q[i, k + 1] = q_next[i]
                v[i, k + 1] = v_next[i]
                a[i, k + 1] = a_next[i]
            laws_at(
                rows,
                q_next,
                v_next,
                law_input_deflection[:, k + 1],
                law_input_rate[:, k + 1],
                delta,
                rate,
                codes,
                parameters,
                table_velocity,
                table_force,
                offsets,
                static,
                forces,
                weights,
                velocity_factor,
            )
            for j in range(n_laws):
                history[j, k + 1] = forces[j]
            for i in range(n):
                total = -external[i, k + 1]
                for l in range(n):
                    total += damping[i, l] * v_next[l] + stiffness[i, l] * q_next[l]
                for j in range(n_laws):
                    total += rows[j, i] * forces[j]
                previous_balance[i] = total
        return q, v, a, history, -1

    return loop


#: fast-math flags for the modal recursion: reassociation and fused multiply-add let the
#: loop over modes vectorise; NaN and inf keep their meaning (no 'nnan', 'ninf')
_MODAL_FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}


@lru_cache(maxsize=1)
def compiled_modal_recursion():
    """Jitted modal recursion of the exact linear solver (time_linear.py).

    ``z_{k+1} = lambda z_k + S w_k + E w_{k+1}`` from ``z_0 = 0`` for all modes in one loop
    over samples, in real arithmetic (real and imaginary parts as separate arrays, so the
    loop over modes vectorises). ``project`` returns the outputs ``Re(P z)`` accumulated
    as it goes (few outputs); ``store`` returns ``z`` time-major as interleaved
    (re, im) pairs for one matrix product afterwards (many outputs).
    """
    import numba

    @numba.njit(cache=True, fastmath=_MODAL_FASTMATH)
    def advance(k, w, lr, li, sr, si, er, ei, zr, zi, gr, gi):
        n_in, n_modes = sr.shape
        for j in range(n_modes):
            gr[j] = lr[j] * zr[j] - li[j] * zi[j]
            gi[j] = lr[j] * zi[j] + li[j] * zr[j]
        for i in range(n_in):
            now, later = w[k, i], w[k + 1, i]
            for j in range(n_modes):
                gr[j] += sr[i, j] * now + er[i, j] * later
                gi[j] += si[i, j] * now + ei[i, j] * later
        for j in range(n_modes):
            zr[j] = gr[j]
            zi[j] = gi[j]

    @numba.njit(cache=True, fastmath=_MODAL_FASTMATH)
    def project(lr, li, sr, si, er, ei, w, pr, pi):
        n_modes = lr.shape[0]
        n_t = w.shape[0]
        n_out = pr.shape[0]
        y = np.zeros((n_out, n_t))
        zr, zi = np.zeros(n_modes), np.zeros(n_modes)
        gr, gi = np.zeros(n_modes), np.zeros(n_modes)
        for k in range(n_t - 1):
            advance(k, w, lr, li, sr, si, er, ei, zr, zi, gr, gi)
            for o in range(n_out):
                total = 0.0
                for j in range(n_modes):
                    total += pr[o, j] * zr[j] - pi[o, j] * zi[j]
                y[o, k + 1] = total
        return y

    @numba.njit(cache=True, fastmath=_MODAL_FASTMATH)
    def store(lr, li, sr, si, er, ei, w):
        n_modes = lr.shape[0]
        n_t = w.shape[0]
        z = np.zeros((n_t, 2 * n_modes))
        zr, zi = np.zeros(n_modes), np.zeros(n_modes)
        gr, gi = np.zeros(n_modes), np.zeros(n_modes)
        for k in range(n_t - 1):
            advance(k, w, lr, li, sr, si, er, ei, zr, zi, gr, gi)
            for j in range(n_modes):
                z[k + 1, 2 * j] = zr[j]
                z[k + 1, 2 * j + 1] = zi[j]
        return z

    return project, store


def encode_laws(laws) -> tuple:
    """Laws as arrays: codes, (n_laws, 4) parameters, flat tables and their offsets."""
    codes, parameters, velocities, forces, offsets = [], [], [], [], [0]
    for law in laws:
        code, values, table_velocity, table_force = law.encoded()
        codes.append(code)
        parameters.append(values)
        velocities.append(np.asarray(table_velocity, dtype=float))
        forces.append(np.asarray(table_force, dtype=float))
        offsets.append(offsets[-1] + len(table_velocity))
    return (
        np.array(codes, dtype=np.int64),
        np.array(parameters, dtype=float).reshape(len(laws), 4),
        np.concatenate(velocities) if velocities else np.zeros(0),
        np.concatenate(forces) if forces else np.zeros(0),
        np.array(offsets, dtype=np.int64),
    )
