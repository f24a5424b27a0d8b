"""Wheel-rail contact: Hertz's normal contact, Kalker's linear creep, the contact force element.

The element ``WheelRailContact`` maps its forces to generalised forces by virtual work (Q = J^T F
with the contact frame's Pinocchio Jacobian); ``RaisedCosine`` is a vertical rail irregularity.
The parameters that use these laws (k_hertz, f11, f22) are in ``model.PARAMETERS``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ...errors import ZooError
from ...forces import _frame_id, _frame_jacobian


def hertz_ellipse(N: float, A: float, B: float, E: float, nu: float) -> dict:
    """Hertz contact of two bodies of the same steel under normal load N [N].

    A, B: relative curvatures [1/m] along x (rolling) and y, A = (1/R1x + 1/R2x)/2 etc.
    Returns the semi-axes a (along x), b (along y) [m], the approach delta [m] and the maximum
    pressure p0 [Pa]. Johnson (1985), eqs. 3.67-3.69 with E* = E / (2 (1 - nu^2)):
      B/A = ((a/b)^2 E(e) - K(e)) / (K(e) - E(e)) (a > b when A < B), e^2 = 1 - (b/a)^2,
      N = 2/3 pi p0 a b,  A = p0 b (K - E) / (E* e^2 a^2),  delta = p0 b K(e) / E*.
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipk

    if not (N > 0 and A > 0 and B > 0):
        raise ZooError(f"Hertz contact needs a load N > 0 and curvatures A, B > 0 (got {N}, {A}, {B})")
    Es = E / (2 * (1 - nu ** 2))
    swap = A > B
    A1, B1 = (B, A) if swap else (A, B)          # A1 <= B1: the semi-axis a lies along A1's direction
    ratio = B1 / A1

    def f(m):  # m = e^2
        K, Ee = ellipk(m), ellipe(m)
        return ((1 / (1 - m)) * Ee - K) / (K - Ee) - ratio

    m = 0.0 if ratio - 1 < 1e-12 else brentq(f, 1e-12, 1 - 1e-15, xtol=1e-15)
    K, Ee = ellipk(m), ellipe(m)
    km = math.pi / 4 if m == 0 else (K - Ee) / m
    a = (3 * N * km / (2 * math.pi * Es * A1)) ** (1 / 3)
    b = a * math.sqrt(1 - m)
    p0 = 3 * N / (2 * math.pi * a * b)
    delta = p0 * b * K / Es
    if swap:
        a, b = b, a
    return {"a": a, "b": b, "delta": delta, "p0": p0}


def hertz(p: dict) -> dict:
    """Contact ellipse of the nominal wheel (rolling radius r0, flat across) on the rail head
    (transverse radius R_rail) under the static wheel load N0, and the linearised vertical
    stiffness k = dN/d(delta) = 3 N0 / (2 delta0) (delta ~ N^(2/3))."""
    out = hertz_ellipse(p["N0"], 1 / (2 * p["r0"]), 1 / (2 * p["R_rail"]), p["E"], p["nu"])
    out["k"] = 1.5 * p["N0"] / out["delta"]
    return out


# Kalker (1967), table of the creep coefficients for Poisson's ratio 0.25 against a/b (a: rolling
# direction), as reproduced e.g. in V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle
# Systems, Academic Press 1984, table 5.1 (circle, a/b = 1: C11 = 4.12, C22 = 3.67).
KALKER_AB = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.11, 1.25, 1.43, 1.67, 2.0, 2.5, 3.33, 5.0, 10.0)
KALKER_C11 = (3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12, 4.22, 4.36, 4.54, 4.78, 5.10,
              5.57, 6.34, 7.78, 11.7)
KALKER_C22 = (2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67, 3.81, 3.99, 4.21, 4.50, 4.90,
              5.48, 6.40, 8.14, 12.8)


def kalker(p: dict) -> dict:
    """Kalker's linear creep coefficients f11 = G a b C11, f22 = G a b C22 [N], G = E / (2 (1 + nu)),
    C interpolated linearly in a/b in the table above."""
    h = hertz(p)
    ab = h["a"] / h["b"]
    if not KALKER_AB[0] <= ab <= KALKER_AB[-1]:
        raise ZooError(f"contact ellipse a/b = {ab:.3g} is outside Kalker's table (0.1 to 10)")
    G = p["E"] / (2 * (1 + p["nu"]))
    c11, c22 = np.interp(ab, KALKER_AB, KALKER_C11), np.interp(ab, KALKER_AB, KALKER_C22)
    gab = G * h["a"] * h["b"]
    return {"f11": gab * c11, "f22": gab * c22, "C11": float(c11), "C22": float(c22), "a_over_b": ab, **h}


