"""Batch engine: B trajectories of one mechanism integrated in lockstep.

    res = simulate_batch(plants, Q0, V0, t_final, inputs=..., dt=1e-3, integrator="rk4", threads=2)

**Compiled path.** With the compiled kernel available (``lagrangian_zoo.kernel``), fixed-step RK4 on
plants the kernel describes (ABA + joint friction, the force elements, rolling constraints and
prescribed motion of ``kernel.elements``; ``kernel.eligible`` names what it lacks) with held inputs
runs entirely in C++ (``info["paths"]`` says which path ran, and why not the kernel): inputs are
evaluated once per held segment for the whole batch, as below, then each dynamics group advances
its rows in OpenMP threads with no per-step synchronisation (``batch.kernel``). Everything below is
the Python path, used for all other cases.

Each stage of the integrator is one batched evaluation of the right-hand side of all B
trajectories (rows). What runs where:

- **Forward dynamics**: ``pin.abaInParallel(threads, pool, Q.T, V.T, TAU.T, A.T)``: Pinocchio's
  OpenMP loop over the rows, no Python per row (a group of fewer than 32 rows per thread uses
  fewer threads: each call synchronises the thread team, which costs more than it saves there).
  A ``pin.ModelPool`` holds one model per thread, so trajectories are grouped by *dynamic
  signature* (inertias, joint placements, gravity, armature, joint kinds): one pool and one call
  per distinct group. Plants that differ only in
  damping, Coulomb friction, v_eps, input map or force elements share a group.
- **Friction** (the Plant's viscous + regularised Coulomb law, ``dynamics.friction_law``): numpy
  over (B, nv) with per-row coefficients.
- **Configuration update on the manifold**: ``batch.manifold.ManifoldIntegrator``, numpy per joint
  kind (continuous joints, planar, quaternions of spherical and free-flyer joints).
- **Force elements**: vectorised for ``JointSpring`` and ``JointTorquePulse`` (and any element class
  with a ``batch_forces`` staticmethod, see ``_BATCH_ELEMENTS``); other elements (frame springs,
  external forces: they need per-row kinematics) run per row through ``Plant._elements``, the
  single-trajectory code (documented fallback).
- **Velocity constraints**, prescribed coordinates and plants that are not a plain ``Plant``:
  per row through ``Plant.evaluate`` (documented fallback: correct, Python per trajectory;
  ``vectorisable``). Plants that need an event-driven integrator (exact stick-slip Coulomb
  friction) run ``simulate`` row by row (``single_path_reason``).
- **Chart Jacobian** (free-flyer, planar, spherical joints: d(delta)/dt = Jint(delta)^-1 v, see
  ``simulate``): per row through ``pin.dIntegrate`` (fallback); identity for 1-dof joints.
- **Inputs**: an object of the ``lagrangian_zoo.inputs`` protocol with ``batched = True`` is called
  once per evaluation as ``U = inputs(t, Q, V)`` -> (B, nu) (a controller acting on the whole
  batch as arrays: ``BatchContinuous``, ``BatchZeroOrderHold``); open-loop schedules (``Constant``,
  ``PiecewiseConstant``) are evaluated once and broadcast; a list of B single-trajectory inputs
  runs each row's object (``PerTrajectory``).

Integrators (the same time grid, breakpoints, input holds and work integrals as ``simulate``):
- ``rk4``: the RK-Munthe-Kaas step of ``integrators.rk4``, the one ``simulate`` takes (a single
  trajectory is a batch of one there); equals it to round-off.
- ``adaptive``: the DOP853 driver of ``integrators.dop853`` (scipy's Dormand-Prince 8(5,3)) with a
  **batched error norm**: one step size for the whole batch, accepted when the largest of the rows'
  scipy error norms is < 1 (so every row meets rtol/atol, at the cost of the hardest row's steps);
  dense output (7th-order interpolant) for the recording grid. The chart is restarted when any row's
  |delta_i| reaches 1 rad, as in ``simulate``; for B = 1 it takes scipy's steps.

Modules: ``inputs`` (inputs on the whole batch), ``rhs`` (the batched right-hand side
and its groups), ``batch.kernel`` (the compiled path), ``manifold`` (batched pin.integrate),
``result`` (the result and its recorder); this module checks the arguments and runs the loops.

Memory: outputs are recorded every ``record_every`` grid samples (and at t_final), so
B x samples is what is held; ``record_every=None`` keeps only the final state. Measured on
rotary_pendulum, B = 10,000 trajectories x 2,000 RK4 steps (peak RSS of the whole process, 172 MB
of it Python, Pinocchio, numpy and the initial states): final state only 189 MB; every 100th
sample (21 samples) 215 MB; recording every sample would hold 10,000 x 2,001 x 14 floats = 2.2 GB.
"""
from __future__ import annotations

