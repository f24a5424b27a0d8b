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
"""
from __future__ import annotations

import csv
import importlib
import importlib.util
import itertools
import math
import os
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import UnknownNameError, ZooError

BACKENDS = ("batch", "processes", "dask")
BUILTIN_METRICS = ("final", "max_abs", "settle_time", "energy_balance")
SCHEDULER_TIMEOUT = 5.0   # [s] to reach a Dask scheduler before giving up (a clear error, no hang)
MAX_RUNS = 1_000_000      # runs of one sweep, grid or --samples (each row's metrics are held in memory)
LABEL_TOL = 1e-9          # relative: a row's label against the value its run started from (round-off)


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


# ------------------------------------------------------------------------------------------------
# what is varied
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Vary:
    """One varied key: kind "param" | "option" | "p0" | "pd0", name (parameter, option or paper
    coordinate), index (of the coordinate, for p0/pd0), range and count (None with samples)."""
    key: str
    kind: str
    name: str
    index: int | None
    start: float
    stop: float
    num: int | None

    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.num)

    @property
    def canonical(self) -> str:
        """The quantity varied, whatever the spelling: param.NAME, option.NAME, p0.NAME or pd0.NAME."""
        return f"{self.kind}.{self.name}"


def _number(text, what, item):
    try:
        x = float(text)
    except ValueError:
        raise ZooError(f"--vary {item!r}: {what} {text!r} is not a number; expected KEY=START:STOP:NUM, "
                       f"e.g. --vary m3=0.03:0.05:5") from None
    if not math.isfinite(x):
        raise ZooError(f"--vary {item!r}: {what} must be finite")
    return x


def parse_vary(item: str, spec, scenario: str, samples: int | None = None) -> Vary:
    """KEY=START:STOP:NUM (NUM optional with samples) for a mechanism spec and scenario name."""
    key, sep, rng = str(item).partition("=")
    key = key.strip()
    parts = rng.split(":")
    if not sep or not key or len(parts) not in (2, 3) or any(not p.strip() for p in parts):
        raise ZooError(f"--vary {item!r}: expected KEY=START:STOP:NUM, e.g. --vary m3=0.03:0.05:5")
    start, stop = _number(parts[0], "START", item), _number(parts[1], "STOP", item)
    num = None
    if len(parts) == 3:
        try:
            num = int(parts[2])
        except ValueError:
            raise ZooError(f"--vary {item!r}: NUM {parts[2]!r} is not a whole number; it counts the values "
                           f"from START to STOP (>= 1)") from None
        if num <= 0:
            raise ZooError(f"--vary {item!r}: NUM = {num} is not allowed; it must be >= 1")
    elif samples is None:
        raise ZooError(f"--vary {item!r}: NUM is missing (KEY=START:STOP:NUM); only random sampling "
                       f"(--samples N) takes KEY=START:STOP")
    if start == stop and (num is None or num > 1):
        raise ZooError(f"--vary {item!r}: the range {start:g}:{stop:g} is empty; give START != STOP, or NUM = 1 "
                       f"for a single value")
    kind, name, index = resolve_key(spec, scenario, key)
    return Vary(key=key, kind=kind, name=name, index=index, start=start, stop=stop, num=num)


def check_distinct(spec, scenario: str, varies: list[Vary], options: dict | None = None) -> None:
    """Refuse two --vary keys for one quantity: two spellings (cv, param.cv), or a scenario option and
    the initial state or parameter it sets (tilt and p0.theta1): one would overwrite the other's
    values while the rows carried both labels."""
    seen: dict[str, str] = {}
    for v in varies:
        for quantity in (v.canonical, *_option_targets(spec, scenario, v, varies, options)):
            if quantity in seen:
                raise ZooError(f"--vary {seen[quantity]} and --vary {v.key} both set {quantity}; vary it once")
            seen[quantity] = v.key


def _option_targets(spec, scenario, v: Vary, varies, options) -> list[str]:
    """The initial states and parameters a varied scenario option sets (found by building the scenario
    at two of its values), when another key varies such a quantity; else []."""
    if v.kind != "option" or not any(w.kind in ("p0", "pd0", "param") for w in varies):
        return []
    from .mechanism import load
    mech = load(spec)
    values = (v.start, v.stop) if v.start != v.stop else (v.start, v.start + 1.0)
    try:
        a, b = (spec.scenario(scenario, mech, **{**(options or {}), v.name: x}) for x in values)
    except ZooError:
        return []   # the values themselves are refused later, with their own message
    coords = list(spec.coordinates.names)
    out = []
    for kind, x, y in (("p0", a.p0, b.p0), ("pd0", a.pd0, b.pd0)):
        diff = np.asarray(x, dtype=float) != np.asarray(y, dtype=float)
        out += [f"{kind}.{coords[j]}" for j in np.flatnonzero(diff)]
    out += [f"param.{k}" for k in set(a.params) | set(b.params) if a.params.get(k) != b.params.get(k)]
    return out


def scenario_options(spec, scenario: str) -> list[str]:
    import inspect
    if scenario not in spec.scenarios:
        from .errors import unknown
        raise unknown(f"scenario of {spec.name}", scenario, spec.scenarios)
    return [p for p in inspect.signature(spec.scenarios[scenario]).parameters if p != "mech"]


def resolve_key(spec, scenario: str, key: str):
    """(kind, name, index) of a --vary key, or an UnknownNameError listing what may be varied."""
    params = [p.name for p in spec.parameters]
    options = scenario_options(spec, scenario)
    coords = list(spec.coordinates.names)
    prefix, dot, rest = key.partition(".")
    if dot and prefix in ("p0", "pd0") and rest in coords:
        return prefix, rest, coords.index(rest)
    if dot and prefix == "param" and rest in params:
        return "param", rest, None
    if dot and prefix == "option" and rest in options:
        return "option", rest, None
    if not dot and key in params:
        return "param", key, None
    if not dot and key in options:
        return "option", key, None
    allowed = params + options + [f"p0.{c}" for c in coords] + [f"pd0.{c}" for c in coords]
    raise UnknownNameError(f"unknown --vary key {key!r} for {spec.name}/{scenario}; allowed: parameters "
                           f"{', '.join(params)}; scenario options {', '.join(options) or '(none)'}; initial "
                           f"states {', '.join(allowed[len(params) + len(options):])}")


def points(varies: list[Vary], samples: int | None = None, seed: int = 0) -> list[dict]:
    """The grid (Cartesian product) of the keys' values, or ``samples`` uniform random points in
    their box (reproducible with ``seed``). Each point maps key -> value."""
    if samples is not None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or not 1 <= samples <= MAX_RUNS:
            raise ZooError(f"--samples {samples!r} is not allowed; use a whole number from 1 to {MAX_RUNS:,}")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ZooError(f"--seed {seed!r} is not allowed; use a whole number >= 0")
        rng = np.random.default_rng(seed)
        cols = [rng.uniform(min(v.start, v.stop), max(v.start, v.stop), samples) if v.start != v.stop
                else np.full(samples, v.start) for v in varies]
        return [{v.key: float(c[i]) for v, c in zip(varies, cols)} for i in range(samples)]
    total = math.prod(v.num for v in varies)
    if total > MAX_RUNS:
        raise ZooError(f"the grid has {total:,} runs, more than {MAX_RUNS:,}; use fewer values or --samples")
    return [{v.key: float(x) for v, x in zip(varies, combo)}
            for combo in itertools.product(*(v.values() for v in varies))]


# ------------------------------------------------------------------------------------------------
# one chunk of runs: the batch engine
# ------------------------------------------------------------------------------------------------
def _metric_function(name: str):
    """'module:function' or 'path/to/file.py:function' -> callable(trajectory) -> float | dict."""
    target, sep, fn_name = name.rpartition(":")
    if not sep or not target or not fn_name:
        raise UnknownNameError(f"unknown metric {name!r}; allowed: {', '.join(BUILTIN_METRICS)}, or "
                               f"MODULE:FUNCTION / FILE.py:FUNCTION of a function of a Trajectory")
    try:
        if target.endswith(".py"):
            spec = importlib.util.spec_from_file_location(Path(target).stem, target)
            if spec is None or not Path(target).is_file():
                raise ImportError(f"no file {target}")
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
        else:
            module = importlib.import_module(target)
        fn = getattr(module, fn_name)
    except (ImportError, AttributeError, SyntaxError) as exc:
        raise ZooError(f"metric {name!r}: cannot load {fn_name} from {target}: {exc}") from None
    if not callable(fn):
        raise ZooError(f"metric {name!r}: {fn_name} is not a function")
    return fn


def check_metrics(metrics) -> list[str]:
    metrics = list(metrics) if metrics else ["final", "max_abs"]
    for m in metrics:
        if m not in BUILTIN_METRICS:
            _metric_function(m)
    return metrics


def scenario_setup(mech, sc):
    """(mechanism, plant, q0, v0) of a scenario, as ``run_scenario`` builds them."""
    from .run import scenario_setup as setup
    return setup(mech, sc)


def _build_rows(job):
    """(plants, Q0, V0, inputs, mechs) of a chunk's points."""
    from .mechanism import load
    name, scenario, fixed = job["name"], job["scenario"], job.get("overrides", {})
    varies = [Vary(**v) for v in job["varies"]]
    cache = {}
    plants, Q0, V0, inputs, mechs, scs = [], [], [], [], [], []
    for point in job["points"]:
        params = dict(fixed)
        options = dict(job.get("options", {}))
        for v in varies:
            if v.kind == "param":
                params[v.name] = point[v.key]
            elif v.kind == "option":
                options[v.name] = point[v.key]
        key = tuple(sorted(params.items()))
        if key not in cache:
            cache[key] = load(name, variant=job.get("variant", "consistent"), **params)
        sc = cache[key].spec.scenario(scenario, cache[key], **options)
        p0 = np.array(sc.p0, dtype=float)
        pd0 = np.array(sc.pd0, dtype=float)
        for v in varies:
            if v.kind == "p0":
                p0[v.index] = point[v.key]
            elif v.kind == "pd0":
                pd0[v.index] = point[v.key]
        sc.p0, sc.pd0 = p0, pd0
        mech, plant, q0, v0 = scenario_setup(cache[key], sc)
        if plant.constraints and any(v.kind in ("p0", "pd0") for v in varies):
            v0 = plant.project_velocity(q0, v0)   # a varied start must satisfy A(q) v = 0
        plants.append(plant)
        Q0.append(q0)
        V0.append(v0)
        inputs.append(sc.inputs)
        mechs.append(mech)
        scs.append(sc)
    return plants, np.array(Q0), np.array(V0), inputs, mechs, scs


