"""Batch engine: B trajectories of one mechanism integrated in lockstep.

    res = simulate_batch(plants, Q0, V0, t_final, inputs=..., dt=1e-3, integrator="rk4", threads=2)

**Compiled path.** With the compiled kernel available (``lagrangian_zoo.kernel``), fixed-step RK4 on
plants the kernel describes (ABA + joint friction, the force elements, rolling constraints and
prescribed motion of ``kernel.elements``; ``kernel.eligible`` names what it lacks) with held inputs
runs entirely in C++ (``info["paths"]`` says which path ran, and why not the kernel): inputs are
evaluated once per held segment for the whole batch, as below, then each dynamics group advances
its rows in OpenMP threads with no per-step synchronisation (``_rk4_kernel``). Everything below is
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
- **Configuration update on the manifold**: ``batch_manifold.ManifoldIntegrator``, numpy per joint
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
- ``rk4``: the same RK-Munthe-Kaas step as ``simulate``; equals it to round-off.
- ``adaptive``: Dormand-Prince 8(5,3) (DOP853, Hairer's coefficients as in scipy) with a
  **batched error norm**: one step size for the whole batch, accepted when the largest of the rows'
  scipy error norms is < 1 (so every row meets rtol/atol, at the cost of the hardest row's steps);
  dense output (7th-order interpolant) for the recording grid. 1-dof joints keep one chart per
  segment, as ``simulate``, so for B = 1 it takes scipy's steps; free-flyer, planar and spherical
  joints restart the chart every step (``simulate`` restarts it at |delta| = 1 rad).

Memory: outputs are recorded every ``record_every`` grid samples (and at t_final), so
B x samples is what is held; ``record_every=None`` keeps only the final state. Measured on
rotary_pendulum, B = 10,000 trajectories x 2,000 RK4 steps (peak RSS of the whole process, 172 MB
of it Python, Pinocchio, numpy and the initial states): final state only 189 MB; every 100th
sample (21 samples) 215 MB; recording every sample would hold 10,000 x 2,001 x 14 floats = 2.2 GB.
"""
from __future__ import annotations

import copy
import os
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .batch_manifold import ManifoldIntegrator
from .control.disturbance import JointTorquePulse
from .errors import StateError, ZooError
from .forces import JointSpring
from .inputs import Constant, PiecewiseConstant
from .joints import dynamic_signature, needs_chart_jacobian
from .plant import Plant
from .simulate import (INTEGRATORS, TIME_EPS, _check_args, _check_constraints, _check_rk4_stiffness, _time_grid,
                       as_inputs, segment_end)


MIN_ROWS_PER_THREAD = 32


def available_cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def check_threads(threads) -> int:
    """threads: a whole number >= 1 (OpenMP threads of abaInParallel)."""
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ZooError(f"threads = {threads!r} is not allowed; use a whole number >= 1 "
                       f"(this machine has {available_cores()} cores)")
    return int(threads)


# ------------------------------------------------------------------------------------------------
# inputs acting on the whole batch
# ------------------------------------------------------------------------------------------------
class BatchContinuous:
    """A continuous-time law on the whole batch: ``law(t, Q (B, nq), V (B, nv)) -> (B, nu)``,
    evaluated at every stage."""
    hold = False
    batched = True

    def __init__(self, law):
        self.law = law

    def breakpoints(self, t0, t1):
        return []

    def __call__(self, t, Q, V):
        return self.law(t, Q, V)

    def reset(self):
        if hasattr(self.law, "reset"):
            self.law.reset()


class BatchZeroOrderHold(BatchContinuous):
    """A digital controller on the whole batch, run every ``period`` s and held (its state, if any,
    advances once per sample): ``controller(t, Q, V) -> (B, nu)``."""
    hold = True

    def __init__(self, controller, period: float):
        from .inputs import ZeroOrderHold
        self._zoh = ZeroOrderHold(controller, period)   # the same sample times as a single ZOH
        super().__init__(controller)

    def breakpoints(self, t0, t1):
        return self._zoh.breakpoints(t0, t1)


class _Broadcast:
    """A state-independent schedule (Constant, PiecewiseConstant) evaluated once for all rows."""
    batched = True

    def __init__(self, single, B):
        self.single, self.B, self.hold = single, B, single.hold

    def breakpoints(self, t0, t1):
        return self.single.breakpoints(t0, t1)

    def __call__(self, t, Q, V):
        return np.broadcast_to(np.asarray(self.single(t), dtype=float), (self.B, self.single.nu))

    def reset(self):
        self.single.reset()


