"""Inputs acting on a whole batch (``simulate_batch``): a law or a digital controller on (B, ...)
arrays, a schedule broadcast to every row, or one single-trajectory input object per row."""
from __future__ import annotations

import copy

import numpy as np

from ..errors import StateError, ZooError
from ..inputs import Constant, Continuous, PiecewiseConstant, as_inputs
from ..integrators.timegrid import TIME_EPS


class BatchContinuous(Continuous):
    """A continuous-time law on the whole batch: ``law(t, Q (B, nq), V (B, nv)) -> (B, nu)``,
    evaluated at every stage (``inputs.Continuous`` on arrays of rows)."""
    batched = True


class BatchZeroOrderHold(BatchContinuous):
    """A digital controller on the whole batch, run every ``period`` s and held (its state, if any,
    advances once per sample): ``controller(t, Q, V) -> (B, nu)``."""
    hold = True

    def __init__(self, controller, period: float):
        from ..inputs import ZeroOrderHold
        self._zoh = ZeroOrderHold(controller, period)   # the same sample times as a single ZOH
        super().__init__(controller)

    def breakpoints(self, t0, t1):
        return self._zoh.breakpoints(t0, t1)


class _Broadcast:
    """A state-independent schedule (Constant, PiecewiseConstant) evaluated once for all rows."""
    batched = True

    def __init__(self, single, B):
        self.single, self.B, self.hold = single, B, single.hold

    def breakpoints(self, t0, t1):
        return self.single.breakpoints(t0, t1)

    def __call__(self, t, Q, V):
        return np.broadcast_to(np.asarray(self.single(t), dtype=float), (self.B, self.single.nu))

    def reset(self):
        self.single.reset()


class PerTrajectory:
    """One single-trajectory input object per row (schedules with their own switch times,
    stateful controllers). Rows are evaluated one by one (Python per row). With ``hold``, row i
    is re-evaluated only at its own breakpoints, so a batch whose rows switch at different times
    steps at the union of the times but holds each row exactly as ``simulate`` would."""
    batched = True

    def __init__(self, items, nu):
        self.items = [as_inputs(x, nu) for x in items]
        holds = {bool(x.hold) for x in self.items}
        if len(holds) > 1:
            raise ZooError("a batch cannot mix held inputs (schedules, ZeroOrderHold) with continuous laws; "
                           "run them as separate batches")
        self.hold = holds.pop()
        self.nu = nu
        self._own = None
        self._held = None

    def breakpoints(self, t0, t1):
        self._own = [np.array(sorted(x.breakpoints(t0, t1)), dtype=float) for x in self.items]
        return sorted({float(b) for own in self._own for b in own})

    def reset(self):
        for x in self.items:
            if hasattr(x, "reset"):
                x.reset()
        self._held = None

    def _is_own_break(self, i, t):
        own = self._own[i] if self._own is not None else np.zeros(0)
        k = np.searchsorted(own, t - TIME_EPS)
        return k < own.size and abs(own[k] - t) <= TIME_EPS

    def __call__(self, t, Q, V):
        if not self.hold or self._held is None:
            out = np.array([np.asarray(x(t, q, v), dtype=float).reshape(-1) for x, q, v in zip(self.items, Q, V)])
            if self.hold:
                self._held = out
            return out
        for i, x in enumerate(self.items):
            if self._is_own_break(i, t):
                self._held[i] = np.asarray(x(t, Q[i], V[i]), dtype=float).reshape(-1)
        return self._held.copy()


def as_batch_inputs(inputs, B: int, nu: int):
    """None, a batched input object, a Constant/PiecewiseConstant (broadcast), a sequence of B
    single-trajectory inputs, a (B, nu) or (nu,) array of constants, or a single stateful input
    (ZeroOrderHold, Continuous: copied once per row, so each row keeps its own controller state)."""
    if getattr(inputs, "batched", False):
        return inputs
    if inputs is None or isinstance(inputs, (Constant, PiecewiseConstant)):
        return _Broadcast(as_inputs(inputs, nu), B)
    if isinstance(inputs, (list, tuple)):
        if len(inputs) != B:
            raise ZooError(f"inputs: a list of {len(inputs)} input objects for a batch of {B} trajectories; "
                           f"give one per trajectory")
        return PerTrajectory(inputs, nu)
    if hasattr(inputs, "breakpoints") and hasattr(inputs, "hold"):
        return PerTrajectory([copy.deepcopy(inputs) for _ in range(B)], nu)
    if callable(inputs):
        return BatchContinuous(inputs)
    try:
        arr = np.asarray(inputs, dtype=float)
    except (TypeError, ValueError):
        raise ZooError(f"inputs must be None, a batched input, a list of {B} inputs or an array of constants; "
                       f"got {inputs!r}") from None
    if arr.shape == (nu,):
        return _Broadcast(Constant(arr), B)
    if arr.shape == (B, nu):
        return PerTrajectory([Constant(row) for row in arr], nu)
    raise StateError(f"constant inputs have shape {arr.shape}; expected ({nu},) or ({B}, {nu})")
