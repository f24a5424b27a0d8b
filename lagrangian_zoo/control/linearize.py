"""Linearisation of a Plant about an equilibrium: x' = A x + B (u - u_eq).

State x = (dq, v) in R^(2 nv): dq = pin.difference(model, q_eq, q) is the tangent-space deviation
(so continuous joints and quaternions are handled), v the generalised velocity. The equilibrium is
at rest (v = 0); u_eq is the actuator input that holds it (zero for the pendulums' equilibria).

The dynamics part comes from Pinocchio's analytical ABA derivatives (``computeABADerivatives``:
d a / d q in the tangent space, d a / d v, M^-1). The plant's extra forces enter through M^-1:
  friction  -b v - mu tanh(v / v_eps): analytic, ``Plant.friction_jacobian``
            = -diag(b + mu / v_eps sech^2(v / v_eps));
  force elements: central finite differences of their generalised force (step FD_STEP), because
            they are arbitrary user callables (springs, pushes) without derivatives of their own;
  velocity constraints: the KKT acceleration has no Pinocchio derivative for our constraint
            objects, so a constrained plant is linearised by central differences of
            ``Plant.acceleration`` as a whole (documented fallback, same step).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ModelError, ZooError, unknown

FD_STEP = 1e-6          # central differences: error O(h^2) ~ 1e-12 relative, round-off ~ eps/h ~ 1e-10
EQUILIBRIUM_TOL = 1e-8  # |a(q_eq, 0, u_eq)| allowed at an "equilibrium" [rad/s^2, m/s^2]


@dataclass(frozen=True)
class Linearization:
    """x' = A x + B (u - u_eq), x = (pin.difference(q_eq, q), v)."""
    A: np.ndarray
    B: np.ndarray
    q_eq: np.ndarray
    u_eq: np.ndarray
    name: str = ""

    @property
    def nx(self) -> int:
        return self.A.shape[0]

    @property
    def nu(self) -> int:
        return self.B.shape[1]

    def poles(self) -> np.ndarray:
        """Open-loop eigenvalues of A [1/s], sorted by real part."""
        return sort_poles(np.linalg.eigvals(self.A))

    def controllability_rank(self) -> int:
        return controllability_rank(self.A, self.B)

    def is_controllable(self) -> bool:
        return self.controllability_rank() == self.nx


def sort_poles(p) -> np.ndarray:
    p = np.asarray(p, dtype=complex)
    return p[np.lexsort((p.imag, p.real))]


def count_unstable(poles, tol: float = 1e-9) -> int:
    """Poles with real part > tol. Exact zeros (free rotations, cyclic coordinates) are marginal and
    not counted; tol absorbs their round-off (~1e-15 relative to |A|)."""
    return int(np.sum(np.real(poles) > tol))


def controllability_rank(A, B, rtol: float = 1e-9) -> int:
    """Rank of the Kalman matrix [B, A B, ..., A^(n-1) B].

    A is scaled by 1/||A|| first (a change of time unit, which does not change controllability) so
    that the powers stay of order one; singular values below rtol times the largest count as zero.
    """
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    n = A.shape[0]
    scale = max(np.linalg.norm(A, 2), 1e-300)
    As = A / scale
    blocks, block = [], B / max(np.linalg.norm(B, 2), 1e-300)
    for _ in range(n):
        blocks.append(block)
        block = As @ block
    s = np.linalg.svd(np.hstack(blocks), compute_uv=False)
    return int(np.sum(s > rtol * s[0])) if s.size and s[0] > 0 else 0


def equilibrium_names(mech) -> list[str]:
    return sorted(mech.spec.equilibria)


def equilibrium_configuration(mech, name: str) -> np.ndarray:
    """Pinocchio configuration q of the mechanism's named equilibrium (paper coordinates in SPEC)."""
    eq = mech.spec.equilibria
    if name not in eq:
        raise unknown(f"equilibrium of {mech.name}", name, eq)
    q, _ = mech.to_model(eq[name])
    return q


