"""Joint-space PD with gravity compensation, addressed by joint name.

    u_k = kp_k (r_k(t) - theta_k) + kd_k (r'_k(t) - theta'_k) + g_k(q) + ff_k(t, q, v)

for the actuated joints k (names of the mechanism's ``spec.actuated``, in that order), with g(q) the
generalised gravity of the full model at the measured configuration (floating base included:
pin.computeGeneralizedGravity), r(t), r'(t) a reference trajectory and ff an optional feedforward.
Units: angles rad, gains N m/rad and N m s/rad, u in N m.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..errors import ZooError
from ..joints import joint_slot


class JointPD:
    """reference(t) -> (r, r_dot), arrays over ``joints`` (default: all actuated joints, in order)."""
    hold = False

    def __init__(self, mech, reference, kp, kd, joints=None, gravity_compensation: bool = True,
                 feedforward=None):
        self.model = mech.model
        self.data = self.model.createData()
        actuated = list(mech.spec.actuated)
        self.joints = tuple(actuated if joints is None else joints)
        for j in self.joints:
            if j not in actuated:
                raise ZooError(f"joint {j!r} is not actuated; JointPD drives the actuated joints "
                               f"{', '.join(actuated)}")
        n = len(self.joints)
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (n,)).copy()
        self.kd = np.broadcast_to(np.asarray(kd, dtype=float), (n,)).copy()
        if not (np.all(np.isfinite(self.kp)) and np.all(self.kp >= 0) and np.all(np.isfinite(self.kd))
                and np.all(self.kd >= 0)):
            raise ZooError(f"PD gains kp = {kp!r}, kd = {kd!r} not allowed; they must be finite and >= 0")
        slots = [joint_slot(self.model, j, purpose="JointPD") for j in self.joints]
        if any(s.is_angle for s in slots):
            raise ZooError("JointPD handles revolute and prismatic joints (not continuous ones)")
        self.iq = np.array([s.idx_q for s in slots])
        self.iv = np.array([s.idx_v for s in slots])
        self.out = np.array([actuated.index(j) for j in self.joints])
        self.nu = len(actuated)
        self.reference, self.gravity, self.feedforward = reference, gravity_compensation, feedforward

    def __call__(self, t, q, v):
        r, rd = (np.asarray(x, dtype=float).reshape(-1) for x in self.reference(t))
        tau = self.kp * (r - q[self.iq]) + self.kd * (rd - v[self.iv])
        if self.gravity:
            tau = tau + pin.computeGeneralizedGravity(self.model, self.data, q)[self.iv]
        if self.feedforward is not None:
            tau = tau + np.asarray(self.feedforward(t, q, v), dtype=float).reshape(-1)
        u = np.zeros(self.nu)
        u[self.out] = tau
        return u

    def breakpoints(self, t0, t1):
        return []

    def reset(self):
        pass
