"""LQR about an equilibrium, and the state-feedback controller it gives.

Continuous time (``period`` None): scipy's ``solve_continuous_are`` minimises
int x^T Q x + du^T R du dt for x' = A x + B du, du = u - u_eq; K = R^-1 B^T P, du = -K x.
Sampled (``period`` T, the controller running under ``inputs.ZeroOrderHold``): (A, B) are
discretised exactly for a zero-order hold (matrix exponential of [[A, B], [0, 0]] T) and
``solve_discrete_are`` gives K = (R + Bd^T P Bd)^-1 Bd^T P Ad with the weights of the sampled cost
sum x_k^T Q x_k + du_k^T R du_k (scaled by T so the weights mean the same as in continuous time).
Closed-loop poles of a sampled design are reported as s = ln(z) / T, comparable to continuous ones.
A continuous gain run under a hold is fine while |pole| T << 1; the sampled design stays correct
for any rate, which matters here because the light arms give closed-loop poles of several hundred 1/s.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import ZooError
from .linearize import Linearization, sort_poles, state_deviation
from .saturation import check_limits, saturate

SYMMETRY_RTOL = 1e-10  # weights are typed in by users: they must be symmetric up to round-off


def _as_matrix(W, n: int, name: str) -> np.ndarray:
    """W as an (n x n) float matrix; a vector or scalar means a diagonal."""
    try:
        W = np.asarray(W, dtype=float)
    except (TypeError, ValueError):
        raise ZooError(f"LQR weight {name} must be numbers, got {W!r}") from None
    if W.ndim == 0:
        W = W * np.eye(n)
    elif W.ndim == 1:
        if W.size != n:
            raise ZooError(f"LQR weight {name} given as a diagonal has {W.size} entries; expected {n}")
        W = np.diag(W)
    if W.ndim != 2 or W.shape[0] != W.shape[1]:
        raise ZooError(f"LQR weight {name} must be square ({n} x {n}); got shape {W.shape}")
    if W.shape[0] != n:
        raise ZooError(f"LQR weight {name} is {W.shape[0]} x {W.shape[1]}; expected {n} x {n}")
    if not np.all(np.isfinite(W)):
        raise ZooError(f"LQR weight {name} has non-finite entries")
    if np.max(np.abs(W - W.T)) > SYMMETRY_RTOL * max(1.0, np.max(np.abs(W))):
        raise ZooError(f"LQR weight {name} is not symmetric")
    return 0.5 * (W + W.T)


def check_weights(Q, R, nx: int, nu: int):
    """Validated (Q, R): square, right size, symmetric, Q positive semidefinite, R positive definite."""
    Q, R = _as_matrix(Q, nx, "Q"), _as_matrix(R, nu, "R")
    q_min = float(np.min(np.linalg.eigvalsh(Q)))
    if q_min < -1e-12 * max(1.0, np.max(np.abs(Q))):
        raise ZooError(f"LQR weight Q must be positive semidefinite; its smallest eigenvalue is {q_min:.3g}")
    r_min = float(np.min(np.linalg.eigvalsh(R)))
    if r_min <= 0:
        raise ZooError(f"LQR weight R must be positive definite; its smallest eigenvalue is {r_min:.3g}")
    return Q, R


@dataclass(frozen=True)
class LQRDesign:
    K: np.ndarray   # (nu x nx) gain, du = -K x
    P: np.ndarray   # Riccati solution; x^T P x is the cost-to-go
    Q: np.ndarray
    R: np.ndarray
    period: float | None = None   # None: continuous-time design

    def closed_loop_poles(self, lin: Linearization) -> np.ndarray:
        """Closed-loop poles [1/s]; for a sampled design s = ln(z) / T of the discrete poles z."""
        if self.period is None:
            return sort_poles(np.linalg.eigvals(lin.A - lin.B @ self.K))
        Ad, Bd = zoh_discretize(lin.A, lin.B, self.period)
        z = np.linalg.eigvals(Ad - Bd @ self.K).astype(complex)
        return sort_poles(np.log(z) / self.period)


def zoh_discretize(A, B, T: float):
    """(Ad, Bd) of x' = A x + B u with u held constant over each period T [s]."""
    n, m = B.shape
    E = scipy.linalg.expm(np.block([[A, B], [np.zeros((m, n + m))]]) * T)
    return E[:n, :n], E[:n, n:]


def lqr(lin: Linearization, Q, R, period: float | None = None) -> LQRDesign:
    """LQR gain for the linear model ``lin`` with weights Q (nx x nx) and R (nu x nu); a sampled
    design for a zero-order hold of ``period`` s when given."""
    Q, R = check_weights(Q, R, lin.nx, lin.nu)
    if period is not None and not (np.isfinite(period) and period > 0):
        raise ZooError(f"control period {period!r} s is not allowed; it must be > 0")
    if not lin.is_controllable():
        # uncontrollable but stabilisable systems are legal for the ARE; report rather than refuse
        unstable = [p for p in np.linalg.eigvals(lin.A) if p.real >= 0]
        if unstable and _uncontrollable_unstable(lin, unstable):
            raise ZooError(f"(A, B) at {lin.name or 'this equilibrium'} is not stabilisable "
                           f"(controllability rank {lin.controllability_rank()} of {lin.nx})")
    try:
        if period is None:
            P = scipy.linalg.solve_continuous_are(lin.A, lin.B, Q, R)
            K = np.linalg.solve(R, lin.B.T @ P)
        else:
            Ad, Bd = zoh_discretize(lin.A, lin.B, period)
            P = scipy.linalg.solve_discrete_are(Ad, Bd, Q * period, R * period)
            K = np.linalg.solve(R * period + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ZooError(f"the Riccati equation has no stabilising solution for these weights: {exc}") from None
    return LQRDesign(K=K, P=0.5 * (P + P.T), Q=Q, R=R, period=period)


def _uncontrollable_unstable(lin, unstable, rtol=1e-9) -> bool:
    """PBH test: some closed-right-half-plane eigenvalue lam with rank [A - lam I, B] < n."""
    n = lin.nx
    for lam in unstable:
        s = np.linalg.svd(np.hstack([lin.A - lam * np.eye(n), lin.B]), compute_uv=False)
        if np.sum(s > rtol * s[0]) < n:
            return True
    return False


class StateFeedback:
    """u = sat(u_eq - K x), x = (pin.difference(q_eq, q), v). Memoryless: runs continuously or under
    ``inputs.ZeroOrderHold``. limits: per-actuator torque/force bounds (> 0), or None."""

    def __init__(self, model, lin: Linearization, K, limits=None):
        self.model, self.q_eq, self.u_eq = model, lin.q_eq.copy(), lin.u_eq.copy()
        self.K = np.asarray(K, dtype=float)
        if self.K.shape != (lin.nu, lin.nx):
            raise ZooError(f"gain K has shape {self.K.shape}; expected {(lin.nu, lin.nx)}")
        self.limits = None if limits is None else check_limits(limits, lin.nu)

    def deviation(self, q, v) -> np.ndarray:
        return state_deviation(self.model, self.q_eq, q, v)

    def __call__(self, t, q, v) -> np.ndarray:
        return saturate(self.u_eq - self.K @ self.deviation(q, v), self.limits)

    def reset(self):
        pass


def lqr_controller(model, lin: Linearization, Q, R, limits=None, period: float | None = None):
    """(StateFeedback controller, LQRDesign) for weights Q, R (sampled design if period given)."""
    design = lqr(lin, Q, R, period)
    return StateFeedback(model, lin, design.K, limits), design