class PerTrajectory:
    """One single-trajectory input object per row (schedules with their own switch times,
    stateful controllers). Rows are evaluated one by one (Python per row). With ``hold``, row i
    is re-evaluated only at its own breakpoints, so a batch whose rows switch at different times
    steps at the union of the times but holds each row exactly as ``simulate`` would."""
    batched = True

    def __init__(self, items, nu):
        self.items = [as_inputs(x, nu) for x in items]
        holds = {bool(x.hold) for x in self.items}
        if len(holds) > 1:
            raise ZooError("a batch cannot mix held inputs (schedules, ZeroOrderHold) with continuous laws; "
                           "run them as separate batches")
        self.hold = holds.pop()
        self.nu = nu
        self._own = None
        self._held = None

    def breakpoints(self, t0, t1):
        self._own = [np.array(sorted(x.breakpoints(t0, t1)), dtype=float) for x in self.items]
        return sorted({float(b) for own in self._own for b in own})

    def reset(self):
        for x in self.items:
            if hasattr(x, "reset"):
                x.reset()
        self._held = None

    def _is_own_break(self, i, t):
        own = self._own[i] if self._own is not None else np.zeros(0)
        k = np.searchsorted(own, t - TIME_EPS)
        return k < own.size and abs(own[k] - t) <= TIME_EPS

    def __call__(self, t, Q, V):
        if not self.hold or self._held is None:
            out = np.array([np.asarray(x(t, q, v), dtype=float).reshape(-1) for x, q, v in zip(self.items, Q, V)])
            if self.hold:
                self._held = out
            return out
        for i, x in enumerate(self.items):
            if self._is_own_break(i, t):
                self._held[i] = np.asarray(x(t, Q[i], V[i]), dtype=float).reshape(-1)
        return self._held.copy()


def as_batch_inputs(inputs, B: int, nu: int):
    """None, a batched input object, a Constant/PiecewiseConstant (broadcast), a sequence of B
    single-trajectory inputs, a (B, nu) or (nu,) array of constants, or a single stateful input
    (ZeroOrderHold, Continuous: copied once per row, so each row keeps its own controller state)."""
    if getattr(inputs, "batched", False):
        return inputs
    if inputs is None or isinstance(inputs, (Constant, PiecewiseConstant)):
        return _Broadcast(as_inputs(inputs, nu), B)
    if isinstance(inputs, (list, tuple)):
        if len(inputs) != B:
            raise ZooError(f"inputs: a list of {len(inputs)} input objects for a batch of {B} trajectories; "
                           f"give one per trajectory")
        return PerTrajectory(inputs, nu)
    if hasattr(inputs, "breakpoints") and hasattr(inputs, "hold"):
        return PerTrajectory([copy.deepcopy(inputs) for _ in range(B)], nu)
    if callable(inputs):
        return BatchContinuous(inputs)
    try:
        arr = np.asarray(inputs, dtype=float)
    except (TypeError, ValueError):
        raise ZooError(f"inputs must be None, a batched input, a list of {B} inputs or an array of constants; "
                       f"got {inputs!r}") from None
    if arr.shape == (nu,):
        return _Broadcast(Constant(arr), B)
    if arr.shape == (B, nu):
        return PerTrajectory([Constant(row) for row in arr], nu)
    raise StateError(f"constant inputs have shape {arr.shape}; expected ({nu},) or ({B}, {nu})")


# ------------------------------------------------------------------------------------------------
# vectorised force elements: fn(elements (one per row), model, Q, V, t) -> (total, conservative)
# ------------------------------------------------------------------------------------------------
def _joint_spring_batch(elements, model, Q, V, t):
    e0 = elements[0]
    k = np.array([e.k for e in elements])
    c = np.array([e.c for e in elements])
    th0 = np.array([e.theta0 for e in elements])
    iq, iv = e0._iq, e0._iv
    if e0._angle:
        cq, sq = Q[:, iq], Q[:, iq + 1]
        c0, s0 = np.cos(th0), np.sin(th0)
        defl = np.arctan2(sq * c0 - cq * s0, cq * c0 + sq * s0)
    else:
        defl = Q[:, iq] - th0
    spring = -k * defl
    total, cons = np.zeros(V.shape), np.zeros(V.shape)
    total[:, iv] = spring - c * V[:, iv]
    cons[:, iv] = spring
    return total, cons


def _pulse_batch(elements, model, Q, V, t):
    total = np.zeros(V.shape)
    torque = np.array([e.torque if e.start <= t < e.start + e.duration else 0.0 for e in elements])
    total[:, elements[0]._iv] = torque
    return total, None


_BATCH_ELEMENTS = {JointSpring: _joint_spring_batch, JointTorquePulse: _pulse_batch}


def _batch_fn(elements):
    """The vectorised implementation for one element slot across rows, or None."""
    cls = type(elements[0])
    if any(type(e) is not cls for e in elements):
        return None
    fn = _BATCH_ELEMENTS.get(cls) or getattr(cls, "batch_forces", None)
    if fn is None:
        return None
    slot = [(getattr(e, "_iq", None), getattr(e, "_iv", None), getattr(e, "_angle", None)) for e in elements]
    return fn if len(set(slot)) == 1 else None


