"""Closed-loop performance measures of sampled trajectories."""
from __future__ import annotations

import numpy as np


def settle_time(t, error, tol: float):
    """First sample time after which |error| < tol until the end; None if it never settles
    (the last sample is outside the band). t: (N,) [s]; error: (N,) in the unit of tol."""
    t, error = np.asarray(t), np.asarray(error)
    bad = np.nonzero(np.abs(error) >= tol)[0]
    if len(bad) == 0:
        return float(t[0])
    return None if bad[-1] + 1 >= len(t) else float(t[bad[-1] + 1])
