"""A cascade of PID loops over a state error: outer PD loops shift the setpoints of inner PID loops.

With the state error d = x - x_ref (n coordinates, x_ref the reference) and its rate d', the m inner
loops (one ``PID`` of m loops) and k outer loops are

    y   = C d,            y'  = C d'            the inner loops' outputs             (C: m x n)
    y_o = C_o d,          y_o' = C_o d'         the outer loops' outputs             (C_o: k x n)
    r   = -(P y_o + D y_o'),  r' = -P y_o'      the inner setpoints                  (P, D: m x k)
    e   = s (r - y),      e'  = s (r' - y')     errors and measured error rates      (s_j = +1 or -1)
    u   = clip(output_map @ pid.step(t, e, e') + offset, -limits, limits)

The setpoint's rate r' keeps only its proportional part (the derivative part's rate would need the
accelerations). s_j = +1 is negative feedback (e = r - y); s_j = -1 (e = y - r) is a loop whose
actuator must push the output away from the setpoint to restore it, such as an inverted pendulum
balanced through its base. Without outer loops this is a plain set of PID loops on outputs of d.

For linear design: the PD part is u - offset = -F (d, d') (``feedback_matrix``), and ``closed_loop``
is the matrix of a linear plant x' = A x + B u under the cascade, with an integrator state z' = e
for every loop with ki > 0 (u += ki z), as ``PID`` integrates.
"""
from __future__ import annotations

import numpy as np

from ..errors import ZooError
from .pid import PID


def _matrix(a, shape, name):
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if a.shape != shape:
        raise ZooError(f"PID cascade: {name} has shape {a.shape}; it must be {shape}")
    return a


class PIDCascade:
    """Inner PID loops on outputs C d of a state error, setpoints from outer PD loops (module doc).

    pid: the inner loops (``PID`` of m loops); outputs: C (m x n); signs: s (m,), +1 or -1 (default
    +1); outer: C_o (k x n) or None; outer_kp, outer_kd: P, D (m x k); output_map: (nu x m), default
    identity; offset: (nu,) added to the output (a feed-forward); limits: (nu,) > 0 or None.
    """

    def __init__(self, pid: PID, outputs, signs=None, outer=None, outer_kp=None, outer_kd=None,
                 output_map=None, offset=None, limits=None):
        self.pid = pid
        m = pid.n
        self.C = np.atleast_2d(np.asarray(outputs, dtype=float))
        if self.C.shape[0] != m:
            raise ZooError(f"PID cascade: outputs has {self.C.shape[0]} rows; the PID has {m} loops")
        n = self.C.shape[1]
        self.signs = np.ones(m) if signs is None else _matrix(signs, (1, m), "signs")[0]
        if not np.all(np.abs(self.signs) == 1.0):
            raise ZooError(f"PID cascade: signs {self.signs.tolist()} not allowed; each must be +1 or -1")
        if outer is None:
            self.Co, self.P, self.D = np.zeros((0, n)), np.zeros((m, 0)), np.zeros((m, 0))
        else:
            self.Co = np.atleast_2d(np.asarray(outer, dtype=float))
            k = self.Co.shape[0]
            self.Co = _matrix(self.Co, (k, n), "outer")
            self.P = _matrix(np.zeros((m, k)) if outer_kp is None else outer_kp, (m, k), "outer_kp")
            self.D = _matrix(np.zeros((m, k)) if outer_kd is None else outer_kd, (m, k), "outer_kd")
        self.M = np.eye(m) if output_map is None else np.atleast_2d(np.asarray(output_map, dtype=float))
        if self.M.shape[1] != m:
            raise ZooError(f"PID cascade: output_map has {self.M.shape[1]} columns; the PID has {m} loops")
        nu = self.M.shape[0]
        self.offset = np.zeros(nu) if offset is None else _matrix(offset, (1, nu), "offset")[0]
        self.limits = None if limits is None else _matrix(limits, (1, nu), "limits")[0]

    def reset(self):
        self.pid.reset()

    def errors(self, d, d_rate):
        """(e, e') of the inner loops for the state error d and its rate d' (n,)."""
        d, d_rate = np.asarray(d, dtype=float), np.asarray(d_rate, dtype=float)
        y_o, y_o_rate = self.Co @ d, self.Co @ d_rate
        r = -(self.P @ y_o + self.D @ y_o_rate)
        r_rate = -(self.P @ y_o_rate)
        return self.signs * (r - self.C @ d), self.signs * (r_rate - self.C @ d_rate)

    def step(self, t, d, d_rate) -> np.ndarray:
        """The output u at sample time t [s] (one call per control sample, as ``PID.step``)."""
        e, e_rate = self.errors(d, d_rate)
        u = self.M @ self.pid.step(t, e, e_rate) + self.offset
        return u if self.limits is None else np.clip(u, -self.limits, self.limits)

    def _error_rows(self):
        """E (m x 2n) with (e at zero setpoint offsets) = E (d, d'): the loops' errors are linear."""
        G = self.C + self.P @ self.Co
        return -self.signs[:, None] * np.hstack([G, self.D @ self.Co])

    def feedback_matrix(self) -> np.ndarray:
        """F (nu x 2n) of the PD part, u - offset = -F (d, d') (no integral, no saturation)."""
        G = self.C + self.P @ self.Co
        S = self.signs[:, None]
        Kp, Kd = self.pid.kp[:, None], self.pid.kd[:, None]
        return self.M @ np.hstack([Kp * S * G, Kp * S * (self.D @ self.Co) + Kd * S * G])

    def closed_loop(self, A, B) -> np.ndarray:
        """The closed-loop matrix of x' = A x + B u, x = (d, d') (2n), under the unsaturated cascade,
        with one integrator state per loop with ki > 0 appended to x."""
        A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
        Acl = A - B @ self.feedback_matrix()
        loops = np.flatnonzero(self.pid.ki > 0)
        if loops.size == 0:
            return Acl
        n, k = Acl.shape[0], loops.size
        out = np.zeros((n + k, n + k))
        out[:n, :n] = Acl
        out[:n, n:] = (B @ self.M[:, loops]) * self.pid.ki[loops]
        out[n:, :n] = self._error_rows()[loops]
        return out
