"""Force elements: springs and dampers between bodies, joint springs, external forces at frames.

Each element maps to a generalised force by the Jacobian transpose (virtual work): a force f applied
at a point with linear Jacobian J contributes J^T f. Elements that store energy report it so that
energy balances include them. Kinematics (joint Jacobians, frame placements) must be current:
``Plant`` computes them once per evaluation for all elements.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import pinocchio as pin

WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _frame_id(model, name: str) -> int:
    from .errors import unknown
    if not model.existFrame(name):
        raise unknown("frame", name, [f.name for f in model.frames])
    return model.getFrameId(name)


def _point_jacobian(model, data, fid) -> np.ndarray:
    """Linear Jacobian (3 x nv) of a frame's origin, in world axes."""
    return pin.getFrameJacobian(model, data, fid, WORLD)[:3]


@dataclass
class SpringDamper:
    """Linear spring (stiffness k, rest length l0) and damper c between two frames' origins."""
    frame_a: str
    frame_b: str
    k: float
    c: float = 0.0
    l0: float = 0.0

    def bind(self, model):
        self._a, self._b = _frame_id(model, self.frame_a), _frame_id(model, self.frame_b)
        return self

    def _geometry(self, model, data, v):
        pa, pb = data.oMf[self._a].translation, data.oMf[self._b].translation
        d = pb - pa
        length = float(np.linalg.norm(d))
        u = d / length if length > 0 else np.zeros(3)
        J = _point_jacobian(model, data, self._b) - _point_jacobian(model, data, self._a)
        return length, u, J

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        length, u, J = self._geometry(model, data, v)
        rate = float(u @ (J @ v))
        tension = self.k * (length - self.l0) + self.c * rate
        return -J.T @ (tension * u)  # pulls b towards a when stretched

    def potential_energy(self, model, data, q) -> float:
        length = float(np.linalg.norm(data.oMf[self._b].translation - data.oMf[self._a].translation))
        return 0.5 * self.k * (length - self.l0) ** 2


@dataclass
class JointSpring:
    """Torsional/linear spring and damper on one 1-dof joint: -k (theta - theta0) - c theta_dot."""
    joint: str
    k: float
    c: float = 0.0
    theta0: float = 0.0

    def bind(self, model):
        from .errors import unknown
        if not model.existJointName(self.joint):
            raise unknown("joint", self.joint, list(model.names[1:]))
        j = model.joints[model.getJointId(self.joint)]
        self._iq, self._iv, self._angle = j.idx_q, j.idx_v, j.nq == 2
        return self

    def _theta(self, q):
        return np.arctan2(q[self._iq + 1], q[self._iq]) if self._angle else q[self._iq]

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        tau = np.zeros(model.nv)
        tau[self._iv] = -self.k * (self._theta(q) - self.theta0) - self.c * v[self._iv]
        return tau

    def potential_energy(self, model, data, q) -> float:
        return 0.5 * self.k * (self._theta(q) - self.theta0) ** 2


@dataclass
class ExternalForce:
    """A force (3,) or wrench (6,: force, torque) in world axes at a frame, from fn(t, q, v)."""
    frame: str
    fn: Callable

    def bind(self, model):
        self._f = _frame_id(model, self.frame)
        return self

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        w = np.asarray(self.fn(t, q, v), dtype=float)
        J = pin.getFrameJacobian(model, data, self._f, WORLD)
        return J[: w.size].T @ w if w.size == 3 else J.T @ w

    def potential_energy(self, model, data, q) -> float:
        return 0.0  # not conservative in general; its work enters the balance as input power
