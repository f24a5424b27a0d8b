"""Reference trajectories for tracking controllers: smooth point-to-point moves in time.

``min_jerk`` is the move of least integrated squared jerk between two rests (Flash and Hogan, "The
coordination of arm movements", J. Neuroscience 5(7), 1985): with s = (t - t0) / (t1 - t0),
x = x0 + (x1 - x0) (10 s^3 - 15 s^4 + 6 s^5), whose rate and acceleration vanish at both ends.
"""
from __future__ import annotations


def min_jerk(t, t0, t1, x0, x1):
    """(x, x') at time t [s] of a minimum-jerk move from x0 at t0 to x1 at t1 (held at x0 before t0
    and at x1 after t1, at rest); x in any unit, x' in that unit per second."""
    if t <= t0:
        return x0, 0.0
    if t >= t1:
        return x1, 0.0
    T = t1 - t0
    s = (t - t0) / T
    return (x0 + (x1 - x0) * (10 * s**3 - 15 * s**4 + 6 * s**5),
            (x1 - x0) * (30 * s**2 - 60 * s**3 + 30 * s**4) / T)
