"""Independent reference integrator for the tests: a plainly written fixed-step RK4 on the plant's
configuration manifold, used only by tests (never by the library).

Why it is independent of the production integrators (``simulate``'s loop, the batch engine, the
compiled kernel): it is written once here, in the most direct form, with none of their machinery
(no segments, no chunking, no recorder, no compiled code): each stage maps the chart coordinate
delta to q = pin.integrate(q_a, delta), asks ``Plant.evaluate`` for the acceleration and the three
powers, and solves the chart Jacobian of ``pin.dIntegrate`` with numpy. The Butcher tableau is the
textbook one, spelled out below, so a change of a stage weight in production code shows up as a
difference against it.

The right-hand side is the Python plant (``Plant.evaluate``): for a compiled kernel that is an
independent implementation of the same physics in another language; a test that checks the Python
plant itself must compare it with something else (a hand derivation, sympy, MuJoCo).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

# classical RK4 (Kutta 1901): c = (0, 1/2, 1/2, 1), b = (1/6, 1/3, 1/3, 1/6)
C = (0.0, 0.5, 0.5, 1.0)
B = (1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0)


def _rate(plant, q_a, delta, v, u, t):
    """d/dt of (delta, v, W_in, W_fr, W_ext) in the chart at q_a."""
    q = pin.integrate(plant.model, q_a, delta)
    a, p_in, p_fr, p_ext = plant.evaluate(q, v, u, t)
    J = pin.dIntegrate(plant.model, q_a, delta, pin.ArgumentPosition.ARG1)
    return np.linalg.solve(np.atleast_2d(J), v), np.asarray(a), np.array([p_in, p_fr, p_ext])


def rk4_step(plant, q, v, u, t, h, law=None):
    """One RK4 step of size h [s] from (q, v) with the input u held: (q1, v1, work increments (3,)).
    law(t, q, v) -> u: a continuous-time input instead, evaluated at every stage's state.

    The last stage is evaluated just inside the step (at the float below t + h), as the library does,
    so an element that switches exactly at t + h does not act on this step."""
    nv = plant.nv
    ks = []
    for i in range(4):
        if i == 0:
            d, w = np.zeros(nv), v
        else:
            dd, dv, _ = ks[-1]
            d, w = C[i] * h * dd, v + C[i] * h * dv
        ti = t + C[i] * h if i < 3 else np.nextafter(t + h, t)
        ui = u if law is None else np.asarray(law(ti, pin.integrate(plant.model, q, d), w), dtype=float).reshape(-1)
        ks.append(_rate(plant, q, d, w, ui, ti))
    delta = h * sum(b * k[0] for b, k in zip(B, ks))
    v1 = v + h * sum(b * k[1] for b, k in zip(B, ks))
    dW = h * sum(b * k[2] for b, k in zip(B, ks))
    return pin.integrate(plant.model, q, delta), v1, dW


def rk4_run(plant, q0, v0, t_final, dt, u_of=None, hold=None, continuous=False):
    """Fixed-step RK4 from (q0, v0) over n = round(t_final / dt) steps.

    u_of(t, q, v) -> u: the input, evaluated once at each step's start and held over it when
    ``hold`` is None; with ``hold`` (a period [s], a multiple of dt) it is re-evaluated only at
    multiples of the period (a zero-order-hold controller); with ``continuous`` at every stage
    (a continuous-time law; the recorded u is its value at the samples). None: zero input.
    Returns dict t, q, v, u, W (n + 1 samples; W the cumulative work integrals (in, friction, external))."""
    n = int(round(t_final / dt))
    q, v = np.array(q0, dtype=float), np.array(v0, dtype=float)
    W = np.zeros(3)
    every = 1 if hold is None else int(round(hold / dt))
    out = {k: [] for k in ("t", "q", "v", "u", "W")}
    u = np.zeros(plant.nu)
    for k in range(n + 1):
        t = k * dt
        if u_of is not None and k % every == 0:
            u = np.asarray(u_of(t, q, v), dtype=float).reshape(-1)
        for key, val in zip(("t", "q", "v", "u", "W"), (t, q, v, u, W)):
            out[key].append(np.copy(val))
        if k == n:
            break
        q, v, dW = rk4_step(plant, q, v, u, t, dt, law=u_of if continuous else None)
        W = W + dW
    return {k: np.array(x) for k, x in out.items()}
