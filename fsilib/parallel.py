"""Process pools and BLAS threads: how fsilib uses the two cores it is given.

fsilib's matrix products are small (the q-sums of the kernels: (samples × 256) · (256 × N²); the
coupled solves: batches of N × N systems), so OpenBLAS's own threads add no speed and burn the
other core spinning. Measured (one acoustic solve_shock, W = 0.3, N = 6, 2 cores): 1.07 s wall
with 1 or 2 BLAS threads, 1.06 s against 2.0 s CPU; ``python -m fsilib reproduce --quick`` 86.7 s
→ 61.5 s wall (149 → 80 s CPU) with one BLAS thread per process, results identical. Hence:

* :func:`process_pool` — fsilib's process pools: one worker per core, each worker limited to one
  BLAS thread for its whole life (the worker is fsilib's own process);
* :func:`blas_threads` — a context manager limiting BLAS threads in *this* process for the duration
  of a ``with`` block, restored on exit. The command line (``python -m fsilib``) runs every command
  inside it; library calls leave the caller's BLAS settings alone (wrap them in it, or set
  ``OPENBLAS_NUM_THREADS=1``, when running fsilib in your own pool).

Uses threadpoolctl (the standard tool for controlling the thread pools of native libraries at run
time; an environment variable is read once, at the library's load, so it cannot be set afterwards).
"""
from __future__ import annotations

import concurrent.futures
import contextlib
import os

__all__ = ["blas_threads", "process_pool", "cores"]


def cores():
    """Number of cores available to this process (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


@contextlib.contextmanager
def blas_threads(n=1):
    """Limit the BLAS libraries loaded in this process to ``n`` threads inside the ``with`` block."""
    from threadpoolctl import threadpool_limits

    from .validation import check_int

    n = check_int("n", n, lo=1, what="number of BLAS threads")
    with threadpool_limits(limits=n, user_api="blas"):
        yield


def _init_worker():
    """Initializer of fsilib's pool workers: one BLAS thread for the worker's life (threadpoolctl
    sets the limit when the object is made and restores it only on ``restore_original_limits`` or
    the exit of a ``with`` block, neither of which happens here)."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1, user_api="blas")


def process_pool(max_workers=None):
    """A :class:`concurrent.futures.ProcessPoolExecutor` of ``max_workers`` (default: one per core)
    workers, each with one BLAS thread. The caller shuts it down (``with process_pool() as ex:``)."""
    from .validation import check_int

    n = cores() if max_workers is None else check_int("max_workers", max_workers, lo=1, what="number of workers")
    return concurrent.futures.ProcessPoolExecutor(max_workers=n, initializer=_init_worker)
