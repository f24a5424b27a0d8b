"""Reduced (null-space) dynamics of a constrained plant: v = S(q) nu with A(q) S(q) = 0.

For velocity constraints A(q) v = 0 (rolling wheels, knife edges), the admissible velocities are
v = S(q) nu, S a basis of the null space of A (nv x k, full column rank, k = nv - rank A). Projecting
M a + h = tau + A^T lambda onto the admissible directions removes the multipliers (S^T A^T = 0):

    S^T M S nu' + S^T (M S' nu + h) = S^T (tau + tau_friction + tau_elements)       (Pinocchio M, h)

and a = S nu' + S' nu. This is the route of the nonholonomic-mechanics texts; ``Plant`` solves the
KKT system instead (``constraints.constrained_acceleration``). Both give the same a in exact
arithmetic; the tests show they agree to round-off, and along trajectories.

``PartitionBasis`` builds S from a choice of independent velocities (entries of v): with
v = P (v_F, v_D), A P = [A_F A_D], the dependent ones are v_D = -A_D^+ A_F v_F, so
S = P [I; -A_D^+ A_F]. It is smooth wherever A_D keeps full column rank, and its rate needs no
finite difference: differentiating A S = 0 gives A_D S' nu = -Adot S nu, so
S' nu = P [0; -A_D^+ (Adot v)] with Adot v the constraints' own drift. The independent velocities
are then the reduced velocities nu (e.g. a wheeled robot's forward speed, yaw rate and pitch rate).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from . import dynamics
from .errors import ModelError, StateError
from .joints import IDENTITY_TANGENT_JOINTS as _IDENTITY


class PartitionBasis:
    """S(q) with nu = v[independent]: a null-space basis of the plant's constraint matrix.

    independent: indices into v (Pinocchio's velocity vector), or (joint name, component) pairs
    resolved by ``from_joints``. Raises ModelError if the remaining velocities are not determined
    by the constraints (A_D without full column rank at the state given to ``check``).
    """

    def __init__(self, independent, names=None):
        self.independent = np.asarray(independent, dtype=int).reshape(-1)
        self.names = tuple(names) if names is not None else tuple(f"v[{i}]" for i in self.independent)
        self._deps: dict = {}
        self._last = None   # (plant, q bytes, A, S) at the last configuration asked for

    @classmethod
    def from_joints(cls, model, pairs, names=None):
        """pairs: (joint name, velocity component of that joint), e.g. [("root_joint", 0), ("pitch", 0)]."""
        from .joints import joint_slot
        idx = []
        for joint, comp in pairs:
            slot = joint_slot(model, joint, one_dof=False, purpose="a reduced velocity")
            if not 0 <= comp < slot.nv:
                raise ModelError(f"joint {joint!r} has {slot.nv} velocities; component {comp} does not exist")
            idx.append(slot.idx_v + comp)
        return cls(idx, names=names)

    @property
    def size(self) -> int:
        return self.independent.size

    def _split(self, nv):
        if nv not in self._deps:
            self._deps[nv] = np.setdiff1d(np.arange(nv), self.independent)
        return self.independent, self._deps[nv]

    def _at(self, plant, q):
        """(A, S) at q, remembered for the last (plant, q): a step asks for S, then S' nu, at one q,
        and the cross-check's references ask for S several times per state."""
        q = np.asarray(q, dtype=float)
        key = q.tobytes()
        last = self._last
        if last is not None and last[0] is plant and last[1] == key:
            return last[2], last[3]
        A = plant.constraint_matrix(q)
        ind, dep = self._split(plant.nv)
        S = np.zeros((plant.nv, ind.size))
        S[ind, np.arange(ind.size)] = 1.0
        if dep.size:
            # lstsq's rank uses matrix_rank's threshold (eps * max(shape) * largest singular value)
            sol, _, rank, _ = np.linalg.lstsq(A[:, dep], A[:, ind], rcond=None)
            if rank < dep.size:
                raise ModelError(f"the constraints do not determine the velocities {dep.tolist()} from the "
                                 f"independent ones {ind.tolist()}; choose other reduced velocities")
            S[dep] = -sol
        self._last = (plant, key, A, S)
        return A, S

    def matrix(self, plant, q) -> np.ndarray:
        """S(q) (nv x k): v = S nu (a fresh array)."""
        return self._at(plant, q)[1].copy()

    def rate(self, plant, q, v) -> np.ndarray:
        """S'(q, q') nu for v = S nu (nv,): P [0; -A_D^+ (Adot v)]."""
        ind, dep = self._split(plant.nv)
        out = np.zeros(plant.nv)
        if dep.size:
            A = self._at(plant, q)[0]
            drift = constraint_drift(plant, q, v)
            out[dep] = -np.linalg.lstsq(A[:, dep], drift, rcond=None)[0]
        return out

    def reduce(self, v) -> np.ndarray:
        """nu of an admissible velocity v."""
        return np.asarray(v, dtype=float)[self.independent]


def constraint_drift(plant, q, v) -> np.ndarray:
    """Adot v of all the plant's constraints, stacked."""
    if not plant.constraints:
        return np.zeros(0)
    return np.concatenate([c.drift(plant.model, plant.data, q, v) for c in plant.constraints])


def reduced_terms(plant, basis, q, nu, u, t=0.0):
    """The reduced equations' pieces at (q, nu) for input u: dict with S, Sdot_nu, v, M_r = S^T M S,
    the reduced bias b_r = S^T (M S' nu + h) and the reduced force f_r = S^T (B u + friction +
    elements), so that M_r nu' + b_r = f_r."""
    S = basis.matrix(plant, q)
    v = S @ np.asarray(nu, dtype=float)
    Sdot_nu = basis.rate(plant, q, v)
    M = dynamics.mass_matrix(plant.model, plant.data, q)
    h = dynamics.nonlinear_effects(plant.model, plant.data, q, v)
    tau = plant.B @ np.asarray(u, dtype=float) + plant.friction_force(v)
    if plant.elements:
        tau = tau + plant.element_force(q, v, t)
    return {"S": S, "Sdot_nu": Sdot_nu, "v": v, "M_r": S.T @ M @ S, "b_r": S.T @ (M @ Sdot_nu + h),
            "f_r": S.T @ tau, "tau": tau}


def reduced_acceleration(plant, basis, q, nu, u, t=0.0):
    """(nu', a): the reduced acceleration and the full one a = S nu' + S' nu."""
    r = reduced_terms(plant, basis, q, nu, u, t)
    nu_dot = np.linalg.solve(r["M_r"], r["f_r"] - r["b_r"])
    return nu_dot, r["S"] @ nu_dot + r["Sdot_nu"]


def simulate_reduced(plant, basis, q0, nu0, t_final, inputs=None, dt=1e-3, integrator="rk4", rtol=1e-10,
                     atol=1e-12):
    """Integrate q' = S(q) nu, nu' = M_r^-1 (f_r - b_r) (the null-space route) from (q0, nu0).

    The state never leaves the constraint (v = S nu by construction). Same chart scheme as
    ``simulate`` (pin.integrate; the chart is restarted every step) with RK4 at step dt, or DOP853
    restarted every dt. Returns t, q, nu, v (= S nu), u.
    """
    from scipy.integrate import solve_ivp

    from .simulate import as_inputs
    q0, _ = plant.check_state(q0, np.zeros(plant.nv))
    nu0 = np.asarray(nu0, dtype=float).reshape(-1)
    if nu0.size != basis.size:
        raise StateError(f"reduced velocity nu0 has {nu0.size} entries; the basis has {basis.size}")
    inputs = as_inputs(inputs, plant.nu)
    if hasattr(inputs, "reset"):
        inputs.reset()
    model = plant.model
    needs_jac = any(j.shortname() not in _IDENTITY for j in model.joints[1:])

    def f(t, y, q_a):
        delta, nu = y[:plant.nv], y[plant.nv:]
        q = pin.integrate(model, q_a, delta)
        S = basis.matrix(plant, q)
        u = plant.check_input(inputs(t, q, S @ nu))
        nu_dot, _ = reduced_acceleration(plant, basis, q, nu, u, t)
        v = S @ nu
        if needs_jac:
            v = np.linalg.solve(pin.dIntegrate(model, q_a, delta, pin.ArgumentPosition.ARG1), v)
        return np.concatenate([v, nu_dot])

    n = int(round(t_final / dt))
    ts = np.arange(n + 1) * dt
    q, nu = q0.copy(), nu0.copy()
    Q, NU, U = [q.copy()], [nu.copy()], []
    for k in range(n):
        t = ts[k]
        y = np.concatenate([np.zeros(plant.nv), nu])
        if integrator == "rk4":
            k1 = f(t, y, q)
            k2 = f(t + dt / 2, y + dt / 2 * k1, q)
            k3 = f(t + dt / 2, y + dt / 2 * k2, q)
            k4 = f(t + dt, y + dt * k3, q)
            y1 = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        else:
            sol = solve_ivp(lambda tt, yy: f(tt, yy, q), (t, t + dt), y, method="DOP853", rtol=rtol, atol=atol)
            y1 = sol.y[:, -1]
        q = pin.integrate(model, q, y1[:plant.nv])
        nu = y1[plant.nv:]
        Q.append(q.copy())
        NU.append(nu.copy())
    Q, NU = np.array(Q), np.array(NU)
    V = np.array([basis.matrix(plant, qq) @ nn for qq, nn in zip(Q, NU)])
    U = np.array([inputs(t, qq, vv) for t, qq, vv in zip(ts, Q, V)])
    return {"t": ts, "q": Q, "nu": NU, "v": V, "u": U}


def max_contact_slip(plant, Q, V) -> float:
    """Largest |contact-point velocity| [m/s] of the plant's rolling wheels along a trajectory
    (constraints with ``contact_velocity``: ``constraints.RollingWheel``)."""
    wheels = [c for c in plant.constraints if hasattr(c, "contact_velocity")]
    if not wheels:
        return 0.0
    return float(max(np.linalg.norm(c.contact_velocity(plant.model, plant.data, q, v))
                     for q, v in zip(Q, V) for c in wheels))