@dataclass
class WheelRailContact:
    """Forces at one wheel's nominal contact point (a frame fixed to the wheelset), world axes.

    Normal (vertical) F_Z = kc (z_rail - z) [N]: a linearised Hertz spring, bilateral (the wheel
    never lifts in these scenarios; F_Z > 0 is checked by the tests), no contact damping.
    Tangential: Kalker's linear creep, F_X = -f11 xi_x, F_Y = -f22 xi_y with the creepages
    xi = (slip velocity of the wheel over the rail) / V: the contact point's velocity in the
    track frame, plus V (the rail runs backwards past the track frame at V), minus the wheel's
    rolling velocity V r / r0 along the wheelset's heading; the rolling radius r = r0 + side lam
    (y - y_nominal) (side +1 left, -1 right; equivalent conicity lam). Linearised this is Wickens'
    model: xi_x = x'/V -+ lam y / r0, xi_y = y'/V - psi. Spin creep and the gravitational
    stiffness of the wheel profile are neglected. V = 0: no creep forces (standing vehicle).

    track: None (flat, level rails: the normal spring stores energy V = kc pen^2 / 2), or a
    function z_rail(X) [m] of the distance X along the ground (X = x + V t): then the rail does
    work and the whole force counts as external (stores_energy False).
    Q = J^T F with the contact frame's Pinocchio Jacobian (virtual work).
    """
    frame: str
    side: float
    y_nominal: float
    kc: float
    f11: float
    f22: float
    speed: float
    conicity: float
    r0: float
    track: Callable | None = None

    @property
    def stores_energy(self):
        return self.track is None

    def bind(self, model):
        self._f = _frame_id(model, self.frame)
        return self

    def forces(self, model, data, v, t):
        """(F (3,) world axes [N], linear Jacobian (3 x nv)); kinematics must be current."""
        M = data.oMf[self._f]
        p = M.translation
        J = _frame_jacobian(model, data, self._f)[:3]
        z_rail = 0.0 if self.track is None else float(self.track(p[0] + self.speed * t))
        F = np.array([0.0, 0.0, self.kc * (z_rail - p[2])])
        if self.speed > 0:
            r = self.r0 + self.side * self.conicity * (p[1] - self.y_nominal)
            slip = J @ v + np.array([self.speed, 0.0, 0.0]) - self.speed * (r / self.r0) * M.rotation[:, 0]
            F[0] = -self.f11 * slip[0] / self.speed
            F[1] = -self.f22 * slip[1] / self.speed
        return F, J

    def generalized_forces(self, model, data, q, v, t):
        F, J = self.forces(model, data, v, t)
        return J.T @ F, J.T @ np.array([0.0, 0.0, F[2]])

    def generalized_force(self, model, data, q, v, t):
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        if self.track is not None:
            return 0.0
        return 0.5 * self.kc * data.oMf[self._f].translation[2] ** 2

    def kernel_item(self, model):
        """The compiled kernel's description (lagrangian_zoo.kernel.elements): kind "rail_contact",
        ints (parent joint, rail profile), doubles (side, y_nominal, kc, f11, f22, speed, conicity,
        r0, profile h, L, X0, frame placement). Flat rails and RaisedCosine profiles only."""
        from ...kernel.elements import PROFILES, NotCompiled, frame_item
        if self.track is None:
            profile, shape = PROFILES[None], [0.0, 1.0, 0.0]
        elif isinstance(self.track, RaisedCosine):
            profile, shape = PROFILES["raised_cosine"], [self.track.h, self.track.L, self.track.X0]
        else:
            raise NotCompiled(f"a WheelRailContact on a rail profile {type(self.track).__name__} (a Python "
                              f"function; the kernel has flat rails and RaisedCosine)")
        joint, placement = frame_item(model, self._f)
        return "rail_contact", [joint, profile], [self.side, self.y_nominal, self.kc, self.f11, self.f22,
                                                  self.speed, self.conicity, self.r0, *shape, *placement]


@dataclass(frozen=True)
class RaisedCosine:
    """A vertical rail irregularity of height h [m] and length L [m] starting at X0 [m] along the
    ground: z = h (1 - cos(2 pi (X - X0) / L)) / 2 on [X0, X0 + L], 0 elsewhere (both rails)."""
    h: float
    L: float
    X0: float

    def __call__(self, X):
        s = (X - self.X0) / self.L
        return 0.5 * self.h * (1 - math.cos(2 * math.pi * s)) if 0.0 <= s <= 1.0 else 0.0