def holding_input(plant, q_eq) -> np.ndarray:
    """u_eq with B u_eq = g(q_eq) (least squares); a ZooError if no input holds q_eq at rest."""
    model, data = plant.model, plant.data
    zero = np.zeros(plant.nv)
    static = pin.rnea(model, data, q_eq, zero, zero).copy()  # = g(q) at rest
    if plant.elements:
        static -= plant.element_force(q_eq, zero, 0.0)
    # constraint forces A^T lam may share the load (e.g. a rolling contact): solve for (u, lam)
    A = plant.constraint_matrix(q_eq) if plant.constraints else np.zeros((0, plant.nv))
    sol, *_ = np.linalg.lstsq(np.hstack([plant.B, A.T]), static, rcond=None)
    u_eq = sol[:plant.nu]
    a = plant.acceleration(q_eq, zero, u_eq, 0.0)
    if np.max(np.abs(a)) > EQUILIBRIUM_TOL:
        raise ZooError(f"the configuration is not an equilibrium: with the best holding input u = "
                       f"{np.round(u_eq, 9).tolist()} the acceleration is {np.round(a, 9).tolist()}")
    return u_eq


def _fd_jacobians(fun, model, q, v, h=FD_STEP):
    """Central differences of fun(q, v) in the tangent space: (d/dq, d/dv)."""
    nv = model.nv
    m = fun(q, v).size
    Jq, Jv = np.zeros((m, nv)), np.zeros((m, nv))
    for k in range(nv):
        e = np.zeros(nv)
        e[k] = h
        Jq[:, k] = (fun(pin.integrate(model, q, e), v) - fun(pin.integrate(model, q, -e), v)) / (2 * h)
        Jv[:, k] = (fun(q, v + e) - fun(q, v - e)) / (2 * h)
    return Jq, Jv


def acceleration_jacobians(plant, q, v, u, t=0.0):
    """(da/dq, da/dv, da/du) of ``plant.acceleration`` at (q, v, u); da/dq in the tangent space."""
    model, data = plant.model, plant.data
    if plant.constraints:
        Jq, Jv = _fd_jacobians(lambda qq, vv: plant.acceleration(qq, vv, u, t), model, q, v)
        steps = np.eye(plant.nu) * FD_STEP
        Ju = np.column_stack([(plant.acceleration(q, v, u + d, t) - plant.acceleration(q, v, u - d, t))
                              / (2 * FD_STEP) for d in steps])
        return Jq, Jv, Ju
    tau = plant.B @ u + plant.friction_force(v)
    if plant.elements:
        tau = tau + plant.element_force(q, v, t)
    pin.computeABADerivatives(model, data, q, v, tau)
    Minv = np.triu(data.Minv) + np.triu(data.Minv, 1).T  # upper triangle is the documented part
    da_dq, da_dv = data.ddq_dq.copy(), data.ddq_dv.copy()
    # ABA's derivatives hold tau fixed; the plant's forces depend on (q, v): chain rule through M^-1
    da_dv += Minv @ plant.friction_jacobian(v)
    if plant.elements:
        Fq, Fv = _fd_jacobians(lambda qq, vv: plant.element_force(qq, vv, t), model, q, v)
        da_dq += Minv @ Fq
        da_dv += Minv @ Fv
    return da_dq, da_dv, Minv @ plant.B


def linearize(plant, q_eq, u_eq=None, name: str = "") -> Linearization:
    """(A, B) of ``plant`` about the rest configuration q_eq held by u_eq (default: computed)."""
    q_eq, _ = plant.check_state(q_eq, np.zeros(plant.nv))
    u_eq = holding_input(plant, q_eq) if u_eq is None else plant.check_input(u_eq)
    v0 = np.zeros(plant.nv)
    da_dq, da_dv, da_du = acceleration_jacobians(plant, q_eq, v0, u_eq)
    nv = plant.nv
    # d(dq)/dt = Jdiff v with Jdiff = I at dq = 0, so the top block row is (0, I)
    A = np.block([[np.zeros((nv, nv)), np.eye(nv)], [da_dq, da_dv]])
    B = np.vstack([np.zeros((nv, plant.nu)), da_du])
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ModelError("linearisation produced non-finite entries (singular mass matrix?)")
    return Linearization(A=A, B=B, q_eq=q_eq.copy(), u_eq=np.asarray(u_eq, dtype=float), name=name)


def linearize_mechanism(mech, at: str, friction: bool = True) -> Linearization:
    """Linearise a loaded mechanism about its equilibrium named ``at`` (see SPEC.equilibria)."""
    q_eq = equilibrium_configuration(mech, at)
    return linearize(mech.plant(friction=friction), q_eq, name=at)


def state_deviation(model, q_eq, q, v) -> np.ndarray:
    """x = (pin.difference(q_eq, q), v): the state of the linear model for a configuration q."""
    return np.concatenate([pin.difference(model, q_eq, q), v])
