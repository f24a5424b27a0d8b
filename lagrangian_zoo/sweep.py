"""Many independent simulations (parameter sweeps, random starts): how the work scales.

- one process: ``run_many(fn, items)`` (workers=1), plain loop;
- one machine: ``run_many(fn, items, workers=N)``, a process pool (Pinocchio's Python calls hold the
  GIL, so threads would not run simulations in parallel; processes do, one per core);
- beyond one machine: pass any ``concurrent.futures.Executor`` as ``executor``, e.g. Dask's
  ``dask.distributed.Client(address).get_executor()``, and the same call fans out over a cluster.

``fn`` must be a module-level function of one item (it is pickled to the workers) that loads what it
needs itself (a Pinocchio model is not shared between processes). Results come back in item order.
"""
from __future__ import annotations

import os
from concurrent.futures import Executor, ProcessPoolExecutor

from .errors import ZooError


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def run_many(fn, items, workers: int = 1, executor: Executor | None = None) -> list:
    """[fn(item) for item in items], serially, on ``workers`` processes, or on ``executor``."""
    items = list(items)
    if executor is not None:
        return list(executor.map(fn, items))
    if not isinstance(workers, int) or workers < 1:
        raise ZooError(f"workers = {workers!r} is not allowed; use a whole number >= 1 "
                       f"(this machine has {default_workers()} cores)")
    if workers == 1 or len(items) <= 1:
        return [fn(item) for item in items]
    with ProcessPoolExecutor(max_workers=min(workers, len(items))) as pool:
        return list(pool.map(fn, items))
