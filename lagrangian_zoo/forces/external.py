"""Forces from outside the mechanism at a frame's origin: a given force or wrench (``ExternalForce``,
a push) and compliant contact with a flat ground (``GroundContact``)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .frames import _frame_id, _frame_jacobian, _point_jacobian


@dataclass
class ExternalForce:
    """A force or wrench applied at a frame's origin, in world axes: fn(t [s], q, v) returns a
    force (3,) [N] or a wrench (6,: force [N], torque [N m]). Its work is external (not stored)."""
    frame: str
    fn: Callable
    stores_energy = False

    def bind(self, model):
        self._f = _frame_id(model, self.frame)
        return self

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        w = np.asarray(self.fn(t, q, v), dtype=float)
        J = _frame_jacobian(model, data, self._f)
        return J[: w.size].T @ w if w.size == 3 else J.T @ w

    def potential_energy(self, model, data, q) -> float:
        return 0.0  # not conservative in general; its work enters the balance as input power


@dataclass
class GroundContact:
    """Compliant point contact of a frame's origin with a flat ground (world plane z = height).

    Penetration d = height - z [m] (> 0 in contact). Normal force F_n = max(0, k d - c min(1, d/d_c) z')
    [N]: a spring-damper that can only push (lift-off when it would pull), its damping faded in over
    the first d_c [m] of penetration so that the force is continuous at touchdown (as in K. H. Hunt
    and F. R. E. Crossley, "Coefficient of restitution interpreted as damping in vibroimpact",
    J. Applied Mechanics 42, 1975, where damping grows with penetration); tangential force
    F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_eps^2) [N], regularised Coulomb friction, always inside
    the friction cone |F_t| <= mu F_n. k [N/m], c [N s/m], mu [-], v_eps [m/s].
    V = k d^2 / 2 in contact [J]; the damper, the lift-off clipping and friction are dissipative.
    ``force(model, data, v)`` gives the world force (3,) at the current kinematics.
    """
    frame: str
    k: float
    c: float = 0.0
    mu: float = 1.0
    v_eps: float = 1e-3
    height: float = 0.0
    d_c: float = 1e-3
    stores_energy = True

    def bind(self, model):
        from ..errors import ParameterError
        for name, value in (("k", self.k), ("c", self.c), ("mu", self.mu), ("v_eps", self.v_eps),
                            ("d_c", self.d_c)):
            positive = name in ("k", "v_eps", "d_c")
            if not (np.isfinite(value) and value >= 0) or (positive and value == 0):
                raise ParameterError(f"ground contact {name} = {value!r} is not allowed; it must be "
                                     f"{'> 0' if positive else '>= 0'}")
        self._f = _frame_id(model, self.frame)
        return self

    def _forces(self, model, data, v):
        """(world force, its conservative part, linear Jacobian) of the contact."""
        J = _point_jacobian(model, data, self._f)
        depth = self.height - data.oMf[self._f].translation[2]
        if depth <= 0.0:
            return np.zeros(3), np.zeros(3), J
        vel = J @ v
        fn = max(0.0, self.k * depth - self.c * min(1.0, depth / self.d_c) * vel[2])
        vt = vel[:2]
        ft = -self.mu * fn * vt / np.sqrt(vt @ vt + self.v_eps ** 2)
        return np.array([ft[0], ft[1], fn]), np.array([0.0, 0.0, self.k * depth]), J

    def force(self, model, data, v) -> np.ndarray:
        return self._forces(model, data, v)[0]

    def generalized_forces(self, model, data, q, v, t):
        f, f_cons, J = self._forces(model, data, v)
        return J.T @ f, J.T @ f_cons

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        depth = self.height - data.oMf[self._f].translation[2]
        return 0.5 * self.k * depth ** 2 if depth > 0 else 0.0

    def switching(self, model, data, q, v) -> np.ndarray:
        """[N] min(k d, k d - c min(1, d/d_c) z'): > 0 exactly where the normal force pushes, so its sign
        changes at touchdown and at lift-off clipping (the kinks of the normal law; the fade-in of the
        damping at d = d_c is another)."""
        depth = self.height - data.oMf[self._f].translation[2]
        zd = (_point_jacobian(model, data, self._f) @ v)[2]
        spring = self.k * depth
        return np.array([min(spring, spring - self.c * min(1.0, depth / self.d_c) * zd),
                         depth - self.d_c])
