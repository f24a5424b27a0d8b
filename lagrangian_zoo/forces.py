"""Force elements: springs and dampers between bodies, joint springs, external forces at frames.

Each element maps to a generalised force by the Jacobian transpose (virtual work): a force f applied
at a point with linear Jacobian J contributes J^T f. Kinematics (joint Jacobians, frame placements)
must be current: ``Plant`` computes them once per evaluation for all elements.

Element protocol (what ``Plant`` calls; forces in N m or N per velocity coordinate, V in J):
  ``bind(model) -> self``            resolve frame/joint names once (raise ZooError if unknown);
  ``generalized_force(model, data, q, v, t) -> (nv,)``   the element's total generalised force;
  ``potential_energy(model, data, q) -> float``          its stored energy V (0 if none);
  ``stores_energy``                  True when the force at v = 0 is -dV/dq of that potential
                                     (springs), so that ``Plant.energy`` holds V and ``Plant.powers``
                                     counts only the rest (dampers) as dissipated power; False when
                                     all its work is external (then V = 0);
  optional ``generalized_forces(model, data, q, v, t) -> (total, conservative)``  for elements that
                                     store energy: both in one pass, conservative = the force at
                                     v = 0; without it the Plant evaluates ``generalized_force``
                                     a second time at v = 0;
  optional ``breakpoints(t0, t1) -> list``  times in (t0, t1) where the force switches (pushes);
  optional ``switching(model, data, q, v) -> (k,)``  for a force that is not smooth in the state
                                     (contact onset, lift-off clipping): k continuous functions whose
                                     signs change exactly where the force law changes branch; the
                                     adaptive integrator ends a step there (``simulate``), because
                                     DOP853's error estimate assumes a smooth right-hand side.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import pinocchio as pin

from .joints import joint_slot

WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _frame_id(model, name: str) -> int:
    from .errors import unknown
    if not model.existFrame(name):
        raise unknown("frame", name, [f.name for f in model.frames])
    return model.getFrameId(name)


def _frame_jacobian(model, data, fid) -> np.ndarray:
    """Jacobian (6 x nv: linear, angular) of a frame in world axes at its origin. Reshaped because
    Pinocchio's Python binding returns a flat (6,) array when nv = 1."""
    return np.reshape(pin.getFrameJacobian(model, data, fid, WORLD), (6, model.nv))


def _point_jacobian(model, data, fid) -> np.ndarray:
    """Linear Jacobian (3 x nv) of a frame's origin, in world axes."""
    return _frame_jacobian(model, data, fid)[:3]


@dataclass
class SpringDamper:
    """Linear spring and damper between two frames' origins, along the line joining them.

    k: stiffness [N/m]; c: damping [N s/m] on the rate of length; l0: rest length [m]. Tension
    k (l - l0) + c l_dot [N], positive when stretched (it then pulls frame_b towards frame_a).
    V = k (l - l0)^2 / 2 [J]."""
    frame_a: str
    frame_b: str
    k: float
    c: float = 0.0
    l0: float = 0.0
    stores_energy = True

    def bind(self, model):
        self._a, self._b = _frame_id(model, self.frame_a), _frame_id(model, self.frame_b)
        return self

    def _geometry(self, model, data, v):
        pa, pb = data.oMf[self._a].translation, data.oMf[self._b].translation
        d = pb - pa
        length = float(np.linalg.norm(d))
        u = d / length if length > 0 else np.zeros(3)
        J = _point_jacobian(model, data, self._b) - _point_jacobian(model, data, self._a)
        return length, u, J

    def generalized_forces(self, model, data, q, v, t):
        """(total, conservative: the spring's alone) [N m or N]; both pull b towards a when stretched."""
        length, u, J = self._geometry(model, data, v)
        spring = self.k * (length - self.l0)
        tension = spring + self.c * float(u @ (J @ v))
        return -J.T @ (tension * u), -J.T @ (spring * u)

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        length = float(np.linalg.norm(data.oMf[self._b].translation - data.oMf[self._a].translation))
        return 0.5 * self.k * (length - self.l0) ** 2