import copy

import numpy as np

from .inputs import BatchContinuous, BatchZeroOrderHold, PerTrajectory, as_batch_inputs  # noqa: F401
from .kernel import kernel_groups, rk4_kernel
from .result import BatchResult, Recorder
from .rhs import BatchRHS, available_cores, check_threads, vectorisable  # noqa: F401 - re-exported
from ..errors import StateError, ZooError
from ..integrators.checks import check_args, check_constraints, check_integrator, check_rk4_stiffness
from ..integrators.dop853 import initial_step, leave_chart_event, solve_segment
from ..integrators.rk4 import chart_state, manifold_step
from ..integrators.timegrid import TIME_EPS, samples_in, segment_bounds, segment_index, time_grid


def single_path_reason(plant) -> str | None:
    """Why a plant needs ``simulate`` itself (not a batched integrator), or None: exact stick-slip
    Coulomb friction is integrated with events per trajectory."""
    if getattr(plant, "exact_coulomb", False):
        return "exact stick-slip Coulomb friction (event-driven, one trajectory at a time)"
    return None


def _as_rows(x, B, n, what):
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 1:
        arr = np.broadcast_to(arr, (B, arr.size))
    if arr.ndim != 2 or arr.shape[1] != n:
        raise StateError(f"{what} has shape {np.shape(x)}; expected ({n},) or (B, {n})")
    if arr.shape[0] != B:
        raise StateError(f"{what} has {arr.shape[0]} rows for a batch of {B} trajectories")
    if not np.all(np.isfinite(arr)):
        raise StateError(f"{what} has non-finite entries")
    return np.array(arr)


def batch_size(plants, q0, v0, inputs) -> int:
    sizes = set()
    if isinstance(plants, (list, tuple)):
        sizes.add(len(plants))
    for x in (q0, v0):
        if np.ndim(x) == 2:
            sizes.add(np.shape(x)[0])
    if isinstance(inputs, (list, tuple)):
        sizes.add(len(inputs))
    if len(sizes) > 1:
        raise StateError(f"batch sizes disagree: plants, q0, v0 and inputs give {sorted(sizes)} trajectories")
    return sizes.pop() if sizes else 1


def simulate_batch(plants, q0, v0, t_final, inputs=None, dt=1e-3, integrator="rk4", threads=1,
                   record_every: int | None = 1, energy: bool = True, rtol=1e-10, atol=1e-12, max_step=np.inf,
                   check_stiffness=True, progress=None) -> BatchResult:
    """Integrate B trajectories over [0, t_final] in lockstep.

    plants: one Plant (shared) or a sequence of B Plants of the same mechanism (parameters may
    differ: one ModelPool per distinct dynamics). q0 (B, nq) or (nq,), v0 (B, nv) or (nv,).
    inputs: see ``as_batch_inputs``. dt: RK4 step and recording interval [s]; integrator "rk4" or
    "adaptive" (rtol, atol, max_step as in ``simulate``). threads: OpenMP threads for ABA.
    record_every: keep every k-th sample of the dt grid (and the last); None keeps only the final
    state. energy: compute E at the recorded samples (per row, Plant.energy). progress: callable
    progress(fraction) called as the integration advances.
    """
    threads = check_threads(threads)
    check_integrator(integrator)
    if record_every is not None and (isinstance(record_every, bool) or not isinstance(record_every, (int, np.integer))
                                     or record_every < 1):
        raise ZooError(f"record_every = {record_every!r} is not allowed; use a whole number >= 1 or None")
    B = batch_size(plants, q0, v0, inputs)
    plants = list(plants) if isinstance(plants, (list, tuple)) else [plants] * B
    t_final, dt = check_args(plants[0], t_final, dt, integrator)
    Q0, V0 = _initial_rows(plants, q0, v0)
    reasons = {r for r in map(single_path_reason, plants) if r}
    if reasons:
        return _per_row_simulate(plants, Q0, V0, t_final, inputs, dt, integrator, rtol, atol, max_step,
                                 check_stiffness, record_every, energy, progress, "; ".join(sorted(reasons)))
    if integrator == "rk4" and check_stiffness:
        _check_rows_stiffness(plants, Q0, dt)
    rhs = BatchRHS(plants, threads)
    u_obj = as_batch_inputs(inputs, B, plants[0].nu)
    if hasattr(u_obj, "reset"):
        u_obj.reset()
    input_breaks = list(u_obj.breakpoints(0.0, t_final))
    elem_breaks = {b for p in {id(p): p for p in plants}.values() for b in p.breakpoints(0.0, t_final)}
    step_breaks = sorted(set(input_breaks) | elem_breaks)
    with np.errstate(over="ignore", invalid="ignore"):
        return _integrate(rhs, plants, Q0, V0, t_final, u_obj, dt, integrator, (rtol, atol, max_step),
                          input_breaks, step_breaks, record_every, energy, progress)


