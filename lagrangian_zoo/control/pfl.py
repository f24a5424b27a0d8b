"""Collocated partial feedback linearisation: the inputs u that give the actuated coordinates a
commanded acceleration alpha (M. W. Spong, "The swing up control problem for the Acrobot", IEEE
Control Systems 15(1):49-55, 1995, section "collocated linearization").

With the plant's equations  M a + h = B u + f(q, v)  (f: friction and force elements) and, if the
plant has velocity constraints, A a = -drift with multipliers lam, (a, u) solve the linear system
    [ M    -B   A^T ] [ a   ]   [ f - h  ]
    [ B^T   0    0  ] [ u   ] = [ alpha  ]
    [ A     0    0  ] [ lam ]   [ -drift ]
so B^T a = alpha exactly and the passive coordinates respond as the dynamics dictate. B must have
full column rank (one independent input per actuated direction).
"""
from __future__ import annotations

import numpy as np

from .. import dynamics
from ..errors import ModelError


class CollocatedPFL:
    """u(q, v, alpha) and d(a)/d(alpha) for a Plant."""

    def __init__(self, plant):
        self.plant = plant
        if np.linalg.matrix_rank(plant.B) < plant.nu:
            raise ModelError("collocated linearisation needs an input matrix B of full column rank")

    def _system(self, q, v, t=0.0):
        p = self.plant
        model, data = p.model, p.data
        M = dynamics.mass_matrix(model, data, q)
        h = dynamics.nonlinear_effects(model, data, q, v)
        f = p.friction_force(v)
        if p.elements:
            f = f + p.element_force(q, v, t)
        nv, nu = p.nv, p.nu
        if p.constraints:
            A = np.vstack([c.matrix(model, data, q) for c in p.constraints])
            drift = np.concatenate([c.drift(model, data, q, v) for c in p.constraints])
        else:
            A, drift = np.zeros((0, nv)), np.zeros(0)
        m = A.shape[0]
        K = np.zeros((nv + nu + m, nv + nu + m))
        K[:nv, :nv], K[:nv, nv:nv + nu], K[:nv, nv + nu:] = M, -p.B, A.T
        K[nv:nv + nu, :nv] = p.B.T
        K[nv + nu:, :nv] = A
        rhs = np.concatenate([f - h, np.zeros(nu), -drift])
        return K, rhs

    def solve(self, q, v, alpha, t=0.0):
        """(a, u): accelerations and inputs for actuated accelerations alpha (nu,)."""
        K, rhs = self._system(q, v, t)
        nv, nu = self.plant.nv, self.plant.nu
        rhs[nv:nv + nu] = alpha
        sol = np.linalg.solve(K, rhs)
        return sol[:nv], sol[nv:nv + nu]

    def sensitivity(self, q, v, t=0.0) -> np.ndarray:
        """d a / d alpha (nv x nu): how the commanded actuated accelerations move every coordinate."""
        K, _ = self._system(q, v, t)
        nv, nu = self.plant.nv, self.plant.nu
        E = np.zeros((K.shape[0], nu))
        E[nv:nv + nu] = np.eye(nu)
        return np.linalg.solve(K, E)[:nv]