@dataclass
class JointSpring:
    """Spring and damper on one 1-dof joint: tau = -k (theta - theta0) - c theta_dot.

    Revolute or continuous joint: k [N m/rad], c [N m s/rad], theta0 [rad], tau [N m];
    prismatic joint: k [N/m], c [N s/m], theta0 [m], tau [N]. V = k (theta - theta0)^2 / 2 [J]."""
    joint: str
    k: float
    c: float = 0.0
    theta0: float = 0.0
    stores_energy = True

    def bind(self, model):
        slot = joint_slot(model, self.joint, purpose="JointSpring")
        self._iq, self._iv, self._angle = slot.idx_q, slot.idx_v, slot.is_angle
        return self

    def _deflection(self, q):
        """theta - theta0; on a continuous joint (cos, sin) only known modulo 2 pi, so taken in
        (-pi, pi] (the spring is continuous everywhere except opposite theta0)."""
        if self._angle:
            c, s = q[self._iq], q[self._iq + 1]
            c0, s0 = np.cos(self.theta0), np.sin(self.theta0)
            return np.arctan2(s * c0 - c * s0, c * c0 + s * s0)
        return q[self._iq] - self.theta0

    def generalized_forces(self, model, data, q, v, t):
        """(total, conservative: the spring's alone) [N m or N]."""
        spring = -self.k * self._deflection(q)
        total, conservative = np.zeros(model.nv), np.zeros(model.nv)
        total[self._iv] = spring - self.c * v[self._iv]
        conservative[self._iv] = spring
        return total, conservative

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        return 0.5 * self.k * self._deflection(q) ** 2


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
        from .dynamics import friction_law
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
class ExternalForce:
    """A force or wrench applied at a frame's origin, in world axes: fn(t [s], q, v) returns a
    force (3,) [N] or a wrench (6,: force [N], torque [N m]). Its work is external (not stored)."""
    frame: str
    fn: Callable
    stores_energy = False

    def bind(self, model):
        self._f = _frame_id(model, self.frame)
        return self

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        w = np.asarray(self.fn(t, q, v), dtype=float)
        J = _frame_jacobian(model, data, self._f)
        return J[: w.size].T @ w if w.size == 3 else J.T @ w

    def potential_energy(self, model, data, q) -> float:
        return 0.0  # not conservative in general; its work enters the balance as input power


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
        from .errors import ModelError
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


def _skew(x) -> np.ndarray:
    return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])


@dataclass
class Bushing:
    """Nonlinear 3-D spring and damper between two frames (a suspension element, a bushing).

    The deflection is the position of frame_b's origin relative to frame_a, in frame_a's axes,
    Delta = R_a^T (p_b - p_a) [m] (zero when the frames coincide: build them coincident at the
    unloaded position), and, if any rotational coefficient is set, the relative rotation vector
    r = log3(R_a^T R_b) [rad]. Coefficients are diagonal in frame_a's axes:
      k, c        (3,) translational stiffness [N/m] and damping [N s/m] along a's x, y, z;
      k_rot, c_rot (3,) rotational stiffness [N m/rad] and damping [N m s/rad] about a's x, y, z.
    Strain energy V = 1/2 Delta^T K Delta + 1/2 r^T K_rot r [J]; Rayleigh dissipation function
    D = 1/2 Delta'^T C Delta' + 1/2 r'^T C_rot r' [W / 2], Delta' = d(Delta)/dt, r' = d(r)/dt.

    The generalised force is exactly -dV/dq - dD/dv (virtual work): the force K Delta + C Delta'
    acts on b at p_b and, reversed, on the material point of a that coincides with p_b (so the
    moment of an anisotropic spring about a is included and a conservative element conserves
    energy to integration accuracy); the rotational part goes through Pinocchio's Jlog3.
    """
    frame_a: str
    frame_b: str
    k: tuple = (0.0, 0.0, 0.0)
    c: tuple = (0.0, 0.0, 0.0)
    k_rot: tuple = (0.0, 0.0, 0.0)
    c_rot: tuple = (0.0, 0.0, 0.0)
    stores_energy = True

    def bind(self, model):
        from .errors import ParameterError
        for what, value in (("k", self.k), ("c", self.c), ("k_rot", self.k_rot), ("c_rot", self.c_rot)):
            arr = np.asarray(value, dtype=float).reshape(-1)
            if arr.size != 3 or not np.all(np.isfinite(arr)) or np.any(arr < 0):
                raise ParameterError(f"Bushing {self.frame_a}-{self.frame_b}: {what} = {value!r} is not allowed; "
                                     f"three finite coefficients >= 0 (diagonal, in {self.frame_a}'s axes)")
        self._a, self._b = _frame_id(model, self.frame_a), _frame_id(model, self.frame_b)
        self._K, self._C = np.asarray(self.k, float), np.asarray(self.c, float)
        self._Kr, self._Cr = np.asarray(self.k_rot, float), np.asarray(self.c_rot, float)
        self._rot = bool(np.any(self._Kr) or np.any(self._Cr))
        return self

    def deflection(self, model, data):
        """(Delta [m], r [rad]) in frame_a's axes; frame placements must be current."""
        Ma, Mb = data.oMf[self._a], data.oMf[self._b]
        delta = Ma.rotation.T @ (Mb.translation - Ma.translation)
        r = pin.log3(Ma.rotation.T @ Mb.rotation) if self._rot else np.zeros(3)
        return delta, r

    def _kinematics(self, model, data, v):
        Ma, Mb = data.oMf[self._a], data.oMf[self._b]
        Ra = Ma.rotation
        d = Mb.translation - Ma.translation
        Ja, Jb = _frame_jacobian(model, data, self._a), _frame_jacobian(model, data, self._b)
        # linear Jacobian of the relative velocity of b's origin w.r.t. a's material point there
        Jrel = Jb[:3] - (Ja[:3] - _skew(d) @ Ja[3:])
        delta = Ra.T @ d
        ddelta = Ra.T @ (Jrel @ v)
        out = {"Ra": Ra, "Jrel": Jrel, "delta": delta, "ddelta": ddelta}
        if self._rot:
            Rrel = Ra.T @ Mb.rotation
            Jl = pin.Jlog3(Rrel)
            Jw = Mb.rotation.T @ (Jb[3:] - Ja[3:])  # relative angular velocity in b's axes
            out.update(r=pin.log3(Rrel), Jr=Jl @ Jw)
            out["dr"] = out["Jr"] @ v
        return out

    def generalized_forces(self, model, data, q, v, t):
        """(total, conservative: the springs' alone) [N or N m per velocity coordinate]."""
        kin = self._kinematics(model, data, v)
        Jt = kin["Ra"].T @ kin["Jrel"]          # d(Delta)/dq in the tangent space
        spring = -Jt.T @ (self._K * kin["delta"])
        damper = -Jt.T @ (self._C * kin["ddelta"])
        if self._rot:
            spring = spring - kin["Jr"].T @ (self._Kr * kin["r"])
            damper = damper - kin["Jr"].T @ (self._Cr * kin["dr"])
        return spring + damper, spring

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        delta, r = self.deflection(model, data)
        return 0.5 * float(delta @ (self._K * delta) + r @ (self._Kr * r))

    def dissipation(self, model, data, q, v) -> float:
        """Rayleigh's dissipation function D [W/2]: the damper's power is -2 D. Needs the joint
        Jacobians and frame placements current (pin.computeJointJacobians, updateFramePlacements)."""
        kin = self._kinematics(model, data, v)
        d = 0.5 * float(kin["ddelta"] @ (self._C * kin["ddelta"]))
        if self._rot:
            d += 0.5 * float(kin["dr"] @ (self._Cr * kin["dr"]))
        return d