def run_chunk(job: dict, progress=None) -> list[dict]:
    """Run one chunk of a sweep with the batch engine; one dict of metrics per point, in order.
    ``job`` is plain data (picklable): name, scenario, varies, points, metrics, t_final, dt,
    integrator, threads, record_every, settle_tol, overrides, options, variant."""
    from .batch import simulate_batch
    from .control.metrics import settle_time
    from .run import trajectory_from_result
    plants, Q0, V0, inputs, mechs, scs = _build_rows(job)
    metrics = job["metrics"]
    custom = [m for m in metrics if m not in BUILTIN_METRICS]
    need_energy = "energy_balance" in metrics or bool(custom)
    sc0 = scs[0]
    t_final = sc0.t_final if job.get("t_final") is None else job["t_final"]
    dt = sc0.dt if job.get("dt") is None else job["dt"]
    res = simulate_batch(plants, Q0, V0, t_final, inputs=inputs, dt=dt, integrator=job.get("integrator", "rk4"),
                         threads=job.get("threads", 1), record_every=job.get("record_every", 1), energy=need_energy,
                         progress=progress)
    out = []
    for i, mech in enumerate(mechs):
        row = {}
        names = list(mech.coordinates.names)
        P, PD = mech.coordinates.from_trajectory(mech.model, res.q[:, i], res.v[:, i], res.t)
        if "final" in metrics:
            pf, pdf = mech.coordinates.from_model(mech.model, res.q_final[i], res.v_final[i])
            # the unwrapped angle of the last sample (continuous joints may turn several times)
            pf = P[-1] if abs(res.t[-1] - t_final) < 1e-9 else pf
            row.update({f"final_{n}": float(x) for n, x in zip(names, pf)})
            row.update({f"final_d{n}": float(x) for n, x in zip(names, pdf)})
        if "max_abs" in metrics:
            row.update({f"max_abs_{n}": float(x) for n, x in zip(names, np.abs(P).max(axis=0))})
        if "settle_time" in metrics:
            err = np.abs(P - P[-1]).max(axis=1)
            st = settle_time(res.t, err, job.get("settle_tol", 0.01))
            row["settle_time"] = float("nan") if st is None else st
        if need_energy:
            E = res.energy[:, i]
            W = res.work[:, i].sum(axis=1)
            if "energy_balance" in metrics:
                row["energy_balance_error"] = float(np.abs(E - E[0] - W).max())
        if custom:
            traj = trajectory_from_result(mech, res.trajectory(i), scs[i].name, job.get("integrator", "rk4"), dt)
            for m in custom:
                row.update(_custom_metric(m, traj, job["points"][i]))
        out.append(row)
    check_labels([Vary(**v) for v in job["varies"]], job["points"], mechs, res, t_final)
    return out


