"""Disturbances for control scenarios, as Plant force elements (``lagrangian_zoo.forces`` protocol).

A ``JointTorquePulse`` is a generalised force on one joint for a finite time: a push on the
pendulum of a rotary pendulum, a kick to a TWIP's body. Its work is external work (not stored),
so the energy balance E(t) - E(0) = W_in + W_fr + W_ext books it in W_ext (work_external).
"""
from __future__ import annotations

import numpy as np

from ..errors import ZooError
from ..joints import joint_slot


class JointTorquePulse:
    """tau_joint = torque [N m or N] for start <= t < start + duration [s], else 0.

    Its ``breakpoints`` make both integrators end a step at each edge, so the impulse
    torque * duration is applied exactly (an adaptive step would otherwise jump over it).
    """
    stores_energy = False

    def __init__(self, joint: str, torque: float, start: float, duration: float):
        if not (np.isfinite(torque) and np.isfinite(start) and np.isfinite(duration)) or duration <= 0:
            raise ZooError(f"pulse on {joint}: torque, start must be finite and duration > 0 "
                           f"(got {torque}, {start}, {duration})")
        self.joint, self.torque, self.start, self.duration = joint, float(torque), float(start), float(duration)

    def breakpoints(self, t0, t1) -> list:
        return [t for t in (self.start, self.start + self.duration) if t0 < t < t1]

    def bind(self, model):
        self._iv = joint_slot(model, self.joint, purpose="a torque pulse").idx_v
        return self

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        tau = np.zeros(model.nv)
        if self.start <= t < self.start + self.duration:
            tau[self._iv] = self.torque
        return tau

    def potential_energy(self, model, data, q) -> float:
        return 0.0


class FramePush:
    """A force [N] (3-vector, world axes) at a frame's origin for start <= t < start + duration [s]:
    a push on a body (a TWIP's disturbance F_d at a height L_d). Breakpoints at both edges, as for
    ``JointTorquePulse``; its work is external work (work_external)."""
    stores_energy = False

    def __init__(self, frame: str, force, start: float, duration: float):
        f = np.asarray(force, dtype=float).reshape(-1)
        if f.size != 3 or not np.all(np.isfinite(f)):
            raise ZooError(f"push at {frame}: force must be 3 finite numbers [N], got {force!r}")
        if not (np.isfinite(start) and np.isfinite(duration)) or duration <= 0:
            raise ZooError(f"push at {frame}: start must be finite and duration > 0 (got {start}, {duration})")
        self.frame, self.force, self.start, self.duration = frame, f, float(start), float(duration)

    def breakpoints(self, t0, t1) -> list:
        return [t for t in (self.start, self.start + self.duration) if t0 < t < t1]

    def bind(self, model):
        from ..forces import _frame_id
        self._f = _frame_id(model, self.frame)
        return self

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        if not (self.start <= t < self.start + self.duration):
            return np.zeros(model.nv)
        from ..forces import _point_jacobian
        return _point_jacobian(model, data, self._f).T @ self.force

    def potential_energy(self, model, data, q) -> float:
        return 0.0