def _initial_rows(plants, q0, v0):
    """(Q0 (B, nq), V0 (B, nv)), each row checked against its plant (state, velocity constraints)."""
    B, p0 = len(plants), plants[0]
    Q0 = _as_rows(q0, B, p0.nq, "q0")
    V0 = _as_rows(v0, B, p0.nv, "v0")
    for i in range(B):
        plants[i].check_state(Q0[i], V0[i])
        check_constraints(plants[i], Q0[i], V0[i])
    return Q0, V0


def _check_rows_stiffness(plants, Q0, dt):
    """``check_rk4_stiffness`` for each distinct (plant, q0) with friction."""
    seen = set()
    for i, p in enumerate(plants):
        if p.friction and (np.any(p._damping) or p._coulomb is not None):
            key = (id(p), Q0[i].tobytes())
            if key not in seen:
                seen.add(key)
                check_rk4_stiffness(p, Q0[i], dt)


def _per_row_simulate(plants, Q0, V0, t_final, inputs, dt, integrator, rtol, atol, max_step, check_stiffness,
                      record_every, energy, progress, reason):
    """The documented fallback for plants the batch integrators cannot take: ``simulate`` row by
    row, packed as a BatchResult (the same samples, decimated as asked)."""
    from ..simulate import simulate
    B = len(plants)
    if isinstance(inputs, (list, tuple)):
        items = list(inputs)
    elif getattr(inputs, "batched", False):
        raise ZooError(f"a batched input cannot drive these plants ({reason}); give one input object per "
                       f"trajectory")
    else:
        items = [copy.deepcopy(inputs) for _ in range(B)]
    runs = []
    for i in range(B):
        runs.append(simulate(plants[i], Q0[i], V0[i], t_final, inputs=items[i], dt=dt, integrator=integrator,
                             rtol=rtol, atol=atol, max_step=max_step, check_stiffness=check_stiffness))
        if progress is not None:
            progress((i + 1) / B)
    n = len(runs[0]["t"])
    keep = np.array([n - 1]) if record_every is None else np.unique(np.append(np.arange(0, n, record_every), n - 1))
    stack = lambda key: np.stack([r[key][keep] for r in runs], axis=1)  # noqa: E731
    work = np.stack([stack("work_input"), stack("work_friction"), stack("work_external")], axis=2)
    return BatchResult(t=runs[0]["t"][keep], q=stack("q"), v=stack("v"), u=stack("u"), work=work,
                       energy=stack("energy") if energy else None, tau=stack("tau"),
                       q_final=np.array([r["q"][-1] for r in runs]), v_final=np.array([r["v"][-1] for r in runs]),
                       info={"paths": f"per-row simulate ({reason})", "threads": 1, "integrator": integrator})