def _custom_metric(m: str, traj, point: dict) -> dict:
    """The columns of custom metric ``m`` on one run; whatever it raises becomes one ZooError line."""
    label = m.rpartition(":")[2]
    try:
        value = _metric_function(m)(traj)
        if isinstance(value, dict):
            return {f"{label}.{k}": float(x) for k, x in value.items()}
        return {label: float(value)}
    except ZooError:
        raise
    except Exception as exc:  # noqa: BLE001 - the user's code: any failure is reported, not a traceback
        shown = ", ".join(f"{k}={v:g}" for k, v in point.items())
        raise ZooError(f"metric {m!r} failed on the run {shown}: {type(exc).__name__}: {exc}; a metric "
                       f"must return a number or a dict of numbers from a Trajectory") from None


def _same(label: float, ran: float, angle: bool = False) -> bool:
    d = label - ran
    if angle:   # a paper angle may come back wrapped by whole turns
        d -= 2 * math.pi * round(d / (2 * math.pi))
    return abs(d) <= LABEL_TOL * max(1.0, abs(label))


def check_labels(varies, pts, mechs, res, t_final) -> None:
    """Every row's labels are the values its run used, read back from the run: the mechanism's
    parameters and the first recorded state (a scenario that overrode a varied parameter, or a velocity
    projected onto the constraints, would otherwise be labelled with a value that did not run)."""
    for i, (mech, point) in enumerate(zip(mechs, pts)):
        P, PD = mech.coordinates.from_trajectory(mech.model, res.q[:1, i], res.v[:1, i], res.t[:1])
        for v in varies:
            if v.kind == "param":
                ran, ok = mech.params[v.name], _same(point[v.key], mech.params[v.name])
            elif v.kind in ("p0", "pd0"):
                ran = float((P if v.kind == "p0" else PD)[0, v.index])
                ok = _same(point[v.key], ran, angle=v.kind == "p0")
            else:
                continue    # an option is an argument of the scenario: parse-time probing covers it
            if not ok:
                raise ZooError(f"--vary {v.key}: run {i} is labelled {v.key}={point[v.key]:g} but ran with "
                               f"{ran:g} (the scenario or the constraints set it); vary another quantity")


