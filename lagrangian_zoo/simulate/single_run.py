"""What one trajectory's run (``simulate``) holds while it integrates: the state, the record, the
held input, and the right-hand side in the chart of a step's start."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import kernel
from .divergence import MAX_SPEED, Stop, offending
from ..errors import StateError
from ..joints import needs_chart_jacobian
from .recording import Record


class ChartRHS:
    """Right-hand side in the chart at q_a: y = (delta, v, W_in, W_fr, W_ext), dy/dt; the Python
    plant (``Plant.evaluate``), or the compiled kernel's right-hand side when ``compiled`` is given
    (kernel.Model.rhs, one ctypes call per evaluation)."""

    def __init__(self, plant, compiled=None):
        self.plant = plant
        self.model = plant.model
        self.nv = plant.nv
        self.chart_jac = needs_chart_jacobian(plant.model)
        self.compiled = compiled
        if compiled is not None:
            self.desc = kernel.describe(plant)
            damping, coulomb, self.v_eps = kernel.friction_arrays(plant)
            self.damping, self.coulomb = damping[None], None if coulomb is None else coulomb[None]

    def evaluate(self, q, v, u, t):
        """(a, p_in, p_fr, p_ext): ``Plant.evaluate``, in C++ when compiled."""
        if self.compiled is None:
            return self.plant.evaluate(q, v, u, t)
        pm = np.concatenate(self.plant.prescribed.motion(t)) if self.desc.prescribed else None
        A, P, _ = self.compiled.rhs(q, v, t, self.plant.B @ u, self.damping, self.coulomb, self.v_eps,
                                    desc=self.desc, pm=pm)
        return A[0], P[0, 0], P[0, 1], P[0, 2]

    def __call__(self, t, y, q_a, u_fn, mode=None):
        nv = self.nv
        delta, v = y[:nv], y[nv:2 * nv]
        q = pin.integrate(self.model, q_a, delta)
        u = u_fn(t, q, v)
        a, p_in, p_fr, p_ext = self.plant.evaluate(q, v, u, t, mode) if mode is not None else \
            self.evaluate(q, v, u, t)
        if self.chart_jac:
            Jint = pin.dIntegrate(self.model, q_a, delta, pin.ArgumentPosition.ARG1)
            ddelta = np.linalg.solve(Jint, v)
        else:
            ddelta = v
        return np.concatenate([ddelta, a, (p_in, p_fr, p_ext)])

    def rows(self, u_fn):
        """The same right-hand side on a batch of one row: rate(t, Y (1, n), Q (1, nq)) -> (1, n), the
        form the shared integrator step (``integrators.rk4``) takes."""
        return lambda t, Y, Q: self(t, Y[0], Q[0], u_fn)[None]


class SingleRun:
    """One trajectory's run: ``state`` (q, v, W, t, step), ``record`` (the samples), the input
    object and its held value (``u_held``, refreshed at each input segment by ``hold``)."""

    def __init__(self, plant, q0, v0, inputs, n_samples, box):
        self.plant, self.inputs = plant, inputs
        self.record = box["record"] = Record(n_samples, plant.nq, plant.nv, plant.nu)
        self.state = box["state"] = {"q": q0.copy(), "v": v0.copy(), "W": np.zeros(3)}
        self.u_held = None

    def u_of(self, t, q, v):
        """The input at (t, q, v), checked; a non-finite input of a diverged state is divergence."""
        u = self.inputs(t, q, v)
        try:
            return self.plant.check_input(u)
        except StateError:
            if np.all(np.isfinite(q)) and np.all(np.isfinite(v)) and np.max(np.abs(v)) < MAX_SPEED:
                raise
            names, shown = offending(self.plant.model, np.zeros(self.plant.nv), v)
            raise Stop(t, f"the inputs are not finite; {shown}", names) from None

    def current_u(self, t, q, v):
        """The held input, or the continuous law's value at this stage."""
        return self.u_held if self.inputs.hold else self.u_of(t, q, v)

    def hold(self, t):
        """Evaluate the held input at the start of a new input segment."""
        self.u_held = self.u_of(t, self.state["q"], self.state["v"])

    def push(self, t, q, v, W):
        self.record.push(t, q, v, self.current_u(t, q, v), W)
