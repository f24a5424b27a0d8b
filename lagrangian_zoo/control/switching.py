"""Composition: one controller until the state enters a region, then another (e.g. swing-up, then
LQR near upright), with hysteresis so that it does not chatter on the region's edge.

The mode is state: run a ``Switching`` controller under ``inputs.ZeroOrderHold`` so the mode is
decided once per control sample (``reset`` returns to the first controller).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..errors import ZooError


class NearEquilibrium:
    """Region test: |dq_k| <= angle_k and |v_k| <= rate_k for the listed velocity indices, with
    dq = pin.difference(q_eq, q). Unlisted coordinates are not tested."""

    def __init__(self, model, q_eq, indices, angle, rate=np.inf):
        self.model, self.q_eq = model, np.asarray(q_eq, dtype=float).copy()
        self.indices = np.atleast_1d(np.asarray(indices, dtype=int))
        self.angle = np.broadcast_to(np.asarray(angle, dtype=float), self.indices.shape)
        self.rate = np.broadcast_to(np.asarray(rate, dtype=float), self.indices.shape)
        if np.any(np.isnan(self.angle)) or np.any(self.angle <= 0) or np.any(self.rate <= 0):
            raise ZooError("region sizes (angle, rate) must be > 0")

    def __call__(self, q, v) -> bool:
        dq = pin.difference(self.model, self.q_eq, q)[self.indices]
        return bool(np.all(np.abs(dq) <= self.angle) and np.all(np.abs(v[self.indices]) <= self.rate))


class Outside:
    """The complement of a region: True when ``region(q, v)`` is False."""

    def __init__(self, region):
        self.region = region

    def __call__(self, q, v) -> bool:
        return not self.region(q, v)


class Switching:
    """u = first(t, q, v) until engage(q, v), then second(t, q, v) until release(q, v), and back.

    release defaults to never: once caught, stay. ``mode`` is "first" or "second"; ``switch_times``
    records when the mode changed [s].
    """

    def __init__(self, first, second, engage, release=None):
        self.first, self.second, self.engage, self.release = first, second, engage, release
        self.reset()

    def reset(self):
        self.mode = "first"
        self.switch_times = []
        for c in (self.first, self.second):
            if hasattr(c, "reset"):
                c.reset()

    def __call__(self, t, q, v):
        if self.mode == "first" and self.engage(q, v):
            self.mode = "second"
            self.switch_times.append(float(t))
        elif self.mode == "second" and self.release is not None and self.release(q, v):
            self.mode = "first"
            self.switch_times.append(float(t))
        return (self.second if self.mode == "second" else self.first)(t, q, v)
