"""Studies: the linear critical speed (hunting) and the frequency of the hunting mode.

The machinery is generic (``lagrangian_zoo.modes``: static equilibrium, linearisation, stability
sweep, bisection on the sign of the largest real part of the eigenvalues); this file declares what
it needs, ``CRITICAL_SPEED`` (``SPEC.extras["critical_speed"]``, read by `lagrangian-zoo
critical-speed`), and evaluates the two numbers the model card quotes.
"""
from __future__ import annotations

import math

import numpy as np

# the speed and conicity parameters, and the default speed range [m/s] of the sweep (30 points)
CRITICAL_SPEED = {"speed": "V", "conicity": "lam", "range": (5.0, 150.0)}


def critical_speed(mech, speeds=None):
    """(critical speed [m/s] or None, sweep rows): where the least-damped eigenvalue of the
    linearisation about the static equilibrium crosses the imaginary axis, bisected on the grid
    ``speeds`` [m/s] (default: 30 speeds over ``CRITICAL_SPEED["range"]``, as the command line)."""
    from ...modes import critical_value   # imported here: modes loads scipy, the registry need not
    if speeds is None:
        speeds = np.linspace(*CRITICAL_SPEED["range"], 30)
    return critical_value(mech, CRITICAL_SPEED["speed"], speeds)


def hunting_frequency(mech, speed: float) -> float:
    """Frequency [Hz] of the least-damped mode (largest real part) of the linearisation at ``speed``
    [m/s]: near and above the critical speed, the hunting of the wheelsets."""
    from ...modes import stability_sweep
    s = stability_sweep(mech, CRITICAL_SPEED["speed"], [speed])[0]["eigenvalues"]
    return float(abs(s[np.argmax(s.real)].imag) / (2 * math.pi))
