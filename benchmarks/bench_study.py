"""Design-study throughput: designs evaluated per second, batched vs one-by-one, and the
cabin seed's GA (200 individuals x 180 generations) wall time.

Spectral weighted comfort (ISO 2631-1 Wk r.m.s. at the driver's seat) on an ISO 8608
class B road at 5 speeds (40-80 km/h), on the study's fixed frequency grid.

Run: ``.venv/bin/python benchmarks/bench_study.py [--designs N] [--workers W]``
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from ridecomfort.study.files import parse_study
from ridecomfort.study.runner import Engine


def study(model: str, points: int):
    return parse_study(
        {
            "model": model,
            "variables": {
                "seat_k": {"parameter": "seat_suspension.k", "percent": [50, 200]},
                "seat_c": {"parameter": "seat_suspension.c", "percent": [50, 200]},
            },
            "load_cases": {
                "B": {"road": "B", "speeds": [f"{v} km/h" for v in (40, 50, 60, 70, 80)]}
            },
            "responses": {"aw": {"kind": "weighted_rms", "position": "driver_seat", "axis": "z"}},
            "objectives": [{"response": "aw", "reduce": "mean"}],
            "solver": {"points": points},
            "optimize": {},
        },
        f"<bench {model}>",
    )


def rates(model: str, designs: int, points: int, workers: int) -> None:
    s = study(model, points)
    evaluator = s.evaluator()
    X = np.random.default_rng(0).uniform(0.5, 2.0, (designs, 2))
    evaluator.evaluate(X[:5])
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        start = time.perf_counter()
        for x in X[:100]:
            evaluator.evaluate(x[None])
        single = 100 / (time.perf_counter() - start)
        start = time.perf_counter()
        evaluator.evaluate(X)
        batched = designs / (time.perf_counter() - start)
    line = (
        f"{model:20s} {points:5d} pts  one-by-one {single:8.0f}/s  batched 1 core {batched:8.0f}/s"
    )
    if workers > 1:
        block = max(designs // (4 * workers), 100)
        with Engine(evaluator, None, block=block, workers=workers) as engine:
            # one block per worker first: each worker imports and rebuilds the study once
            warm = np.random.default_rng(1).uniform(0.5, 2.0, (block * workers, 2))
            engine.evaluate(warm, "warm-up")
            start = time.perf_counter()
            engine.evaluate(X, "bench")
            pooled = designs / (time.perf_counter() - start)
        line += f"  batched {workers} processes {pooled:8.0f}/s"
    print(line, flush=True)


def cabin_ga(points: int) -> None:
    """The cabin seed's GA (binary coding, 200 x 180, crossover 0.92, mutation 0.05) on
    cabin_mounts_commercial: front/rear cab mount stiffness and damping (left = right),
    weighted seat r.m.s. at 50 km/h on road B."""
    from ridecomfort.study import optimize
    from ridecomfort.study.files import load_study
    from ridecomfort.study.runner import goal_values

    s = load_study(Path(__file__).resolve().parents[1] / "examples/studies/cabin_mounts_ga.toml")
    evaluator = s.evaluator()

    def evaluate(X):
        return goal_values(evaluator, evaluator.evaluate(X).values, s.objectives, s.constraints)

    start = time.perf_counter()
    result = optimize.minimize(
        evaluate,
        s.space.lower,
        s.space.upper,
        1,
        sum((g.lower is not None) + (g.upper is not None) for g in s.constraints),
        "ga",
        population=200,
        generations=180,
        seed=1,
        encoding="binary",
        bits=12,
        crossover=0.92,
        mutation=0.05,
    )
    wall = time.perf_counter() - start
    print(
        f"GA 200 x 180 on cabin_mounts_commercial ({s.f.size} pts): {wall:.1f} s, "
        f"{result.evaluations} evaluations, best {result.F[0, 0]:.4f} at "
        f"{np.round(result.X[0], 3).tolist()}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--designs", type=int, default=20000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--points", type=int, default=600)
    args = parser.parse_args()
    rates("quarter_truck_4dof", args.designs, args.points, args.workers)
    rates("truck_3axle_24dof", max(args.designs // 20, 200), args.points, args.workers)
    cabin_ga(args.points)


if __name__ == "__main__":
    main()