# ------------------------------------------------------------------------------------------------
# grouping and the batched right-hand side
# ------------------------------------------------------------------------------------------------
def vectorisable(plant) -> bool:
    """True when the batch engine computes this plant's right-hand side itself (friction, elements,
    ABA); else it calls ``plant.evaluate`` per row: velocity constraints, prescribed coordinates,
    Plant subclasses, any Coulomb model other than the regularised law."""
    return (type(plant) is Plant and not plant.constraints and getattr(plant, "prescribed", None) is None
            and getattr(plant, "coulomb", "regularised") == "regularised")


def single_path_reason(plant) -> str | None:
    """Why a plant needs ``simulate`` itself (not a batched integrator), or None: exact stick-slip
    Coulomb friction is integrated with events per trajectory."""
    if getattr(plant, "exact_coulomb", False):
        return "exact stick-slip Coulomb friction (event-driven, one trajectory at a time)"
    return None


# ------------------------------------------------------------------------------------------------
# ------------------------------------------------------------------------------------------------
@dataclass
class _Group:
    rows: np.ndarray
    plants: list
    pool: object = None
    threads: int = 1
    per_row: bool = False          # constraints or a Plant subclass: Plant.evaluate per row
    elements: str = "none"         # "none" | "batched" | "rows"
    element_fns: list = field(default_factory=list)