@dataclass
class GroundContact:
    """Compliant point contact of a frame's origin with a flat ground (world plane z = height).

    Penetration d = height - z [m] (> 0 in contact). Normal force F_n = max(0, k d - c min(1, d/d_c) z')
    [N]: a spring-damper that can only push (lift-off when it would pull), its damping faded in over
    the first d_c [m] of penetration so that the force is continuous at touchdown (as in K. H. Hunt
    and F. R. E. Crossley, "Coefficient of restitution interpreted as damping in vibroimpact",
    J. Applied Mechanics 42, 1975, where damping grows with penetration); tangential force
    F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_eps^2) [N], regularised Coulomb friction, always inside
    the friction cone |F_t| <= mu F_n. k [N/m], c [N s/m], mu [-], v_eps [m/s].
    V = k d^2 / 2 in contact [J]; the damper, the lift-off clipping and friction are dissipative.
    ``force(model, data, v)`` gives the world force (3,) at the current kinematics.
    """
    frame: str
    k: float
    c: float = 0.0
    mu: float = 1.0
    v_eps: float = 1e-3
    height: float = 0.0
    d_c: float = 1e-3
    stores_energy = True

    def bind(self, model):
        from .errors import ParameterError
        for name, value in (("k", self.k), ("c", self.c), ("mu", self.mu), ("v_eps", self.v_eps),
                            ("d_c", self.d_c)):
            positive = name in ("k", "v_eps", "d_c")
            if not (np.isfinite(value) and value >= 0) or (positive and value == 0):
                raise ParameterError(f"ground contact {name} = {value!r} is not allowed; it must be "
                                     f"{'> 0' if positive else '>= 0'}")
        self._f = _frame_id(model, self.frame)
        return self

    def _forces(self, model, data, v):
        """(world force, its conservative part, linear Jacobian) of the contact."""
        J = _point_jacobian(model, data, self._f)
        depth = self.height - data.oMf[self._f].translation[2]
        if depth <= 0.0:
            return np.zeros(3), np.zeros(3), J
        vel = J @ v
        fn = max(0.0, self.k * depth - self.c * min(1.0, depth / self.d_c) * vel[2])
        vt = vel[:2]
        ft = -self.mu * fn * vt / np.sqrt(vt @ vt + self.v_eps ** 2)
        return np.array([ft[0], ft[1], fn]), np.array([0.0, 0.0, self.k * depth]), J

    def force(self, model, data, v) -> np.ndarray:
        return self._forces(model, data, v)[0]

    def generalized_forces(self, model, data, q, v, t):
        f, f_cons, J = self._forces(model, data, v)
        return J.T @ f, J.T @ f_cons

    def generalized_force(self, model, data, q, v, t) -> np.ndarray:
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        depth = self.height - data.oMf[self._f].translation[2]
        return 0.5 * self.k * depth ** 2 if depth > 0 else 0.0

    def switching(self, model, data, q, v) -> np.ndarray:
        """[N] min(k d, k d - c min(1, d/d_c) z'): > 0 exactly where the normal force pushes, so its sign
        changes at touchdown and at lift-off clipping (the kinks of the normal law; the fade-in of the
        damping at d = d_c is another)."""
        depth = self.height - data.oMf[self._f].translation[2]
        zd = (_point_jacobian(model, data, self._f) @ v)[2]
        spring = self.k * depth
        return np.array([min(spring, spring - self.c * min(1.0, depth / self.d_c) * zd),
                         depth - self.d_c])
