"""Per-actuator input limits: |u_k| <= limit_k, each limit > 0 (N m or N, the actuator's unit)."""
from __future__ import annotations

import numpy as np

from ..errors import ZooError


def check_limits(limits, nu: int) -> np.ndarray:
    """limits as a vector of nu positive numbers (a scalar applies to every actuator)."""
    try:
        lim = np.asarray(limits, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ZooError(f"input limits must be numbers, got {limits!r}") from None
    if lim.size == 1 and nu != 1:
        lim = np.full(nu, lim[0])
    if lim.size != nu:
        raise ZooError(f"input limits have {lim.size} entries; this mechanism has {nu} actuators")
    bad = [float(x) for x in lim if not (np.isfinite(x) and x > 0)]
    if bad:
        raise ZooError(f"input limit(s) {bad} not allowed; each actuator's limit must be a finite number > 0")
    return lim


def saturate(u, limits) -> np.ndarray:
    """Clip each u_k to [-limit_k, limit_k]; limits None: no clipping."""
    u = np.asarray(u, dtype=float)
    return u if limits is None else np.clip(u, -limits, limits)


class Saturated:
    """Wrap any controller: u = clip(controller(t, q, v), -limits, limits)."""

    def __init__(self, controller, limits, nu: int):
        self.controller, self.limits = controller, check_limits(limits, nu)

    def __call__(self, t, q, v):
        return saturate(self.controller(t, q, v), self.limits)

    def reset(self):
        if hasattr(self.controller, "reset"):
            self.controller.reset()
