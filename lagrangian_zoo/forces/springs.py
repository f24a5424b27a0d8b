"""Elastic force elements: a spring-damper between two frames' origins (``SpringDamper``), a spring
on one joint (``JointSpring``), a nonlinear 3-D bushing between two frames (``Bushing``). Each
stores energy (``stores_energy``): its spring's potential is in ``Plant.energy``."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .frames import _frame_id, _frame_jacobian, _point_jacobian
from ..joints import joint_slot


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
        from ..errors import ParameterError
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
