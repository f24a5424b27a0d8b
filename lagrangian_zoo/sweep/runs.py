"""One chunk of a sweep's runs on the batch engine (``run_chunk``: plain, picklable data in, one row
of metrics per run out), the metrics (built-in or a user's function), and the check that every row's
labels are the values its run used (``check_labels``)."""
from __future__ import annotations

import importlib
import importlib.util
import math
from pathlib import Path

import numpy as np

from ..errors import UnknownNameError, ZooError
from .keys import Vary

BUILTIN_METRICS = ("final", "max_abs", "settle_time", "energy_balance")
LABEL_TOL = 1e-9          # relative: a row's label against the value its run started from (round-off)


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
    from ..run import scenario_setup as setup
    return setup(mech, sc)


def _build_rows(job):
    """(plants, Q0, V0, inputs, mechs) of a chunk's points."""
    from ..mechanism import load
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
    from ..batch import simulate_batch
    from ..control.metrics import settle_time
    from ..run import trajectory_from_result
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
