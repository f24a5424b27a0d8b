"""Parameter sweeps: a grid (or random samples) over parameters, scenario options or initial
states, run by the batch engine on one of three backends, with metrics per run.

    res = sweep("rotary_pendulum", "passive", vary=["m3=0.03:0.05:5", "p0.q3=0.1:0.5:3"],
                metrics=["final", "max_abs"], backend="batch")
    res.to_csv("results.csv"); res.plot("results.png")

Keys of ``vary`` (``KEY=START:STOP:NUM``; with ``samples`` NUM may be left out, ``KEY=START:STOP``):
  a parameter name (``m3``) or ``param.m3``: the mechanism is loaded once per distinct value set;
  a scenario option (a keyword of the scenario's factory, e.g. ``push_torque``) or ``option.NAME``;
  ``p0.NAME`` / ``pd0.NAME``: the initial value of paper coordinate NAME (rad, m) or its rate.

Backends (all run ``run_chunk``: the batch engine on a chunk of runs; results in run order):
  batch      in this process, chunks of ``chunk_size`` runs, ``threads`` OpenMP threads for ABA;
  processes  ``run_many`` on a process pool of ``threads`` workers (one chunk per task, 1 thread each);
  dask       ``run_many`` on a Dask distributed cluster: the scheduler at ``scheduler`` (an address
             such as tcp://host:8786), or a LocalCluster of ``threads`` single-threaded workers
             started and closed here.
A progress bar (tqdm, stderr) follows the runs in every backend. A script that runs the processes
or dask backend must guard its top level with ``if __name__ == "__main__":`` (worker processes are
spawned and import the script again; without the guard Dask reports "Nanny failed to start").

``run_many(fn, items, workers, executor)`` is the generic fan-out these backends use: serial, a
process pool (Pinocchio's Python calls hold the GIL, so processes, not threads), or any
``concurrent.futures.Executor`` (a Dask client's ``get_executor()``). ``fn`` must be a module-level
function of one item (pickled to the workers) that loads what it needs itself.

Files: this module runs a sweep on its backend; ``keys`` parses what is varied and makes the
points, ``runs`` runs one chunk and computes the metrics, ``result`` holds the table.
"""
from __future__ import annotations

import itertools
import math
import os
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed

from ..errors import ZooError
# re-exported: these lived here before the split (callers and the CLI import them from lagrangian_zoo.sweep)
from .keys import (MAX_RUNS, Vary, check_distinct, parse_vary, points, resolve_key,  # noqa: F401
                         scenario_options)
from .result import SweepResult, column_unit  # noqa: F401
from .runs import (BUILTIN_METRICS, LABEL_TOL, _build_rows, check_labels, check_metrics,  # noqa: F401
                         run_chunk, scenario_setup)

BACKENDS = ("batch", "processes", "dask")
SCHEDULER_TIMEOUT = 5.0   # [s] to reach a Dask scheduler before giving up (a clear error, no hang)


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def run_many(fn, items, workers: int = 1, executor: Executor | None = None, progress=None) -> list:
    """[fn(item) for item in items], serially, on ``workers`` processes, or on ``executor``;
    results in item order. progress: optional callable(item_index) called as each item finishes."""
    items = list(items)
    if executor is None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ZooError(f"workers = {workers!r} is not allowed; use a whole number >= 1 "
                           f"(this machine has {default_workers()} cores)")
        if workers == 1 or len(items) <= 1:
            out = []
            for i, item in enumerate(items):
                out.append(fn(item))
                if progress:
                    progress(i)
            return out
        with ProcessPoolExecutor(max_workers=min(workers, len(items))) as pool:
            return _collect(pool, fn, items, progress)
    return _collect(executor, fn, items, progress)


def _collect(executor, fn, items, progress):
    futures = {executor.submit(fn, item): i for i, item in enumerate(items)}
    out = [None] * len(items)
    for fut in as_completed(futures):
        i = futures[fut]
        out[i] = fut.result()
        if progress:
            progress(i)
    return out


def check_run_options(t_final, dt, settle_tol) -> None:
    """What simulate refuses, refused up front (None: the scenario's): t_final, dt > 0; settle_tol > 0."""
    from ..simulate import _positive_seconds
    for value, name in ((t_final, "t_final"), (dt, "dt")):
        if value is not None:
            _positive_seconds(value, name)
    if isinstance(settle_tol, bool) or not isinstance(settle_tol, (int, float)) or not (
            math.isfinite(settle_tol) and settle_tol > 0):
        raise ZooError(f"--settle-tol {settle_tol!r} is not allowed; it must be a band > 0 (rad or m)")


def connect_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT):
    """A dask.distributed Client of the scheduler at ``address``, or a ZooError within ``timeout``."""
    try:
        from distributed import Client
    except ImportError:
        raise ZooError("the dask backend needs dask.distributed: pip install 'lagrangian-zoo[dask]'") from None
    try:
        return Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise ZooError(f"cannot reach a Dask scheduler at {address!r} within {timeout:g} s "
                       f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else 'no answer'}); "
                       f"start one (dask scheduler) or leave out --scheduler for a local cluster") from None


