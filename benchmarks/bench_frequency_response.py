"""FRF of a 50-DOF chain on 10,000 frequencies: ridecomfort beside its peers.

Peers, all computing the same path (last mass acceleration per unit base displacement):

* a straightforward loop of ``numpy.linalg.solve`` per frequency on ``K - w^2 M + j w C``;
* ``scipy.signal.freqresp`` of the state-space model (displacement and velocity inputs).

Run: ``python benchmarks/bench_frequency_response.py``. Target (issue 2): ridecomfort at
least 10x faster than the loop.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import scipy.signal
from threadpoolctl import threadpool_limits

import ridecomfort as rc
from ridecomfort.model import Model

N_DOFS = 50
N_FREQUENCIES = 10_000


def chain_document(n: int) -> dict:
    """n masses in a vertical chain on a base input: varied values so modes are distinct."""
    rng = np.random.default_rng(0)
    bodies = {f"m{i}": {"mass": float(rng.uniform(5, 50)), "dofs": ["z"]} for i in range(n)}
    elements = {
        "base_spring": {
            "kind": "spring_damper",
            "a": {"body": "m0"},
            "b": {"input": "base"},
            "direction": "z",
            "k": 2e5,
            "c": 50.0,
        },
    }
    for i in range(1, n):
        elements[f"link{i}"] = {
            "kind": "spring_damper",
            "a": {"body": f"m{i}"},
            "b": {"body": f"m{i - 1}"},
            "direction": "z",
            "k": float(rng.uniform(5e4, 2e5)),
            "c": float(rng.uniform(20, 200)),
        }
    return {
        "name": "chain",
        "bodies": bodies,
        "inputs": {"base": {"position": [0, 0, 0]}},
        "elements": elements,
    }


def best_of(function, repeats=3):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main() -> None:
    system = Model(chain_document(N_DOFS)).assemble()
    output = f"m{N_DOFS - 1}.z.acc"
    f = np.geomspace(0.1, 200.0, N_FREQUENCIES)
    w = 2 * np.pi * f
    out = system.output_indices([output])[0]

    def ridecomfort_frf():
        return rc.frequency_response(system, f, inputs=["base"], outputs=[output]).H[:, 0, 0]

    def numpy_loop():
        response = np.empty(len(f), dtype=complex)
        for i, omega in enumerate(w):
            dynamic = system.K - omega**2 * system.M + 1j * omega * system.C
            motion = np.linalg.solve(
                dynamic, system.input_stiffness[:, 0] + 1j * omega * system.input_damping[:, 0]
            )
            response[i] = -(omega**2) * (system.output_acceleration[out] @ motion)
        return response

    space = system.state_space(outputs=[output], inputs=["base"])

    def scipy_freqresp():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            _, displacement = scipy.signal.freqresp(
                scipy.signal.StateSpace(space.A, space.B[:, :1], space.C, space.D[:, :1]), w
            )
            _, velocity = scipy.signal.freqresp(
                scipy.signal.StateSpace(space.A, space.B[:, 1:], space.C, space.D[:, 1:]), w
            )
        return displacement + 1j * w * velocity

    # small matrices: BLAS threads only add overhead on this 2-core machine, for every peer
    with threadpool_limits(1):
        t_ours, ours = best_of(ridecomfort_frf)
        t_loop, loop = best_of(numpy_loop)
        t_scipy, via_scipy = best_of(scipy_freqresp)
    scale = np.abs(loop).max()
    print(f"FRF of a {N_DOFS}-DOF chain on {N_FREQUENCIES} frequencies (best of 3)")
    print(f"  ridecomfort.frequency_response : {t_ours * 1e3:8.1f} ms")
    print(
        f"  numpy.linalg.solve loop        : {t_loop * 1e3:8.1f} ms   "
        f"ratio {t_loop / t_ours:6.1f}x   max diff {np.abs(ours - loop).max() / scale:.1e}"
    )
    print(
        f"  scipy.signal.freqresp (ss)     : {t_scipy * 1e3:8.1f} ms   "
        f"ratio {t_scipy / t_ours:6.1f}x   max diff "
        f"{np.abs(ours - via_scipy).max() / scale:.1e} (scipy converts to a polynomial "
        "ratio, which at 50 DOF loses accuracy or overflows to nan)"
    )
    print(
        f"  target: >= 10x faster than the loop -> {'met' if t_loop / t_ours >= 10 else 'MISSED'}"
    )


if __name__ == "__main__":
    main()
