"""One classical RK4 step in the chart of the step's start: the Runge-Kutta-Munthe-Kaas step of
``simulate`` and ``batch`` (the compiled kernel, ``kernel/rk4_kernel.cpp``, is the same step in C++).

The state of B rows is (Q (B, nq), V (B, nv), W (B, 3): the work integrals). The step integrates
Y = (delta, V, W) with delta in R^nv the chart coordinate, q = integrate(Q, delta), from delta = 0;
``rate(t, Y)`` is the right-hand side dY/dt in that chart (d(delta)/dt = Jint^-1 v). The step's end
is mapped back with the manifold's integrate (pin.integrate, or its batched form), never q + v dt.
A single trajectory is a batch of one row.
"""
from __future__ import annotations

import numpy as np

def rk4_step(rate, t, Y, h):
    """Y after one RK4 step of size h [s] from (t, Y). The last stage is evaluated at the float just
    below t + h (the step's end seen from inside it): a force element that switches at t + h (a push
    starting at a breakpoint) must not act on the step before it."""
    # classical RK4 (Kutta 1901): c = (0, 1/2, 1/2, 1), b = (1, 2, 2, 1) / 6
    k1 = rate(t, Y)
    k2 = rate(t + h / 2, Y + h / 2 * k1)
    k3 = rate(t + h / 2, Y + h / 2 * k2)
    k4 = rate(np.nextafter(t + h, t), Y + h * k3)
    return Y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def chart_state(V, W):
    """Y = (delta = 0, V, W) at the step's start, rows (B, 2 nv + 3)."""
    return np.concatenate([np.zeros_like(V), V, W], axis=-1)


def manifold_step(rate, integrate, t, h, Q, V, W):
    """One RK-Munthe-Kaas step of B rows: (Q1, V1, W1, Y1). rate(t, Y, Q) is dY/dt in the chart at Q;
    integrate(Q, delta) the manifold's exponential map. Y1 is the chart state at the step's end, for the
    caller's divergence test (Q1 of a non-finite Y1 is not meaningful)."""
    nv = V.shape[-1]
    Y1 = rk4_step(lambda tt, yy: rate(tt, yy, Q), t, chart_state(V, W), h)
    return integrate(Q, Y1[..., :nv]), Y1[..., nv:2 * nv], Y1[..., 2 * nv:], Y1