class _Loop:
    """The state, inputs and recorder of one batch run, shared by its integration loops."""

    def __init__(self, rhs, Q0, V0, u_obj, rec, progress):
        self.rhs, self.u_obj, self.rec, self.progress = rhs, u_obj, rec, progress
        self.state = {"Q": Q0.copy(), "V": V0.copy(), "W": np.zeros((rhs.B, 3)), "U": None}
        self.calls, self.reached = 0, 0.0       # right-hand side evaluations; furthest time [s] (progress)

    def u_of(self, t, Q, V):
        """The batch's inputs (B, nu) at (t, Q, V), checked: a non-finite row is bad input, or divergence."""
        B, nu = self.rhs.B, self.rhs.nu
        U = np.asarray(self.u_obj(t, Q, V), dtype=float)
        if U.shape != (B, nu):
            raise StateError(f"batch inputs returned shape {U.shape}; expected ({B}, {nu})")
        if not np.all(np.isfinite(U)):
            bad = int(np.argmax(~np.all(np.isfinite(U), axis=1)))
            if np.all(np.isfinite(Q[bad])) and np.all(np.isfinite(V[bad])) and np.max(np.abs(V[bad])) < 1e6:
                raise StateError(f"input of trajectory {bad} has non-finite entries at t = {t:.6g} s: "
                                 f"{U[bad].tolist()}")
            raise ZooError(f"simulation of trajectory {bad} diverged at t = {t:.6g} s; reduce dt or check "
                           f"its initial state")
        return U

    def current_u(self, t, Q, V):
        return self.state["U"] if self.u_obj.hold else self.u_of(t, Q, V)

    def hold(self, t):
        self.state["U"] = self.u_of(t, self.state["Q"], self.state["V"])

    def tick(self, t, every=256):
        """Report progress (the furthest time reached) every ``every`` right-hand side evaluations."""
        self.calls += 1
        if self.progress is not None and self.calls % every == 0:
            self.reached = max(self.reached, t)
            self.progress(self.reached / self.rec.times[-1])

    def push(self, t, Q, V, W):
        if self.rec.wants(t):
            self.rec.push(Q, V, self.current_u(t, Q, V), W)


def _diverged(t, Y):
    bad = int(np.argmax(~np.all(np.isfinite(Y), axis=1)))
    raise ZooError(f"simulation of trajectory {bad} diverged at t = {t:.6g} s (non-finite state); reduce dt")


def _rk4_python(loop, steps, segment, on_grid):
    """Fixed-step RK4 of the whole batch in Python: one batched right-hand side per stage."""
    rhs, state = loop.rhs, loop.state
    rate = lambda tt, Y, Qa: rhs(tt, Y, Qa, loop.current_u)  # noqa: E731
    current_seg, last = -1, len(steps) - 1
    for k in range(len(steps)):
        t = steps[k]
        if loop.u_obj.hold and segment[k] != current_seg:
            loop.hold(t)
            current_seg = segment[k]
        if on_grid[k] or k == last:
            loop.push(t, state["Q"], state["V"], state["W"])
        if k == last:
            break
        Q1, V1, W1, Y1 = manifold_step(rate, rhs.integrate, t, steps[k + 1] - t, state["Q"], state["V"], state["W"])
        state["Q"], state["V"], state["W"] = Q1, np.ascontiguousarray(V1), W1
        if not np.all(np.isfinite(Y1)):
            _diverged(t, Y1)
        if loop.progress is not None and k % 256 == 0:
            loop.progress(k / last)


def _adaptive(loop, t_final, step_breaks, input_breaks, tolerances):
    """DOP853 of the whole batch (batched error norm), segment by segment between breakpoints."""
    bounds, bound_segment = segment_bounds(t_final, step_breaks, input_breaks)
    current_seg = -1
    for s in range(len(bounds) - 1):
        ta, tb = bounds[s], bounds[s + 1]
        if loop.u_obj.hold and bound_segment[s] != current_seg:
            loop.hold(ta)
            current_seg = bound_segment[s]
        samples = samples_in(loop.rec.times, ta, tb, s == len(bounds) - 2)
        t = ta
        while t < tb - TIME_EPS:
            t = _adaptive_chart(loop, t, tb, samples, *tolerances)
        if loop.progress is not None:
            loop.progress(tb / t_final)