class BatchRHS:
    """y = (delta, v, W_in, W_fr, W_ext) per row, in the chart at Qa; as ``simulate._RHS``."""

    def __init__(self, plants, threads: int = 1):
        self.plants = plants
        p0 = plants[0]
        self.model = p0.model
        self.nq, self.nv, self.nu = p0.nq, p0.nv, p0.nu
        self.B = len(plants)
        self.threads = check_threads(threads)
        kinds0 = [j.shortname() for j in self.model.joints]
        for p in plants:
            if (p.nq, p.nv, p.nu) != (self.nq, self.nv, self.nu) or [j.shortname() for j in p.model.joints] != kinds0:
                raise ZooError("all plants of a batch must be the same mechanism (same joints, nq, nv and inputs)")
        self.integrate = ManifoldIntegrator(self.model)
        self.chart_jac = needs_chart_jacobian(self.model)
        # per-row friction coefficients (zeros where friction is off: -0 v adds nothing)
        self.damping = np.array([p._damping if p.friction else np.zeros(self.nv) for p in plants])
        mus = [p._coulomb if (p.friction and p._coulomb is not None) else None for p in plants]
        self.coulomb = None if all(m is None for m in mus) else np.array(
            [np.zeros(self.nv) if m is None else m for m in mus])
        self.v_eps = np.array([[p.v_eps] for p in plants])
        self.same_B = all(p.B is p0.B or np.array_equal(p.B, p0.B) for p in plants)
        self.Bmat = p0.B if self.same_B else np.array([p.B for p in plants])
        # groups of equal dynamics
        by_sig: dict = {}
        for i, p in enumerate(plants):
            by_sig.setdefault(dynamic_signature(p.model), []).append(i)
        self.groups = []
        for rows in by_sig.values():
            g = _Group(rows=np.array(rows), plants=[plants[i] for i in rows])
            g.per_row = not all(vectorisable(p) for p in g.plants)
            # a thread team costs a synchronisation per call: below MIN_ROWS_PER_THREAD rows per
            # thread it costs more than it saves (and far more on a loaded machine)
            g.threads = max(1, min(self.threads, len(rows) // MIN_ROWS_PER_THREAD))
            if not g.per_row:
                g.pool = pin.ModelPool(g.plants[0].model, g.threads)
                n_el = {len(p.elements) for p in g.plants}
                if n_el != {0}:
                    if len(n_el) == 1:
                        fns = [_batch_fn([p.elements[k] for p in g.plants]) for k in range(n_el.pop())]
                        if all(f is not None for f in fns):
                            g.elements, g.element_fns = "batched", fns
                    if g.elements == "none":
                        g.elements = "rows"
            self.groups.append(g)
        self.single_group = len(self.groups) == 1
        self.vectorised = not any(g.per_row or g.elements == "rows" for g in self.groups) and self.integrate.batched

    def describe(self) -> str:
        """Which paths this batch takes (vectorised or per-row fallbacks)."""
        parts = [f"{len(self.groups)} dynamics group(s)"]
        if any(g.per_row for g in self.groups):
            parts.append("per-row Plant.evaluate (constraints or Plant subclass)")
        if any(g.elements == "rows" for g in self.groups):
            parts.append("per-row force elements")
        if self.chart_jac:
            parts.append("per-row chart Jacobian")
        if not self.integrate.batched:
            parts.append("per-row pin.integrate")
        return ", ".join(parts)

    # --------------------------------------------------------------------------------------
    def _tau_in(self, U):
        if self.same_B:
            return U @ self.Bmat.T
        return np.einsum("bij,bj->bi", self.Bmat, U)

    def _friction(self, V):
        tau = -self.damping * V
        if self.coulomb is not None:
            tau -= self.coulomb * np.tanh(V / self.v_eps)
        return tau

    def evaluate(self, Q, V, U, t):
        """(A, p_in, p_fr, p_ext) for all rows: ``Plant.evaluate`` batched."""
        tau_in = self._tau_in(U)
        tau_fr = self._friction(V)
        tau = tau_in + tau_fr
        p_ext = np.zeros(self.B)
        A = np.empty((self.B, self.nv))
        row_powers = {}
        for g in self.groups:
            rows = None if self.single_group else g.rows
            if g.per_row:
                for i, p in zip(g.rows, g.plants):
                    # the whole right-hand side, powers included, from the row's own Plant
                    a, pi, pf, pe = p.evaluate(Q[i], V[i], U[i], t)
                    A[i], p_ext[i] = a, pe
                    row_powers[i] = (pi, pf)
                continue
            Qg = Q if rows is None else Q[rows]
            Vg = V if rows is None else V[rows]
            taug = tau if rows is None else tau[rows]
            if g.elements == "batched":
                f_tot = np.zeros(Vg.shape)
                pw = np.zeros(len(Vg))
                for fn, k in zip(g.element_fns, range(len(g.element_fns))):
                    f, f_cons = fn([p.elements[k] for p in g.plants], g.plants[0].model, Qg, Vg, t)
                    f_tot += f
                    pw += np.einsum("ij,ij->i", f if f_cons is None else f - f_cons, Vg)
                taug = taug + f_tot
                if rows is None:
                    p_ext = pw
                else:
                    p_ext[rows] = pw
            elif g.elements == "rows":
                f_tot = np.empty(Vg.shape)
                for j, p in enumerate(g.plants):
                    f_tot[j], pe = p._elements(Qg[j], Vg[j], t)
                    p_ext[g.rows[j]] = pe
                taug = taug + f_tot
            Ag = np.empty(Vg.shape)
            pin.abaInParallel(g.threads, g.pool, Qg.T, np.ascontiguousarray(Vg).T, np.ascontiguousarray(taug).T,
                              Ag.T)
            if rows is None:
                A = Ag
            else:
                A[rows] = Ag
        p_in = np.einsum("ij,ij->i", tau_in, V)
        p_fr = np.einsum("ij,ij->i", tau_fr, V)
        if row_powers:
            for i, (pi, pf) in row_powers.items():
                p_in[i], p_fr[i] = pi, pf
        return A, p_in, p_fr, p_ext

    def __call__(self, t, Y, Qa, u_fn):
        nv = self.nv
        delta = Y[:, :nv]
        V = np.ascontiguousarray(Y[:, nv:2 * nv])
        Q = self.integrate(Qa, delta)
        U = u_fn(t, Q, V)
        A, p_in, p_fr, p_ext = self.evaluate(Q, V, U, t)
        K = np.empty_like(Y)
        if self.chart_jac and np.any(delta):
            for i in range(self.B):
                Jint = pin.dIntegrate(self.model, Qa[i], delta[i], pin.ArgumentPosition.ARG1)
                K[i, :nv] = np.linalg.solve(Jint, V[i])
        else:
            K[:, :nv] = V
        K[:, nv:2 * nv] = A
        K[:, 2 * nv] = p_in
        K[:, 2 * nv + 1] = p_fr
        K[:, 2 * nv + 2] = p_ext
        return K


# ------------------------------------------------------------------------------------------------
# results
# ------------------------------------------------------------------------------------------------
@dataclass
class BatchResult:
    """Recorded samples of B trajectories. Arrays are (samples, B, ...): t (n,), q (n, B, nq),
    v (n, B, nv), u (n, B, nu), work (n, B, 3: input, friction, external) [J], energy (n, B) [J]
    or None. ``q_final``, ``v_final`` (B, ...) always hold the state at t_final."""
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    u: np.ndarray
    work: np.ndarray
    energy: np.ndarray | None
    q_final: np.ndarray
    v_final: np.ndarray
    tau: np.ndarray | None = None
    info: dict = field(default_factory=dict)

    def __len__(self):
        return self.q_final.shape[0]

    def trajectory(self, i: int) -> dict:
        """Row i in the layout ``simulate`` returns (t, q, v, u, tau, energy, work_*)."""
        out = {"t": self.t, "q": self.q[:, i], "v": self.v[:, i], "u": self.u[:, i],
               "work_input": self.work[:, i, 0], "work_friction": self.work[:, i, 1],
               "work_external": self.work[:, i, 2]}
        if self.tau is not None:
            out["tau"] = self.tau[:, i]
        if self.energy is not None:
            out["energy"] = self.energy[:, i]
        return out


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
    if integrator not in INTEGRATORS:
        raise ZooError(f"unknown integrator {integrator!r}; allowed: {', '.join(INTEGRATORS)}")
    if record_every is not None and (isinstance(record_every, bool) or not isinstance(record_every, (int, np.integer))
                                     or record_every < 1):
        raise ZooError(f"record_every = {record_every!r} is not allowed; use a whole number >= 1 or None")
    B = batch_size(plants, q0, v0, inputs)
    plants = list(plants) if isinstance(plants, (list, tuple)) else [plants] * B
    p0 = plants[0]
    t_final, dt = _check_args(p0, t_final, dt, integrator)
    Q0 = _as_rows(q0, B, p0.nq, "q0")
    V0 = _as_rows(v0, B, p0.nv, "v0")
    for i in range(B):
        plants[i].check_state(Q0[i], V0[i])
        _check_constraints(plants[i], Q0[i], V0[i])
    reasons = {r for r in map(single_path_reason, plants) if r}
    if reasons:
        return _per_row_simulate(plants, Q0, V0, t_final, inputs, dt, integrator, rtol, atol, max_step,
                                 check_stiffness, record_every, energy, progress, "; ".join(sorted(reasons)))
    if integrator == "rk4" and check_stiffness:
        seen = set()
        for i, p in enumerate(plants):
            if p.friction and (np.any(p._damping) or p._coulomb is not None):
                key = (id(p), Q0[i].tobytes())
                if key not in seen:
                    seen.add(key)
                    _check_rk4_stiffness(p, Q0[i], dt)
    rhs = BatchRHS(plants, threads)
    u_obj = as_batch_inputs(inputs, B, p0.nu)
    if hasattr(u_obj, "reset"):
        u_obj.reset()
    input_breaks = list(u_obj.breakpoints(0.0, t_final))
    elem_breaks = {b for p in {id(p): p for p in plants}.values() for b in p.breakpoints(0.0, t_final)}
    step_breaks = sorted(set(input_breaks) | elem_breaks)
    with np.errstate(over="ignore", invalid="ignore"):
        return _integrate(rhs, plants, Q0, V0, t_final, u_obj, dt, integrator, rtol, atol, max_step,
                          input_breaks, step_breaks, record_every, energy, progress)


def _per_row_simulate(plants, Q0, V0, t_final, inputs, dt, integrator, rtol, atol, max_step, check_stiffness,
                      record_every, energy, progress, reason):
    """The documented fallback for plants the batch integrators cannot take: ``simulate`` row by
    row, packed as a BatchResult (the same samples, decimated as asked)."""
    from .simulate import simulate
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


class _Recorder:
    def __init__(self, grid, record_every, B, nq, nv, nu):
        n = len(grid)
        if record_every is None:
            keep = np.array([n - 1])
        else:
            keep = np.unique(np.append(np.arange(0, n, record_every), n - 1))
        self.times = grid[keep]
        m = len(keep)
        self.q = np.empty((m, B, nq))
        self.v = np.empty((m, B, nv))
        self.u = np.empty((m, B, nu))
        self.work = np.empty((m, B, 3))
        self.energy = np.full((m, B), np.nan)   # [J], filled by the compiled kernel, else at the end
        self.j = 0

    def wants(self, t):
        return self.j < len(self.times) and abs(self.times[self.j] - t) <= TIME_EPS

    def push(self, Q, V, U, W):
        j = self.j
        self.q[j], self.v[j], self.u[j], self.work[j] = Q, V, U, W
        self.j += 1


# ------------------------------------------------------------------------------------------------
# the compiled kernel (lagrangian_zoo.kernel): the RK4 loop without Python per step
# ------------------------------------------------------------------------------------------------
def _kernel_groups(rhs, plants, u_obj):
    """([(rows or None, kernel model, description, per-row parameters, prescribed plant or None)] per
    dynamics group, None) when the compiled kernel can run this batch (every plant eligible, inputs
    held over each step), else (None, why not: the Python loop runs, and the result says so)."""
    from . import kernel
    unique = {id(p): p for p in plants}.values()
    for p in unique:
        if kernel.mode() == "off" or not u_obj.hold or kernel.eligible(p) is not None:
            return None, kernel.why_not(p, u_obj.hold)
    out = []
    for g in rhs.groups:
        km = kernel.for_plant(g.plants[0])
        if km is None:
            return None, kernel.why_not(g.plants[0])
        descs = [kernel.describe(p) for p in g.plants]
        if any(not np.array_equal(d.ints, descs[0].ints) for d in descs):
            return None, "rows with different force elements or constraints in one dynamics group"
        pm = None
        if descs[0].prescribed:
            fns = {id(p.prescribed.motion_fn) for p in g.plants}
            if len(fns) > 1:
                return None, "rows with different prescribed motions"
            pm = g.plants[0]
        out.append((None if rhs.single_group else g.rows, km, descs[0], np.array([d.par for d in descs]), pm))
    return out, None


def _record_steps(steps, times):
    """Boolean mask over step starts: which ones the recorder keeps (its times, in order)."""
    idx = np.clip(np.searchsorted(steps, times - TIME_EPS), 0, len(steps) - 1)
    if np.any(np.abs(steps[idx] - times) > TIME_EPS):
        raise ZooError("internal: a recording time is not a step time")
    mask = np.zeros(len(steps), dtype=bool)
    mask[idx] = True
    return mask


def _rk4_kernel(compiled, rhs, steps, segment, rec, state, u_of, progress, energy):
    """The RK4 branch of ``_integrate`` in the compiled kernel: per held input segment, inputs are
    evaluated once for the batch (as the Python loop does), then each dynamics group runs its rows'
    steps in C++ (OpenMP over rows, ``threads``), in chunks of at most ``kernel.CHUNK`` traj-steps."""
    from . import kernel
    n, B = len(steps), rhs.B
    keep = _record_steps(steps, rec.times)
    chunk = max(1, kernel.CHUNK // B)
    k = 0
    while k < n - 1:
        seg_end = segment_end(segment, k)
        U = state["U"] = u_of(steps[k], state["Q"], state["V"])
        tau = np.ascontiguousarray(rhs._tau_in(U), dtype=float)
        while k < seg_end:
            k1 = min(seg_end, k + chunk)
            hs = np.diff(steps[k:k1 + 1])
            rel = np.flatnonzero(keep[k:k1])
            j0, m = rec.j, rel.size
            ts = steps[k:k1]
            for rows, km, desc, par, pm_plant in compiled:
                sel = slice(None) if rows is None else rows
                pm = None if pm_plant is None else kernel.prescribed_table(pm_plant, ts, hs)
                Q = np.ascontiguousarray(state["Q"][sel], dtype=float)
                V = np.ascontiguousarray(state["V"][sel], dtype=float)
                W = np.ascontiguousarray(state["W"][sel], dtype=float)
                n_rows = len(Q)
                # one group: the kernel writes into the recorder's buffers (no copy of the samples)
                direct = (rec.q[j0:j0 + m], rec.v[j0:j0 + m], rec.work[j0:j0 + m]) if rows is None else None
                Qr, Vr, Wr, Er, fail = km.rk4(
                    Q, V, W, tau[sel], rhs.damping[sel], None if rhs.coulomb is None else rhs.coulomb[sel],
                    rhs.v_eps[sel, 0], hs, rel, threads=min(rhs.threads, n_rows), energy=energy, max_speed=np.inf,
                    out=direct, desc=desc, par=par, ts=ts, pm=pm)
                if np.any(fail >= 0):
                    i = int(np.argmax(fail >= 0))
                    bad = i if rows is None else int(rows[i])
                    raise ZooError(f"simulation of trajectory {bad} diverged at t = {steps[k + fail[i]]:.6g} s "
                                   f"(non-finite state); reduce dt")
                state["Q"][sel], state["V"][sel], state["W"][sel] = Q, V, W
                if direct is None:
                    rec.q[j0:j0 + m, sel], rec.v[j0:j0 + m, sel], rec.work[j0:j0 + m, sel] = Qr, Vr, Wr
                if energy:
                    rec.energy[j0:j0 + m, sel] = Er.sum(axis=2)
            rec.u[j0:j0 + m] = U
            rec.j += m
            k = k1
            if progress is not None:
                progress(k / (n - 1))
    if keep[n - 1]:
        rec.push(state["Q"], state["V"], state["U"], state["W"])


def _integrate(rhs, plants, Q0, V0, t_final, u_obj, dt, integrator, rtol, atol, max_step, input_breaks,
               step_breaks, record_every, energy, progress):
    B, nv, nq, nu = rhs.B, rhs.nv, rhs.nq, rhs.nu
    grid, steps, on_grid = _time_grid(t_final, dt, step_breaks)
    rec = _Recorder(grid, record_every, B, nq, nv, nu)
    state = {"Q": Q0.copy(), "V": V0.copy(), "W": np.zeros((B, 3)), "U": None}
    breaks_arr = np.array([0.0] + input_breaks)

    def u_of(t, Q, V):
        U = np.asarray(u_obj(t, Q, V), dtype=float)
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

    def current_u(t, Q, V):
        return state["U"] if u_obj.hold else u_of(t, Q, V)

    def diverged(t, Y):
        bad = int(np.argmax(~np.all(np.isfinite(Y), axis=1)))
        raise ZooError(f"simulation of trajectory {bad} diverged at t = {t:.6g} s (non-finite state); reduce dt")

    compiled, no_kernel = _kernel_groups(rhs, plants, u_obj) if integrator == "rk4" else (None, None)
    if compiled is not None:
        segment = np.searchsorted(breaks_arr, steps + TIME_EPS, side="right") - 1
        _rk4_kernel(compiled, rhs, steps, segment, rec, state, u_of, progress, energy)
    elif integrator == "rk4":
        segment = np.searchsorted(breaks_arr, steps + TIME_EPS, side="right") - 1
        current_seg = -1
        n_steps = len(steps)
        for k in range(n_steps):
            t = steps[k]
            Q, V, W = state["Q"], state["V"], state["W"]
            if u_obj.hold and segment[k] != current_seg:
                state["U"] = u_of(t, Q, V)
                current_seg = segment[k]
            if (on_grid[k] or k == n_steps - 1) and rec.wants(t):
                rec.push(Q, V, current_u(t, Q, V), W)
            if k == n_steps - 1:
                break
            h = steps[k + 1] - t
            y = np.concatenate([np.zeros((B, nv)), V, W], axis=1)
            k1 = rhs(t, y, Q, current_u)
            k2 = rhs(t + h / 2, y + h / 2 * k1, Q, current_u)
            k3 = rhs(t + h / 2, y + h / 2 * k2, Q, current_u)
            k4 = rhs(t + h, y + h * k3, Q, current_u)
            y1 = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            state["Q"] = rhs.integrate(Q, y1[:, :nv])
            state["V"] = np.ascontiguousarray(y1[:, nv:2 * nv])
            state["W"] = y1[:, 2 * nv:]
            if not np.all(np.isfinite(y1)):
                diverged(t, y1)
            if progress is not None and k % 256 == 0:
                progress(k / (n_steps - 1))
    else:
        _dop853(rhs, state, grid, rec, t_final, step_breaks, breaks_arr, u_obj, u_of, current_u, rtol, atol,
                max_step, progress, diverged)
    if progress is not None:
        progress(1.0)
    tau = rec.u @ plants[0].B.T if rhs.same_B else np.einsum("bij,nbj->nbi", rhs.Bmat, rec.u)
    E = None
    if energy:
        E = rec.energy
        for j, i in zip(*np.nonzero(np.isnan(E))):     # the kernel's samples are known already
            E[j, i] = plants[i].energy(rec.q[j, i], rec.v[j, i])
    return BatchResult(t=rec.times, q=rec.q, v=rec.v, u=rec.u, work=rec.work, energy=E, tau=tau,
                       q_final=state["Q"], v_final=state["V"],
                       info={"paths": ("compiled RK4 kernel, " if compiled is not None else "") + rhs.describe()
                             + (f"; Python RK4 ({no_kernel})" if no_kernel else ""),
                             "threads": rhs.threads, "integrator": integrator})


# ------------------------------------------------------------------------------------------------
# DOP853 with a batched error norm
# ------------------------------------------------------------------------------------------------
def _dop_tables():
    from scipy.integrate._ivp import dop853_coefficients as dc   # Hairer's coefficients, as scipy uses them
    n = dc.N_STAGES
    return dict(n=n, A=dc.A[:n, :n], B=dc.B, C=dc.C[:n], E3=dc.E3, E5=dc.E5, D=dc.D,
                A_EXTRA=dc.A[n + 1:], C_EXTRA=dc.C[n + 1:], N_EXT=dc.N_STAGES_EXTENDED)


SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0   # scipy's step-size controller constants
ERROR_EXPONENT = -1.0 / 8.0                        # -1 / (error estimator order 7 + 1)


def _rms_rows(x):
    return np.sqrt(np.mean(x * x, axis=1))


def _initial_step(fun, t0, y0, f0, t_bound, max_step, rtol, atol):
    """scipy's select_initial_step (order 7), batched: the smallest of the rows' steps."""
    interval = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0, d1 = _rms_rows(y0 / scale), _rms_rows(f0 / scale)
    h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / np.where(d1 > 0, d1, 1.0))
    h0c = min(float(h0.min()), interval)
    f1 = fun(t0 + h0c, y0 + h0c * f0)
    d2 = _rms_rows((f1 - f0) / scale) / h0c
    both_small = (d1 <= 1e-15) & (d2 <= 1e-15)
    h1 = np.where(both_small, max(1e-6, h0c * 1e-3), (0.01 / np.maximum(np.maximum(d1, d2), 1e-300)) ** (1 / 8))
    return float(min(100 * h0c, h1.min(), interval, max_step))


def _dop853(rhs, state, grid, rec, t_final, step_breaks, breaks_arr, u_obj, u_of, current_u, rtol, atol, max_step,
            progress, diverged):
    T = _dop_tables()
    nv = rhs.nv
    bounds = np.concatenate([[0.0], step_breaks, [t_final]])
    bound_segment = np.searchsorted(breaks_arr, bounds + TIME_EPS, side="right") - 1
    current_seg = -1
    last_recorded = -np.inf
    for s in range(len(bounds) - 1):
        ta, tb = bounds[s], bounds[s + 1]
        if u_obj.hold and bound_segment[s] != current_seg:
            state["U"] = u_of(ta, state["Q"], state["V"])
            current_seg = bound_segment[s]
        last = s == len(bounds) - 2
        rec_t = [tr for tr in rec.times if tr >= ta - TIME_EPS and (last or tr < tb - TIME_EPS)]
        Qa = state["Q"]
        y = np.concatenate([np.zeros((rhs.B, nv)), state["V"], state["W"]], axis=1)

        def fun(tt, yy):
            return rhs(tt, yy, Qa, current_u)

        t = ta
        f = fun(t, y)
        h_abs = _initial_step(fun, t, y, f, tb, max_step, rtol, atol)
        K = np.empty((T["N_EXT"],) + y.shape)
        while t < tb - TIME_EPS:
            min_step = 10 * abs(np.nextafter(t, np.inf) - t)
            h_abs = min(h_abs, max_step)
            rejected = False
            while True:
                if h_abs < min_step:
                    raise ZooError(f"adaptive integration failed at t = {t:.6g} s: required step size is less "
                                   f"than spacing between numbers")
                t_new = min(t + h_abs, tb)
                h = t_new - t
                K[0] = f
                for i in range(1, T["n"]):
                    dy = np.tensordot(T["A"][i, :i], K[:i], axes=(0, 0)) * h
                    K[i] = fun(t + T["C"][i] * h, y + dy)
                y_new = y + h * np.tensordot(T["B"], K[:T["n"]], axes=(0, 0))
                f_new = fun(t + h, y_new)
                K[T["n"]] = f_new
                scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
                err5 = np.tensordot(T["E5"], K[:T["n"] + 1], axes=(0, 0)) / scale
                err3 = np.tensordot(T["E3"], K[:T["n"] + 1], axes=(0, 0)) / scale
                e5, e3 = np.sum(err5 * err5, axis=1), np.sum(err3 * err3, axis=1)
                denom = e5 + 0.01 * e3
                norms = np.where(denom > 0, h * e5 / np.sqrt(np.where(denom > 0, denom, 1.0) * y.shape[1]), 0.0)
                if not np.all(np.isfinite(y_new)):
                    norms = np.where(np.all(np.isfinite(y_new), axis=1), norms, np.inf)
                norm = float(norms.max())          # the batched error norm: every row must pass
                if not np.isfinite(norm) and h_abs <= min_step * 10:
                    diverged(t, y_new)
                if norm < 1:
                    factor = MAX_FACTOR if norm == 0 else min(MAX_FACTOR, SAFETY * norm ** ERROR_EXPONENT)
                    if rejected:
                        factor = min(1.0, factor)
                    h_abs *= factor
                    break
                h_abs *= max(MIN_FACTOR, SAFETY * (norm if np.isfinite(norm) else 1e30) ** ERROR_EXPONENT)
                rejected = True
            # record grid times in (t, t_new] (t itself at a segment start) by dense output
            todo = [tr for tr in rec_t if tr > last_recorded + TIME_EPS and tr <= t_new + TIME_EPS]
            if todo:
                for i, (a, c) in enumerate(zip(T["A_EXTRA"], T["C_EXTRA"]), start=T["n"] + 1):
                    dy = np.tensordot(a[:i], K[:i], axes=(0, 0)) * h
                    K[i] = fun(t + c * h, y + dy)
                dy_ = y_new - y
                F = [dy_, h * f - dy_, 2 * dy_ - h * (f_new + f)]
                F += list(h * np.tensordot(T["D"], K, axes=(1, 0)))
                for tr in todo:
                    x = (tr - t) / h
                    yy = np.zeros_like(y)
                    for i, Fi in enumerate(reversed(F)):
                        yy += Fi
                        yy *= x if i % 2 == 0 else (1 - x)
                    yy += y
                    Qr = rhs.integrate(Qa, yy[:, :nv])
                    Vr = np.ascontiguousarray(yy[:, nv:2 * nv])
                    if rec.wants(tr):
                        rec.push(Qr, Vr, current_u(tr, Qr, Vr), yy[:, 2 * nv:])
                    last_recorded = tr
            if rhs.chart_jac:
                # new chart at the step's end (a Munthe-Kaas restart) for free-flyer, planar, spherical
                # joints; 1-dof joints keep the segment's chart (global), as in ``simulate``
                Qa = rhs.integrate(Qa, y_new[:, :nv])
                y = y_new.copy()
                y[:, :nv] = 0.0
                f = fun(t_new, y)
            else:
                y, f = y_new, f_new
            t = t_new
            if progress is not None:
                progress(t / t_final)
        state["Q"] = rhs.integrate(Qa, y[:, :nv])
        state["V"] = np.ascontiguousarray(y[:, nv:2 * nv])
        state["W"] = y[:, 2 * nv:]