def sweep(name: str, scenario: str | None = None, vary=(), samples: int | None = None, seed: int = 0,
          metrics=None, backend: str = "batch", scheduler: str | None = None, threads: int = 1,
          t_final: float | None = None, dt: float | None = None, integrator: str = "rk4",
          record_every: int | None = 1, chunk_size: int | None = None, settle_tol: float = 0.01,
          overrides: dict | None = None, options: dict | None = None, variant: str = "consistent",
          progress: bool = True) -> SweepResult:
    """Run a sweep (see the module docstring). threads: ABA threads (batch), worker processes
    (processes) or local Dask workers (dask, without scheduler); chunk_size: runs per batch
    (default: all at once for batch, an even split over the workers otherwise)."""
    from ..batch import check_threads
    from ..mechanisms import get
    spec = get(name)
    scenario = scenario or spec.default_scenario
    if backend not in BACKENDS:
        raise ZooError(f"unknown backend {backend!r}; allowed: {', '.join(BACKENDS)}")
    threads = check_threads(threads)
    if scheduler is not None and backend != "dask":
        raise ZooError(f"--scheduler is for --backend dask (got --backend {backend})")
    if not vary:
        raise ZooError("nothing to vary: give at least one --vary KEY=START:STOP:NUM")
    varies = [v if isinstance(v, Vary) else parse_vary(v, spec, scenario, samples) for v in vary]
    check_distinct(spec, scenario, varies, options)
    metrics = check_metrics(metrics)
    check_run_options(t_final, dt, settle_tol)
    pts = points(varies, samples, seed)
    fixed = dict(overrides or {})
    _check_parameters(spec, varies, pts, fixed, variant)
    base = dict(name=name, scenario=scenario, varies=[v.__dict__ for v in varies], metrics=metrics,
                t_final=t_final, dt=dt, integrator=integrator, record_every=record_every, settle_tol=settle_tol,
                overrides=fixed, options=dict(options or {}), variant=variant)
    n = len(pts)
    if chunk_size is None:
        chunk_size = min(n, 1000) if backend == "batch" else max(1, math.ceil(n / (2 * threads)))
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ZooError(f"chunk_size = {chunk_size!r} is not allowed; use a whole number >= 1")
    chunks = [dict(base, points=pts[i:i + chunk_size], threads=threads if backend == "batch" else 1)
              for i in range(0, n, chunk_size)]
    if backend != "batch":
        _kernel_first(chunks[0])
    results = _run_chunks(chunks, backend, threads, scheduler, f"sweep {name}/{scenario} ({backend})", progress)
    rows = [{"run": i, **p, **r} for i, (p, r) in enumerate(zip(pts, itertools.chain.from_iterable(results)))]
    return SweepResult(name=name, scenario=scenario, keys=[v.key for v in varies], rows=rows, grid=samples is None,
                       info={"backend": backend, "threads": threads, "chunks": len(chunks), "runs": n})


def _check_parameters(spec, varies, pts, fixed: dict, variant: str) -> None:
    """Every parameter set of the sweep resolved before any run (one bad value fails the sweep up
    front), and the fixed overrides and variant loaded once."""
    from ..mechanism import load
    for p in pts:
        spec.resolve({**fixed, **{v.name: p[v.key] for v in varies if v.kind == "param"}})
    load(spec.name, variant=variant, **fixed)


def _run_chunks(chunks, backend: str, threads: int, scheduler, desc: str, progress: bool) -> list:
    """Every chunk's rows, in chunk order, on the backend, under one tqdm progress bar of runs."""
    from tqdm import tqdm
    n = sum(len(c["points"]) for c in chunks)
    bar = tqdm(total=n, desc=desc, unit="run", disable=not progress)

    def done(i):
        bar.update(len(chunks[i]["points"]))

    try:
        if backend == "batch":   # in this process: the bar follows the integration inside each chunk
            results, finished = [], 0
            for chunk in chunks:
                size = len(chunk["points"])

                def inside(fraction, finished=finished, size=size):
                    bar.n = min(n, finished + int(fraction * size))
                    bar.refresh()
                results.append(run_chunk(chunk, progress=inside if progress else None))
                finished += size
            return results
        if backend == "processes":
            return run_many(run_chunk, chunks, workers=threads, progress=done)
        return _run_dask(chunks, scheduler, threads, done)
    finally:
        bar.close()


def _kernel_first(chunk) -> None:
    """Build the compiled kernel here, before the workers start (and before the progress bar), when
    the sweep's plant can use it: workers then load it from the cache instead of each waiting on the
    build's lock, and the caller's timing (``kernel.stopwatch``) leaves the build out."""
    from .. import kernel
    if kernel.mode() == "off":
        return
    plants = _build_rows(dict(chunk, points=chunk["points"][:1]))[0]
    kernel.for_plant(plants[0])


def _run_dask(chunks, scheduler, threads, done):
    if scheduler is not None:
        client = connect_scheduler(scheduler)
        try:
            return run_many(run_chunk, chunks, executor=client.get_executor(), progress=done)
        finally:
            client.close()
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ZooError("the dask backend needs dask.distributed: pip install 'lagrangian-zoo[dask]'") from None
    with LocalCluster(n_workers=threads, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        return run_many(run_chunk, chunks, executor=client.get_executor(), progress=done)
