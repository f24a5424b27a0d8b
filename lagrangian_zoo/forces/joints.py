"""Force elements on joint rates and positions: friction of one joint relative to another
(``RelativeJointFriction``, a bearing's two races) and unilateral end stops at a joint's limits
(``EndStop``)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..joints import joint_slot


@dataclass
class RelativeJointFriction:
    """Bearing friction on the rate of one 1-dof joint relative to another about the same axis:
    w = v_joint - v_reference [rad/s or m/s], tau = ``dynamics.friction_law(w, b, mu, v_eps)``
    [N m or N], applied +tau on ``joint`` and -tau on ``reference`` (action and reaction: the
    bearing's two races, e.g. a wheel and the body its motor and bearing are mounted on, when both
    joints hang from the same parent). b [N m s/rad or N s/m], mu [N m or N], v_eps [rad/s or m/s].
    Its power tau w <= 0 is all dissipated: no stored energy, booked with the elements' power.
    Coulomb: always the regularised law (a Plant's coulomb="exact" covers the URDF joints only)."""
    joint: str
    reference: str
    b: float
    mu: float = 0.0
    v_eps: float | None = None   # None: the Plant's v_eps (the URDF joints' Coulomb width), set by Plant
    stores_energy = False
    is_friction = True    # a Plant built with friction=False leaves it out, as the URDF's friction

    def rest_damping(self, nv: int) -> np.ndarray:
        """d(force)/dv at w = 0, negated (nv x nv): (b + mu / v_eps) (e_a - e_b)(e_a - e_b)^T, for the
        RK4 stiffness bound (dynamics.friction_stiffness)."""
        e = np.zeros(nv)
        e[self._iv], e[self._ir] = 1.0, -1.0
        return (self.b + (self.mu / self.v_eps if self.mu else 0.0)) * np.outer(e, e)

    def bind(self, model):
        self._iv = joint_slot(model, self.joint, purpose="RelativeJointFriction").idx_v
        self._ir = joint_slot(model, self.reference, purpose="RelativeJointFriction").idx_v
        return self

    def torque(self, v) -> float:
        """The law on the relative rate [N m or N]: -b w - mu tanh(w / v_eps) (dynamics.friction_law)."""
        from ..dynamics import friction_law
        w = v[self._iv] - v[self._ir]
        v_eps = 1e-3 if self.v_eps is None else self.v_eps   # unbound use: dynamics.COULOMB_V_EPS
        return float(friction_law(np.array([w]), self.b, self.mu if self.mu else None, v_eps)[0])

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        f = np.zeros(model.nv)
        tau = self.torque(v)
        f[self._iv] += tau
        f[self._ir] -= tau
        return f

    def potential_energy(self, model, data, q) -> float:
        return 0.0



@dataclass
class EndStop:
    """Unilateral spring-damper end stops of one revolute or prismatic joint at its limits.

    Below ``lower`` (penetration d = lower - x > 0) it pushes up with f = max(k d - c x', 0); above
    ``upper`` (d = x - upper > 0) it pushes down with f = -max(k d + c x', 0); between the limits it
    exerts nothing. k [N/m or N m/rad], c [N s/m or N m s/rad]; lower, upper [m or rad] default to
    the URDF's <limit lower upper>. The max(., 0) keeps the stop from pulling the joint back while
    it separates fast (a stop pushes, it never sticks).

    Why a stiff spring-damper and not an impact event: it works unchanged with both integrators,
    with velocity constraints and with the exact stick-slip friction, and its energy is accounted
    continuously: the spring's storage V = k d^2 / 2 is in ``Plant.energy`` (``stores_energy``), the
    damper's loss (and the clipping) is non-conservative power, in the ``work_external`` channel.
    The price is a penetration: static F / k under a load F, about v sqrt(m / k) at an impact at
    speed v (undamped bound). RK4 needs dt sqrt(k / m) < 2.8 for the effective mass m at the joint.
    """
    joint: str
    k: float
    c: float = 0.0
    lower: float | None = None
    upper: float | None = None
    stores_energy = True

    def bind(self, model):
        from ..errors import ModelError
        slot = joint_slot(model, self.joint, purpose="EndStop")
        if slot.is_angle:
            raise ModelError(f"EndStop on {self.joint!r}: a continuous joint has no limits; use a revolute "
                             f"or prismatic joint")
        if not (np.isfinite(self.k) and self.k > 0 and np.isfinite(self.c) and self.c >= 0):
            raise ModelError(f"EndStop on {self.joint!r}: k = {self.k!r} must be > 0 and c = {self.c!r} >= 0")
        self._iq, self._iv = slot.idx_q, slot.idx_v
        self._lo = float(model.lowerPositionLimit[slot.idx_q] if self.lower is None else self.lower)
        self._hi = float(model.upperPositionLimit[slot.idx_q] if self.upper is None else self.upper)
        if not self._lo < self._hi:
            raise ModelError(f"EndStop on {self.joint!r}: lower = {self._lo} must be below upper = {self._hi}")
        return self

    def penetration(self, q) -> float:
        """Signed penetration [m or rad]: > 0 below lower, < 0 above upper, 0 in between."""
        x = q[self._iq]
        return max(self._lo - x, 0.0) - max(x - self._hi, 0.0)

    def generalized_forces(self, model, data, q, v, t):
        """(total, conservative: the spring's alone) [N or N m]."""
        total, conservative = np.zeros(model.nv), np.zeros(model.nv)
        d = self.penetration(q)
        if d > 0:
            conservative[self._iv] = self.k * d
            total[self._iv] = max(self.k * d - self.c * v[self._iv], 0.0)
        elif d < 0:
            conservative[self._iv] = self.k * d
            total[self._iv] = -max(-self.k * d + self.c * v[self._iv], 0.0)
        return total, conservative

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        return 0.5 * self.k * self.penetration(q) ** 2

    def switching(self, model, data, q, v) -> np.ndarray:
        """[N] min(k d, k d -+ c x') at each limit: > 0 exactly where that stop pushes (in contact and
        not clipped), so a sign change marks contact onset (a jump of c |x'| when damped) and the
        clipping of a separating stop."""
        x, xd = q[self._iq], v[self._iv]
        d_lo, d_hi = self._lo - x, x - self._hi
        return np.array([min(self.k * d_lo, self.k * d_lo - self.c * xd),
                         min(self.k * d_hi, self.k * d_hi + self.c * xd)])
