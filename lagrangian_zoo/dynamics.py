"""Dynamics terms of a Pinocchio model, friction applied explicitly, forward dynamics.

Conventions: M(q) a + h(q, v) = tau + tau_friction + tau_elements + J^T f_ext, with
h = C(q, v) v + g(q) (Pinocchio's "nonlinear effects"). tau_friction opposes motion.

Pinocchio's ABA ignores the URDF's <dynamics damping friction>; Pinocchio only parses them into
``model.damping`` and ``model.friction``. This module applies them:
  viscous:  -b v
  Coulomb:  -mu tanh(v / v_eps)  (regularised: continuous, so RK4 and DOP853 keep their order;
            v_eps is the width of the transition, 1e-3 rad/s or m/s unless the caller says).
The regularisation makes the ODE stiff near v = 0: there friction acts as a damper mu / v_eps,
with rates up to ``friction_stiffness`` [1/s]. Fixed-step RK4 needs dt * rate < RK4_STABILITY,
else a stopped joint chatters at amplitude ~v_eps instead of resting (the adaptive integrator
shortens its steps by itself). The exact, set-valued Coulomb law with stick-slip is the Plant's
``coulomb="exact"`` (adaptive integrator, event detection: see simulate/adaptive_events.py).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

COULOMB_V_EPS = 1e-3
RK4_STABILITY = 2.785  # classical RK4 is stable for h * lambda in [-2.785, 0] on the real axis


def mass_matrix(model, data, q) -> np.ndarray:
    """M(q) by CRBA, full symmetric matrix. Pinocchio 2.x filled only the upper triangle; 4.1 fills
    both, but the convention is not part of its documented API, so the lower half is rebuilt."""
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


def nonlinear_effects(model, data, q, v) -> np.ndarray:
    """h(q, v) = C(q, v) v + g(q)."""
    return pin.nonLinearEffects(model, data, q, v).copy()


def gravity(model, data, q) -> np.ndarray:
    """g(q) = dV/dq, the generalised gravity force (on the left-hand side)."""
    return pin.computeGeneralizedGravity(model, data, q).copy()


def coriolis_matrix(model, data, q, v) -> np.ndarray:
    """Pinocchio's C(q, v), with dM/dt - 2C skew-symmetric and C v = h - g."""
    return pin.computeCoriolisMatrix(model, data, q, v).copy()


def friction_law(v, b, mu=None, v_eps: float = COULOMB_V_EPS) -> np.ndarray:
    """THE friction law, -b v - mu tanh(v / v_eps) [N m or N], for coefficient arrays b [N m s/rad
    or N s/m] and mu [N m or N] (None: no Coulomb term, which skips the tanh); v_eps [rad/s or m/s].
    ``joint_friction`` and ``Plant.friction_force`` (the integrators' inner loop) both call it."""
    tau = -b * v
    if mu is not None:
        tau -= mu * np.tanh(v / v_eps)
    return tau


def friction_law_jacobian(v, b, mu=None, v_eps: float = COULOMB_V_EPS) -> np.ndarray:
    """d(friction_law)/dv (nv x nv, diagonal): -diag(b + mu / v_eps sech^2(v / v_eps)).

    sech^2 x = 4 e^(-2|x|) / (1 + e^(-2|x|))^2: no cosh to overflow for |v| >> v_eps, and no
    cancellation as in 1 - tanh^2 x (accurate to round-off relative to sech^2 itself)."""
    d = np.broadcast_to(np.asarray(b, dtype=float), np.shape(v)).copy()
    if mu is not None:
        e = np.exp(-2.0 * np.abs(np.asarray(v, dtype=float) / v_eps))
        d += np.asarray(mu) / v_eps * (4.0 * e / (1.0 + e) ** 2)
    return -np.diag(d)


def joint_friction(model, v, damping=None, coulomb=None, v_eps: float = COULOMB_V_EPS) -> np.ndarray:
    """Generalised friction force (opposes v): ``friction_law`` with the URDF's coefficients.

    damping, coulomb: per-velocity coefficient vectors, default the URDF's (model.damping,
    model.friction).
    """
    b = np.asarray(model.damping if damping is None else damping)
    mu = np.asarray(model.friction if coulomb is None else coulomb)
    return friction_law(v, b, mu if np.any(mu) else None, v_eps)


def friction_stiffness(model, data, q, v_eps: float = COULOMB_V_EPS, basis=None, D=None) -> float:
    """Fastest rate [1/s] of joint friction linearised at v = 0: the largest eigenvalue of
    M^-1 diag(b + mu / v_eps) (b = model.damping, mu = model.friction). With velocity constraints,
    ``basis`` S (nv x k, the admissible velocities v = S nu) gives the rate of the constrained
    motion, (S^T M S)^-1 S^T D S: a rolling wheel's friction acts against the whole vehicle's
    inertia, not the wheel's own. ``D``: the damping matrix at rest instead of the URDF's diagonal
    (``Plant.rest_damping``: with friction elements between joints)."""
    if D is None:
        D = -friction_law_jacobian(np.zeros(model.nv), np.asarray(model.damping), np.asarray(model.friction), v_eps)
    M = mass_matrix(model, data, q)
    if basis is not None:
        D, M = basis.T @ D @ basis, basis.T @ M @ basis
    import scipy.linalg   # here: its only user; importing dynamics (check, list) stays free of scipy (0.3 s)
    return float(scipy.linalg.eigh(D, M, eigvals_only=True).max())


def forward_dynamics(model, data, q, v, tau) -> np.ndarray:
    """a = M^-1 (tau - h) by ABA; tau must already contain friction and force elements (forces at
    frames enter as generalised forces J^T f: ``forces.ExternalForce``)."""
    return pin.aba(model, data, q, v, tau).copy()


def kinetic_energy(model, data, q, v) -> float:
    return float(pin.computeKineticEnergy(model, data, q, v))


def potential_energy(model, data, q) -> float:
    """Gravity potential sum m g.(-c) with Pinocchio's gravity vector (zero at world z = 0)."""
    return float(pin.computePotentialEnergy(model, data, q))


def body_kinetic_energies(model, data, q, v) -> dict[str, float]:
    """Kinetic energy of each body (by joint name), 1/2 v_i^T I_i v_i in the body frame."""
    pin.forwardKinematics(model, data, q, v)
    return {model.names[i]: 0.5 * float(model.inertias[i].vtiv(data.v[i])) for i in range(1, model.njoints)}
