"""Discrete PID loops with output limits and anti-windup, as plain controllers u = c(t, q, v).

One ``PID`` holds n independent loops (vector gains). At each control sample t_k (under
``inputs.ZeroOrderHold``; the integrator and derivative filter are state, advanced once per sample,
so do not run a PID continuously) with h = t_k - t_(k-1):
  1. the integral is advanced over the last interval (forward Euler) with the previous sample's
     error e_(k-1), unsaturated output w_(k-1) and saturated output u_(k-1):
       back_calculation:  I += h (ki e_(k-1) + (u_(k-1) - w_(k-1)) / Tt)
                          (Åström and Hägglund, "Advanced PID Control", ISA 2006, section 3.5;
                          tracking time Tt, default sqrt(Ti Td) or Ti = kp/ki for a PI);
       clamping:          I += h ki e_(k-1), skipped when the output was saturated and e_(k-1) pushes
                          further into the same limit (conditional integration);
       none:              I += h ki e_(k-1)   (for comparison: this one winds up);
  2. w_k = kp e_k + I + D_k, u_k = clip(w_k, -limit, limit). D_k = kd e'_k from the measured rate
     e'_k when the error function supplies one (exact, e.g. -v), otherwise the backward difference
     of e filtered by a first-order lag of time constant Tf.
Units: e in the loop's unit (rad, m, rad/s), outputs in N m or N.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..errors import ZooError, unknown
from ..joints import joint_slot
from .saturation import check_limits

ANTI_WINDUP = ("back_calculation", "clamping", "none")


def _gains(x, n, name):
    g = np.broadcast_to(np.asarray(x, dtype=float), (n,)).copy()
    if not np.all(np.isfinite(g)) or np.any(g < 0):
        raise ZooError(f"PID gain {name} = {x!r} not allowed; gains must be finite and >= 0")
    return g


class PID:
    """n PID loops: kp, ki, kd (scalars or length-n), limits (> 0 each) or None."""

    def __init__(self, kp, ki=0.0, kd=0.0, limits=None, anti_windup: str = "back_calculation",
                 tracking_time=None, derivative_filter: float = 0.0, n: int | None = None):
        if anti_windup not in ANTI_WINDUP:
            raise unknown("anti-windup scheme", anti_windup, ANTI_WINDUP)
        n = n or max(np.size(kp), np.size(ki), np.size(kd), 1 if limits is None else np.size(limits))
        self.n = n
        self.kp, self.ki, self.kd = _gains(kp, n, "kp"), _gains(ki, n, "ki"), _gains(kd, n, "kd")
        self.limits = None if limits is None else check_limits(limits, n)
        self.anti_windup = anti_windup
        if not (np.isfinite(derivative_filter) and derivative_filter >= 0):
            raise ZooError(f"derivative filter time {derivative_filter!r} s must be >= 0")
        self.Tf = float(derivative_filter)
        self.Tt = self._tracking_time(tracking_time) if anti_windup == "back_calculation" else None
        self.reset()

    def _tracking_time(self, Tt):
        if Tt is not None:
            Tt = np.broadcast_to(np.asarray(Tt, dtype=float), (self.n,)).copy()
            if not np.all(np.isfinite(Tt)) or np.any(Tt <= 0):
                raise ZooError(f"tracking time {Tt.tolist()} s must be > 0")
            return Tt
        Tt = np.full(self.n, np.inf)  # loops without integral action need no tracking
        has_i = self.ki > 0
        if np.any(has_i & (self.kp == 0)):
            raise ZooError("back-calculation with kp = 0 needs an explicit tracking_time")
        Ti = np.where(has_i, self.kp / np.where(has_i, self.ki, 1.0), np.inf)
        Td = np.where(self.kp > 0, self.kd / np.where(self.kp > 0, self.kp, 1.0), 0.0)
        Tt[has_i] = np.where(Td[has_i] > 0, np.sqrt(Ti[has_i] * Td[has_i]), Ti[has_i])
        return Tt

    def reset(self):
        self.integral = np.zeros(self.n)
        self.derivative = np.zeros(self.n)
        self._last = None  # (t, e, w, u) of the previous sample

    def step(self, t, e, e_rate=None) -> np.ndarray:
        """Output u at sample time t [s] for error e (and its rate, if measured)."""
        e = np.broadcast_to(np.asarray(e, dtype=float), (self.n,))
        if self._last is not None:
            t_prev, e_prev, w_prev, u_prev = self._last
            h = float(t) - t_prev
            if h < 0:
                raise ZooError(f"PID called at t = {t} s after t = {t_prev} s; call reset() before rerunning")
            self._advance(h, e_prev, w_prev, u_prev)
            if e_rate is None and h > 0:
                self.derivative = (self.Tf * self.derivative + self.kd * (e - e_prev)) / (self.Tf + h)
        if e_rate is not None:
            self.derivative = self.kd * np.broadcast_to(np.asarray(e_rate, dtype=float), (self.n,))
        w = self.kp * e + self.integral + self.derivative
        u = w if self.limits is None else np.clip(w, -self.limits, self.limits)
        self._last = (float(t), e.copy(), w, u)
        return u

    def _advance(self, h, e, w, u):
        if h == 0:
            return
        if self.anti_windup == "back_calculation":
            track = np.where(np.isfinite(self.Tt), (u - w) / self.Tt, 0.0)
            self.integral = self.integral + h * (self.ki * e + track)
        elif self.anti_windup == "clamping":
            pushing = (u != w) & (np.sign(e) == np.sign(w - u))
            self.integral = self.integral + np.where(pushing, 0.0, h * self.ki * e)
        else:
            self.integral = self.integral + h * self.ki * e


class JointError:
    """Error of one 1-dof joint against a setpoint r (number or function of t).

    quantity "position": e = r - theta (angle wrapped by pin.difference for continuous joints),
    e' = -theta' (the setpoint's own rate is ignored); "velocity": e = r - theta', no measured rate.
    """

    def __init__(self, model, joint: str, setpoint=0.0, quantity: str = "position"):
        slot = joint_slot(model, joint, purpose="a PID loop")
        if quantity not in ("position", "velocity"):
            raise unknown("PID quantity", quantity, ("position", "velocity"))
        self.model, self.iv, self.quantity, self.wrap = model, slot.idx_v, quantity, slot.is_angle
        self.setpoint = setpoint if callable(setpoint) else (lambda t, r=float(setpoint): r)
        self._q_ref = pin.neutral(model)

    def __call__(self, t, q, v):
        r = self.setpoint(t)
        if self.quantity == "velocity":
            return r - v[self.iv], None
        theta = pin.difference(self.model, self._q_ref, q)[self.iv]
        e = r - theta
        if self.wrap:  # continuous joint: the shortest way round, in (-pi, pi]
            e = float(np.angle(np.exp(1j * e)))
        return e, -v[self.iv]


class PIDLoop:
    """Controller u = output_map @ pid.step(t, e, e') with (e, e') = error(t, q, v).

    output_map (nu x n): how the loops' outputs drive the actuators (default identity).
    """

    def __init__(self, pid: PID, error, output_map=None):
        self.pid, self.error = pid, error
        self.output_map = np.eye(pid.n) if output_map is None else np.atleast_2d(np.asarray(output_map, dtype=float))
        if self.output_map.shape[1] != pid.n:
            raise ZooError(f"output_map has {self.output_map.shape[1]} columns; the PID has {pid.n} loops")

    def __call__(self, t, q, v):
        e, rate = self.error(t, q, v)
        return self.output_map @ self.pid.step(t, e, rate)

    def reset(self):
        self.pid.reset()