# ------------------------------------------------------------------------------------------------
# the sweep
# ------------------------------------------------------------------------------------------------
@dataclass
class SweepResult:
    """One row per run: the run index, every varied value and every metric."""
    name: str
    scenario: str
    keys: list
    rows: list
    grid: bool
    info: dict = field(default_factory=dict)

    @property
    def columns(self) -> list[str]:
        cols = ["run", *self.keys]
        for r in self.rows:
            cols += [k for k in r if k not in cols]
        return cols

    def column(self, name) -> np.ndarray:
        return np.array([r.get(name, np.nan) for r in self.rows], dtype=float)

    def to_csv(self, path) -> Path:
        from .cli.common import writable_output
        path = writable_output(path, "results table")
        cols = self.columns
        from .atomic import atomic_output
        with atomic_output(path, "w", encoding="utf-8") as fh:  # whole or not at all
            w = csv.writer(fh)
            w.writerow(cols)
            for r in self.rows:
                w.writerow([repr(float(r[c])) if isinstance(r.get(c), float) else r.get(c, "") for c in cols])
        return path

    def to_parquet(self, path) -> Path:
        try:
            import pyarrow
            import pyarrow.parquet as pq
        except ImportError:
            raise ZooError("writing Parquet needs pyarrow (pip install pyarrow); write .csv instead") from None
        cols = self.columns
        table = pyarrow.table({c: [r.get(c) for r in self.rows] for c in cols})
        pq.write_table(table, str(path))
        return Path(path)

    def label(self, column: str) -> str:
        """An axis label: the column with its unit, ``cv [N m s/rad]``, ``final_q3 [rad]``; the
        bare name when the unit is not known (a scenario option, a custom metric)."""
        unit = column_unit(self.name, column)
        return f"{column} [{unit}]" if unit else column

    def plot(self, path, metric: str | None = None):
        """A heat map of ``metric`` over two varied keys (a scatter for random samples), a line over
        one; None for more keys. metric: a column name (default: the first metric)."""
        from .cli.common import plot_output
        cols = [c for c in self.columns if c not in ("run", *self.keys)]
        metric = metric or (cols[0] if cols else None)
        if metric is None or len(self.keys) > 2:
            return None
        if metric not in cols:
            raise UnknownNameError(f"unknown plot metric {metric!r}; allowed: {', '.join(cols)}")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        path = plot_output(path, "plot")
        z = self.column(metric)
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
        if len(self.keys) == 1:
            x = self.column(self.keys[0])
            order = np.argsort(x)
            ax.plot(x[order], z[order], "o-" if len(x) < 50 else "-")
            ax.set_xlabel(self.label(self.keys[0]))
            ax.set_ylabel(self.label(metric))
        else:
            x, y = self.column(self.keys[0]), self.column(self.keys[1])
            if self.grid:
                xs, ys = np.unique(x), np.unique(y)
                Z = np.full((len(ys), len(xs)), np.nan)
                Z[np.searchsorted(ys, y), np.searchsorted(xs, x)] = z
                mesh = ax.pcolormesh(xs, ys, Z, shading="nearest")
            else:
                mesh = ax.scatter(x, y, c=z, s=25)
            fig.colorbar(mesh, ax=ax, label=self.label(metric))
            ax.set_xlabel(self.label(self.keys[0]))
            ax.set_ylabel(self.label(self.keys[1]))
        ax.set_title(f"{self.name} / {self.scenario}")
        from .atomic import atomic_output
        try:
            with atomic_output(path) as f:  # whole or not at all
                fig.savefig(f, format=Path(path).suffix[1:] or "png", dpi=110)
        finally:
            plt.close(fig)
        return path


