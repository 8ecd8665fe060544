"""One BLAS thread inside small-matrix inner loops.

On a 2-core machine OpenBLAS's default threads make small matrix products 1.7-3x slower
(measured, issue 5). ``threadpoolctl.threadpool_limits`` rescans the loaded libraries at
every call (about 1 ms); the controller here scans once per process.
"""

from __future__ import annotations

from functools import lru_cache


@lru_cache(maxsize=1)
def _controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def single_blas_thread():
    """Context manager: BLAS/OpenMP pools limited to one thread while it is active."""
    return _controller().limit(limits=1)