def _adaptive_chart(loop, t, tb, samples, rtol, atol, max_step):
    """One DOP853 solve in the chart at the current Q, from t until tb or a row leaves the chart;
    records the samples it passes and returns the time reached."""
    rhs, state = loop.rhs, loop.state
    B, nv = rhs.B, rhs.nv
    Qa = state["Q"]
    y0 = chart_state(state["V"], state["W"])
    bad = {}

    def rate(tt, Y):
        K = rhs(tt, Y, Qa, loop.current_u)
        if not np.all(np.isfinite(K)):
            bad.setdefault("t", tt)
        loop.tick(tt)
        return K

    mine = np.clip(samples[(samples >= t - TIME_EPS) & (samples <= tb + TIME_EPS)], t, tb)
    first = initial_step(rate, t, y0, tb, max_step, rtol, atol) if B > 1 else None
    sol = solve_segment(lambda tt, yy: rate(tt, yy.reshape(B, -1)).ravel(), t, tb, y0.ravel(), rtol, atol, max_step,
                        rows=B, events=[leave_chart_event(nv, B)] if rhs.chart_jac else None, dense=False,
                        t_eval=np.unique(np.append(mine, tb)), first_step=first)
    if sol.status < 0:
        if "t" in bad:
            _diverged(bad["t"], np.full((1, 1), np.nan))
        raise ZooError(f"adaptive integration failed between t = {t:.6g} s and {tb:.6g} s: {sol.message}")
    for tr, yy in zip(sol.t, sol.y.T):
        if mine.size and np.min(np.abs(mine - tr)) <= TIME_EPS:
            Y = yy.reshape(B, -1)
            loop.push(tr, rhs.integrate(Qa, Y[:, :nv]), np.ascontiguousarray(Y[:, nv:2 * nv]), Y[:, 2 * nv:])
    t_end, y_end = (sol.t_events[0][-1], sol.y_events[0][-1]) if sol.status == 1 else (sol.t[-1], sol.y[:, -1])
    Y = y_end.reshape(B, -1)
    state["Q"], state["V"], state["W"] = rhs.integrate(Qa, Y[:, :nv]), np.ascontiguousarray(Y[:, nv:2 * nv]), \
        Y[:, 2 * nv:].copy()
    return t_end


def _integrate(rhs, plants, Q0, V0, t_final, u_obj, dt, integrator, tolerances, input_breaks, step_breaks,
               record_every, energy, progress):
    B, nv, nq, nu = rhs.B, rhs.nv, rhs.nq, rhs.nu
    grid, steps, on_grid = time_grid(t_final, dt, step_breaks)
    loop = _Loop(rhs, Q0, V0, u_obj, Recorder(grid, record_every, B, nq, nv, nu), progress)
    compiled, no_kernel = kernel_groups(rhs, plants, u_obj) if integrator == "rk4" else (None, None)
    if compiled is not None:
        rk4_kernel(compiled, rhs, steps, segment_index(steps, input_breaks), loop.rec, loop.state, loop.u_of,
                   progress, energy)
    elif integrator == "rk4":
        _rk4_python(loop, steps, segment_index(steps, input_breaks), on_grid)
    else:
        _adaptive(loop, t_final, step_breaks, input_breaks, tolerances)
    if progress is not None:
        progress(1.0)
    info = {"paths": ("compiled RK4 kernel, " if compiled is not None else "") + rhs.describe()
            + (f"; Python RK4 ({no_kernel})" if no_kernel else ""), "threads": rhs.threads, "integrator": integrator}
    return _result(loop, plants, energy, info)


def _result(loop, plants, energy, info):
    """The BatchResult of a finished loop: tau = B u, and the energy where the kernel did not give it."""
    rhs, rec, state = loop.rhs, loop.rec, loop.state
    tau = rec.u @ plants[0].B.T if rhs.same_B else np.einsum("bij,nbj->nbi", rhs.Bmat, rec.u)
    E = None
    if energy:
        E = rec.energy
        for j, i in zip(*np.nonzero(np.isnan(E))):     # the kernel's samples are known already
            E[j, i] = plants[i].energy(rec.q[j, i], rec.v[j, i])
    return BatchResult(t=rec.times, q=rec.q, v=rec.v, u=rec.u, work=rec.work, energy=E, tau=tau,
                       q_final=state["Q"], v_final=state["V"], info=info)
