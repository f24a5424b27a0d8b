"""Inputs to a simulation: open-loop schedules and controllers, independent of the integrator.

Every input object is called as ``u = inputs(t, q, v)`` and says how it is to be evaluated:
  hold = True:  the value is computed at the start of each segment between ``breakpoints`` and held
                (piecewise-constant schedules; digital controllers under zero-order hold);
  hold = False: evaluated at every integrator stage (a continuous-time control law).
The integrators (``lagrangian_zoo.simulate``) and the batch engine only rely on this protocol.
"""
from __future__ import annotations

import numpy as np

from .errors import StateError, ZooError

# Breakpoints are materialised as a list: a control rate so high that there would be more of them
# than this is refused (it would exhaust memory; no mechanism here needs more than ~1e4 per second).
MAX_BREAKPOINTS = 10_000_000


class PiecewiseConstant:
    """u(t) = values[k] for t in [starts[k], ends[k]), zero (nu,) elsewhere.

    >>> PiecewiseConstant([(0.0, 1.0, [0.15, 0.0]), (1.0, 2.0, [0.0, 0.13])])
    """
    hold = True

    def __init__(self, segments, nu: int | None = None):
        segs = []
        for start, end, value in segments:
            if not (np.isfinite(start) and np.isfinite(end) and end > start):
                raise ZooError(f"input segment [{start}, {end}) must have finite start < end")
            segs.append((float(start), float(end), np.asarray(value, dtype=float).reshape(-1)))
        if not segs and nu is None:
            raise ZooError("an empty schedule needs nu, the number of inputs")
        self.nu = segs[0][2].size if segs else nu
        if any(s[2].size != self.nu for s in segs):
            raise ZooError("every segment of a schedule must have the same number of inputs")
        self.segments = segs

    def breakpoints(self, t0, t1):
        return sorted({t for s in self.segments for t in s[:2] if t0 < t < t1})

    def __call__(self, t, q=None, v=None):
        for start, end, value in self.segments:
            if start <= t < end:
                return value
        return np.zeros(self.nu)

    def reset(self):
        pass


class Constant:
    """u(t) = value for all t."""
    hold = True

    def __init__(self, value):
        self.value = np.asarray(value, dtype=float).reshape(-1)
        self.nu = self.value.size

    def breakpoints(self, t0, t1):
        return []

    def __call__(self, t, q=None, v=None):
        return self.value

    def reset(self):
        pass


class Zero(PiecewiseConstant):
    def __init__(self, nu: int):
        super().__init__([], nu=nu)


class ZeroOrderHold:
    """Run ``controller(t, q, v)`` at a fixed control rate (period in s), holding its output.

    Stateful controllers (PID integrators, swing-up mode switches) must run this way so that their
    state advances once per sample, not once per integrator stage.
    """
    hold = True

    def __init__(self, controller, period: float):
        if not (np.isfinite(period) and period > 0):
            raise ZooError(f"control period {period!r} s is not allowed; it must be > 0")
        self.controller, self.period = controller, float(period)

    def breakpoints(self, t0, t1):
        k0 = int(np.floor(t0 / self.period + 1e-9)) + 1
        k1 = int(np.ceil(t1 / self.period - 1e-9))
        if k1 - k0 > MAX_BREAKPOINTS:
            raise ZooError(f"a control period of {self.period:.3g} s gives {k1 - k0:,} samples in "
                           f"{t1 - t0:g} s, more than {MAX_BREAKPOINTS:,}; lower the control rate")
        return [k * self.period for k in range(k0, k1)]

    def __call__(self, t, q, v):
        return self.controller(t, q, v)

    def reset(self):
        if hasattr(self.controller, "reset"):
            self.controller.reset()


class Continuous:
    """A memoryless continuous-time control law evaluated at every stage."""
    hold = False

    def __init__(self, law):
        self.law = law

    def breakpoints(self, t0, t1):
        return []

    def __call__(self, t, q, v):
        return self.law(t, q, v)

    def reset(self):
        if hasattr(self.law, "reset"):
            self.law.reset()


def as_inputs(inputs, nu: int):
    """Accept what a user is likely to pass: None (zero), an input object of lagrangian_zoo.inputs,
    a constant vector, or a plain function u(t, q, v) (treated as a continuous-time law)."""
    if inputs is None:
        return Zero(nu)
    if hasattr(inputs, "breakpoints") and hasattr(inputs, "hold"):
        return inputs
    if callable(inputs):
        return Continuous(inputs)
    try:
        value = np.asarray(inputs, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ZooError(f"inputs must be None, a vector of {nu} numbers, a function u(t, q, v) or an "
                       f"object of lagrangian_zoo.inputs; got {inputs!r}") from None
    return Constant(value) if value.size == nu else _bad_size(value, nu)


def _bad_size(value, nu):
    raise StateError(f"constant input has {value.size} entries; this plant has {nu} actuated inputs")
