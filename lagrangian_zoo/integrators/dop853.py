"""The adaptive integrator of ``simulate`` and ``batch``: scipy's DOP853 (Dormand-Prince 8(5,3),
Hairer's coefficients) driving our right-hand side, on B rows at once.

B rows are integrated as one flat vector with a **batched error norm**: each row's error norm is
scipy's own, and a step is accepted when the largest of them is < 1 (every row meets rtol/atol, at
the cost of the hardest row's steps). For one row this is scipy's DOP853 unchanged, so a single
trajectory is a batch of one. Events, dense output and the step-size controller are scipy's
(``solve_ivp``). A chart restart (Munthe-Kaas) is a terminal event: ``leave_chart_event``.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import DOP853, solve_ivp

# [rad] the adaptive integrator restarts its chart when max|delta_i| exceeds this: well inside the
# radius pi where the exponential map of SO(3) stops being one-to-one
CHART_RADIUS = 1.0


class RowwiseDOP853(DOP853):
    """DOP853 on ``rows`` equal-length rows flattened into one vector: the error norm is the largest
    row's (scipy's norm of each row). rows = 1 is scipy's DOP853 itself."""
    rows = 1

    def _estimate_error_norm(self, K, h, scale):
        if self.rows == 1:
            return super()._estimate_error_norm(K, h, scale)
        err5 = (np.dot(K.T, self.E5) / scale).reshape(self.rows, -1)
        err3 = (np.dot(K.T, self.E3) / scale).reshape(self.rows, -1)
        e5, e3 = np.sum(err5 * err5, axis=1), np.sum(err3 * err3, axis=1)
        denom = e5 + 0.01 * e3
        norms = np.where(denom > 0, np.abs(h) * e5 / np.sqrt(np.where(denom > 0, denom, 1.0) * err5.shape[1]), 0.0)
        norms = np.where(np.isfinite(norms), norms, np.inf)     # a non-finite row: reject the step
        return float(norms.max())


def _solver(rows: int):
    """The DOP853 class for ``rows`` rows (solve_ivp takes a class, not an instance)."""
    if rows == 1:
        return RowwiseDOP853
    return type(f"RowwiseDOP853x{rows}", (RowwiseDOP853,), {"rows": rows})


def initial_step(fun, t0, y0, t_bound, max_step, rtol, atol):
    """scipy's select_initial_step (order 7) for rows y0 (B, n), batched: the smallest row's step."""
    def rms(x):
        return np.sqrt(np.mean(x * x, axis=1))
    f0 = fun(t0, y0)
    interval = abs(t_bound - t0)
    scale = atol + np.abs(y0) * rtol
    d0, d1 = rms(y0 / scale), rms(f0 / scale)
    h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / np.where(d1 > 0, d1, 1.0))
    h0c = min(float(h0.min()), interval)
    f1 = fun(t0 + h0c, y0 + h0c * f0)
    d2 = rms((f1 - f0) / scale) / h0c
    both_small = (d1 <= 1e-15) & (d2 <= 1e-15)
    h1 = np.where(both_small, max(1e-6, h0c * 1e-3), (0.01 / np.maximum(np.maximum(d1, d2), 1e-300)) ** (1 / 8))
    return float(min(100 * h0c, h1.min(), interval, max_step))


def leave_chart_event(nv: int, rows: int = 1):
    """Terminal event: some row's chart coordinate |delta_i| reaches CHART_RADIUS (restart the chart)."""
    def leave_chart(tt, yy):
        return CHART_RADIUS - np.max(np.abs(yy.reshape(rows, -1)[:, :nv]))
    leave_chart.terminal = True
    return leave_chart


def solve_segment(fun, t0, t1, y0, rtol, atol, max_step, rows=1, events=None, dense=True, t_eval=None,
                  first_step=None):
    """Integrate dy/dt = fun(t, y) (flat y of ``rows`` rows) from t0 to t1 with DOP853 (``solve_ivp``'s
    result). Stages at t1 are evaluated at the float just below it (the segment's left limit: a force
    element or input that switches at t1 belongs to the next segment), as the RK4 step does."""
    inside = np.nextafter(t1, t0)
    options = {} if first_step is None else {"first_step": first_step}
    return solve_ivp(lambda tt, yy: fun(min(tt, inside), yy), (t0, t1), y0, method=_solver(rows), rtol=rtol,
                     atol=atol, dense_output=dense, events=events or None, max_step=max_step, t_eval=t_eval,
                     **options)
