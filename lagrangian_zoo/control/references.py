"""Reference trajectories for tracking controllers: smooth point-to-point moves in time.

``min_jerk`` is the move of least integrated squared jerk between two rests (Flash and Hogan, "The
coordination of arm movements", J. Neuroscience 5(7), 1985): with s = (t - t0) / (t1 - t0),
x = x0 + (x1 - x0) (10 s^3 - 15 s^4 + 6 s^5), whose rate and acceleration vanish at both ends.
"""
from __future__ import annotations


def min_jerk_step(t, t0, t1):
    """(s, s', s'') at time t [s] of the minimum-jerk step from 0 at t0 to 1 at t1 (0 before, 1 after,
    at rest): s dimensionless, s' in 1/s, s'' in 1/s^2."""
    if t <= t0:
        return 0.0, 0.0, 0.0
    if t >= t1:
        return 1.0, 0.0, 0.0
    T = t1 - t0
    x = (t - t0) / T
    return (10 * x ** 3 - 15 * x ** 4 + 6 * x ** 5, (30 * x ** 2 - 60 * x ** 3 + 30 * x ** 4) / T,
            (60 * x - 180 * x ** 2 + 120 * x ** 3) / T ** 2)


def min_jerk(t, t0, t1, x0, x1):
    """(x, x') at time t [s] of a minimum-jerk move from x0 at t0 to x1 at t1 (held at x0 before t0
    and at x1 after t1, at rest); x in any unit, x' in that unit per second."""
    s, sd, _ = min_jerk_step(t, t0, t1)
    return x0 + (x1 - x0) * s, (x1 - x0) * sd
