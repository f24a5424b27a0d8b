"""Velocity constraints A(q) v = 0 (holonomic after differentiation, or nonholonomic such as
rolling without slipping), enforced by Lagrange multipliers.

Pinocchio's constrained dynamics (``RigidConstraintModel``) bind fixed frames on bodies; a rolling
contact point moves over the wheel, so this module solves the KKT system itself:
    [M  A^T] [a      ]   [tau - h ]
    [A  0  ] [-lambda] = [-Adot v ]
i.e. M a = tau - h + A^T lambda, A a + Adot v = 0. A constraint supplies ``matrix(model, data, q)``
(m x nv) and ``drift(model, data, q, v)`` (Adot v). The constraint holds at acceleration level only
(no Baumgarte stabilisation): along a simulation A v keeps its initial value up to the integrator's
error, so the initial velocity must satisfy A v = 0 (``simulate`` checks it).
"""
from __future__ import annotations

import numpy as np
import scipy.linalg


def constrained_acceleration(M, rhs, A, drift):
    """Solve the KKT system; returns (a, lam): M a = rhs + A^T lam, A^T lam the generalised
    constraint force."""
    m = A.shape[0]
    n = M.shape[0]
    K = np.zeros((n + m, n + m))
    K[:n, :n] = M
    K[:n, n:] = A.T
    K[n:, :n] = A
    sol = scipy.linalg.solve(K, np.concatenate([rhs, -drift]), assume_a="sym")
    return sol[:n], -sol[n:]  # the unknown is -lambda (keeps K symmetric)


class LinearVelocityConstraint:
    """A constant constraint matrix A (m x nv): A v = 0. Used for tests and simple couplings."""

    def __init__(self, A):
        self.A = np.atleast_2d(np.asarray(A, dtype=float))

    def bind(self, model):
        if self.A.shape[1] != model.nv:
            from .errors import ModelError
            raise ModelError(f"constraint matrix has {self.A.shape[1]} columns; model nv = {model.nv}")
        return self

    def matrix(self, model, data, q):
        return self.A

    def drift(self, model, data, q, v):
        return np.zeros(self.A.shape[0])


class FunctionConstraint:
    """A(q) from a function; Adot v by a directional finite difference along q_dot = v.

    The finite difference (step h, central) is used because A(q) comes from the mechanism's own
    formula; mechanisms with analytic Adot v should pass ``drift_fn``.
    """

    def __init__(self, matrix_fn, drift_fn=None, h: float = 1e-6):
        self.matrix_fn, self.drift_fn, self.h = matrix_fn, drift_fn, h

    def bind(self, model):
        return self

    def matrix(self, model, data, q):
        return np.atleast_2d(self.matrix_fn(model, q))

    def drift(self, model, data, q, v):
        if self.drift_fn is not None:
            return np.asarray(self.drift_fn(model, q, v))
        import pinocchio as pin
        qp = pin.integrate(model, q, v * self.h)
        qm = pin.integrate(model, q, -v * self.h)
        dA = (np.atleast_2d(self.matrix_fn(model, qp)) - np.atleast_2d(self.matrix_fn(model, qm))) / (2 * self.h)
        return dA @ v
