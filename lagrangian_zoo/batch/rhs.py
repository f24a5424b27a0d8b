"""The batched right-hand side of the batch engine (``simulate_batch``): B rows of one mechanism
evaluated together, grouped by dynamic signature (one ``pin.ModelPool`` and one
``pin.abaInParallel`` call per group), with vectorised friction and force elements where they have a
vectorised form, and documented per-row fallbacks (``vectorisable``, ``BatchRHS.describe``)."""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .manifold import ManifoldIntegrator
from ..control.disturbance import JointTorquePulse
from ..errors import ZooError
from ..forces import JointSpring
from ..joints import dynamic_signature, needs_chart_jacobian
from ..plant import Plant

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
    """y = (delta, v, W_in, W_fr, W_ext) per row, in the chart at Qa; as ``single_run.ChartRHS``."""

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