def column_unit(name: str, column: str) -> str:
    """The SI unit of a sweep column of mechanism ``name`` ("" if not known): a parameter's own, a
    paper coordinate's for p0.X, final_X, max_abs_X, per second for pd0.X and final_dX; s for
    settle_time, J for energy_balance_error."""
    from .mechanisms import get
    fixed = {"settle_time": "s", "energy_balance_error": "J", "run": ""}
    if column in fixed:
        return fixed[column]
    try:
        spec = get(name)
    except ZooError:
        return ""
    params = {p.name: p.unit for p in spec.parameters}
    if column in params:
        return params[column]
    coords = dict(zip(spec.coordinates.names, getattr(spec.coordinates, "units", ())))
    for prefix, rate in (("p0.", False), ("pd0.", True), ("final_d", True), ("final_", False), ("max_abs_", False)):
        if column.startswith(prefix) and column[len(prefix):] in coords:
            unit = coords[column[len(prefix):]]
            return f"{unit}/s" if rate else unit
    return ""


def check_run_options(t_final, dt, settle_tol) -> None:
    """What simulate refuses, refused up front (None: the scenario's): t_final, dt > 0; settle_tol > 0."""
    from .simulate import _positive_seconds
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
    from .batch import check_threads
    from .mechanism import load
    from .mechanisms import get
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
    keys = [v.key for v in varies]
    check_distinct(spec, scenario, varies, options)
    metrics = check_metrics(metrics)
    check_run_options(t_final, dt, settle_tol)
    pts = points(varies, samples, seed)
    # every parameter set is checked before any run (one bad value fails the sweep up front)
    fixed = dict(overrides or {})
    for p in pts:
        spec.resolve({**fixed, **{v.name: p[v.key] for v in varies if v.kind == "param"}})
    load(name, variant=variant, **fixed)   # the fixed overrides and variant themselves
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
    from tqdm import tqdm
    bar = tqdm(total=n, desc=f"sweep {name}/{scenario} ({backend})", unit="run", disable=not progress)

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
        elif backend == "processes":
            results = run_many(run_chunk, chunks, workers=threads, progress=done)
        else:
            results = _run_dask(chunks, scheduler, threads, done)
    finally:
        bar.close()
    rows = [{"run": i, **p, **r} for i, (p, r) in enumerate(zip(pts, itertools.chain.from_iterable(results)))]
    return SweepResult(name=name, scenario=scenario, keys=keys, rows=rows, grid=samples is None,
                       info={"backend": backend, "threads": threads, "chunks": len(chunks), "runs": n})


def _kernel_first(chunk) -> None:
    """Build the compiled kernel here, before the workers start (and before the progress bar), when
    the sweep's plant can use it: workers then load it from the cache instead of each waiting on the
    build's lock, and the caller's timing (``kernel.stopwatch``) leaves the build out."""
    from . import kernel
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
