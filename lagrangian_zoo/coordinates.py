"""Maps between a paper's generalised coordinates p and Pinocchio's configuration (q, v).

Papers use plain angles and lengths (absolute or relative, their own signs and zeros); Pinocchio
uses its joint configuration spaces (a ``continuous`` joint is (cos, sin), nq = 2; a free-flyer is
position + quaternion, nq = 7). A map gives both directions and the velocity Jacobian
J = dv/dp_dot (nv x n_p), which transforms the dynamics: M_p = J^T M J, forces f_p = J^T f.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from .errors import StateError
from .joints import SCALAR_JOINTS, joint_slot


def as_vector(x, size: int, what: str) -> np.ndarray:
    """A finite float vector of exactly ``size`` entries, or a StateError naming the problem."""
    try:
        arr = np.asarray(x, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StateError(f"{what} must be a vector of {size} numbers, got {x!r}") from None
    if arr.size != size:
        raise StateError(f"{what} has {arr.size} entries; expected {size}")
    if not np.all(np.isfinite(arr)):
        raise StateError(f"{what} has non-finite entries (NaN or inf): {arr.tolist()}")
    return arr


class JointCoordinateMap:
    """Paper coordinates that are affine in the 1-dof joint coordinates of the URDF.

    theta = S p + c, where theta are the URDF joints' angles or displacements (in ``joints`` order),
    S is invertible (signs, absolute vs relative angles) and c the zero offsets. Joints may be
    revolute, prismatic or continuous (angle stored as cos/sin in q).
    """

    def __init__(self, names, joints, S=None, offset=None, units=None):
        self.names = tuple(names)
        self.joints = tuple(joints)
        n = len(self.names)
        if len(self.joints) != n:
            raise ValueError("one URDF joint per paper coordinate is required")
        self.S = np.eye(n) if S is None else np.asarray(S, dtype=float)
        self.c = np.zeros(n) if offset is None else np.asarray(offset, dtype=float)
        self.S_inv = np.linalg.inv(self.S)
        self.units = tuple(units) if units is not None else ("rad",) * n

    @property
    def size(self) -> int:
        return len(self.names)

    def _joints(self, model: pin.Model):
        slots = (joint_slot(model, name, purpose="a paper coordinate") for name in self.joints)
        return [(s.idx_q, s.idx_v, s.is_angle) for s in slots]

    def jacobian(self, model: pin.Model, p=None) -> np.ndarray:
        """J (nv x n_p) with v = J p_dot; constant for this map."""
        J = np.zeros((model.nv, self.size))
        for k, (_, iv, _) in enumerate(self._joints(model)):
            J[iv, :] = self.S[k]
        return J

    def to_model(self, model: pin.Model, p, pd=None, q_rest=None):
        """(q, v) for paper coordinates p and velocities pd; joints not in the map take q_rest
        (default: pin.neutral) and zero velocity."""
        p = as_vector(p, self.size, "paper coordinates " + ",".join(self.names))
        pd = np.zeros(self.size) if pd is None else as_vector(pd, self.size, "paper velocities")
        q = pin.neutral(model) if q_rest is None else np.array(q_rest, dtype=float)
        v = np.zeros(model.nv)
        theta = self.S @ p + self.c
        thetad = self.S @ pd
        for k, (iq, iv, is_angle) in enumerate(self._joints(model)):
            if is_angle:
                q[iq], q[iq + 1] = np.cos(theta[k]), np.sin(theta[k])
            else:
                q[iq] = theta[k]
            v[iv] = thetad[k]
        return q, v

    def from_model(self, model: pin.Model, q, v=None):
        """(p, pd) of a configuration; continuous-joint angles are read in (-pi, pi] (so p in that
        range for S = I and c = 0; in general p = S^-1 (theta - c) of those angles)."""
        theta = np.empty(self.size)
        thetad = np.zeros(self.size)
        for k, (iq, iv, is_angle) in enumerate(self._joints(model)):
            theta[k] = np.arctan2(q[iq + 1], q[iq]) if is_angle else q[iq]
            if v is not None:
                thetad[k] = v[iv]
        return self.S_inv @ (theta - self.c), self.S_inv @ thetad

    def from_trajectory(self, model: pin.Model, Q, V, t=None):
        """Paper coordinates along a trajectory, continuous angles unwrapped in time.

        With the sample times t [s], each step's turn is predicted from the velocities (trapezoid)
        and only the residual is wrapped, so a joint turning more than pi between samples (a fast
        wheel, a coarse recording) is still counted right; without t, numpy's unwrap assumes
        |turn| < pi per sample.
        """
        P = np.empty((len(Q), self.size))
        PD = np.empty((len(Q), self.size))
        thetas = np.empty((len(Q), self.size))
        joints = self._joints(model)
        for k, (iq, iv, is_angle) in enumerate(joints):
            thetas[:, k] = np.arctan2(Q[:, iq + 1], Q[:, iq]) if is_angle else Q[:, iq]
            if is_angle:
                thetas[:, k] = _unwrap(thetas[:, k], V[:, iv], t)
            PD[:, k] = V[:, iv]
        P[:] = (thetas - self.c) @ self.S_inv.T
        PD[:] = PD @ self.S_inv.T
        return P, PD


def _unwrap(raw, rate, t):
    if t is None or len(raw) < 2:
        return np.unwrap(raw)
    predicted = 0.5 * (rate[1:] + rate[:-1]) * np.diff(t)
    residual = np.diff(raw) - predicted
    residual = (residual + np.pi) % (2 * np.pi) - np.pi
    return raw[0] + np.concatenate([[0.0], np.cumsum(predicted + residual)])


def joint_limit_violations(model: pin.Model, Q, tol: float = 0.0) -> list[dict]:
    """Where configurations exceed the position limits of 1-dof revolute and prismatic joints.

    Neither Pinocchio's dynamics nor ``simulate`` enforce the URDF's <limit lower upper>: a joint
    passes through its limits as if they were absent. A mechanism whose stops matter must model
    them (a force element or a constraint), or check its trajectories with this function.
    Q: one configuration (nq,) or a trajectory (N, nq); tol: allowed excess [rad or m].
    Returns one dict per violated (joint, side): joint, side ("lower" | "upper"), limit, worst (the
    extreme value reached), first (index of the first violating sample).
    """
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    out = []
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        if joint.shortname() not in SCALAR_JOINTS:
            continue  # continuous joints are unlimited; multi-dof joints carry no URDF limits
        x = Q[:, joint.idx_q]
        lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
        for side, bad, limit, worst in (("lower", x < lo - tol, lo, x.min()), ("upper", x > hi + tol, hi, x.max())):
            if np.any(bad):
                out.append({"joint": model.names[jid], "side": side, "limit": float(limit),
                            "worst": float(worst), "first": int(np.argmax(bad))})
    return out


class PlanarBaseCoordinateMap:
    """Paper coordinates of a mechanism on a ``planar`` root joint: (x, y, theta) of the base in
    the world (theta the heading about +z from the world x axis, counter-clockwise seen from above)
    followed by the coordinates of a ``JointCoordinateMap`` of the 1-dof joints.

    Pinocchio's planar joint stores q = (x, y, cos theta, sin theta) and a body-frame velocity
    (v_forward, v_left, theta'); the paper velocities are world rates (x', y', theta'), so the
    velocity Jacobian J = dv/dp' has the block R(theta)^T and depends on theta.
    """

    def __init__(self, joints: JointCoordinateMap, base=("x", "y", "theta"), root_joint: str = "root_joint"):
        self.base = tuple(base)
        self.inner = joints
        self.root_joint = root_joint
        self.names = self.base + joints.names
        self.units = ("m", "m", "rad") + joints.units

    @property
    def size(self) -> int:
        return len(self.names)

    def _root(self, model):
        slot = joint_slot(model, self.root_joint, one_dof=False, purpose="a planar base")
        if slot.kind != "JointModelPlanar":
            from .errors import ModelError
            raise ModelError(f"joint {self.root_joint!r} is {slot.kind}; PlanarBaseCoordinateMap needs a planar root")
        return slot

    def jacobian(self, model: pin.Model, p) -> np.ndarray:
        """J (nv x n_p) with v = J(p) p'."""
        p = as_vector(p, self.size, "paper coordinates " + ",".join(self.names))
        s = self._root(model)
        J = np.zeros((model.nv, self.size))
        c, sn = np.cos(p[2]), np.sin(p[2])
        J[s.idx_v:s.idx_v + 2, 0:2] = [[c, sn], [-sn, c]]
        J[s.idx_v + 2, 2] = 1.0
        J[:, 3:] = self.inner.jacobian(model)[:, :]
        return J

    def jacobian_derivatives(self, model: pin.Model, p) -> np.ndarray:
        """dJ/dp_k stacked as (nv, n, n): only theta (k = 2) enters, through R(theta)^T."""
        s = self._root(model)
        out = np.zeros((model.nv, self.size, self.size))
        c, sn = np.cos(p[2]), np.sin(p[2])
        out[s.idx_v:s.idx_v + 2, 0:2, 2] = [[-sn, c], [-c, -sn]]
        return out

    def to_model(self, model: pin.Model, p, pd=None, q_rest=None):
        p = as_vector(p, self.size, "paper coordinates " + ",".join(self.names))
        pd = np.zeros(self.size) if pd is None else as_vector(pd, self.size, "paper velocities")
        q, v = self.inner.to_model(model, p[3:], pd[3:], q_rest)
        s = self._root(model)
        c, sn = np.cos(p[2]), np.sin(p[2])
        q[s.idx_q:s.idx_q + 4] = [p[0], p[1], c, sn]
        v[s.idx_v:s.idx_v + 3] = [c * pd[0] + sn * pd[1], -sn * pd[0] + c * pd[1], pd[2]]
        return q, v

    def from_model(self, model: pin.Model, q, v=None):
        s = self._root(model)
        x, y, c, sn = q[s.idx_q:s.idx_q + 4]
        pi, pdi = self.inner.from_model(model, q, v)
        p = np.concatenate([[x, y, np.arctan2(sn, c)], pi])
        pd = np.zeros(self.size)
        pd[3:] = pdi
        if v is not None:
            vx, vy, w = v[s.idx_v:s.idx_v + 3]
            pd[:3] = [c * vx - sn * vy, sn * vx + c * vy, w]
        return p, pd

    def from_trajectory(self, model: pin.Model, Q, V, t=None):
        s = self._root(model)
        Pi, PDi = self.inner.from_trajectory(model, Q, V, t)
        c, sn = Q[:, s.idx_q + 2], Q[:, s.idx_q + 3]
        vx, vy, w = V[:, s.idx_v], V[:, s.idx_v + 1], V[:, s.idx_v + 2]
        theta = _unwrap(np.arctan2(sn, c), w, t)
        P = np.column_stack([Q[:, s.idx_q], Q[:, s.idx_q + 1], theta, Pi])
        PD = np.column_stack([c * vx - sn * vy, sn * vx + c * vy, w, PDi])
        return P, PD


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _drot(f, a):
    """d/da of the elementary rotation f at a: f(a + pi/2) with the axis' 1 on the diagonal zeroed."""
    D = f(a + np.pi / 2)
    axis = {_rx: 0, _ry: 1, _rz: 2}[f]
    D[axis, axis] = 0.0
    return D


class FloatingBaseMap:
    """Paper coordinates of a free-floating base (free-flyer root joint) followed by 1-dof joints.

    p = (position of the base origin in the paper's inertial frame [m] (3), Euler angles
    (roll phi, pitch theta, yaw psi) [rad] (3), then the coordinates of ``joints``), with the yaw-
    pitch-roll (z-y'-x'') sequence: the base axes in the paper's inertial axes are
    R_paper = Rz(psi) Ry(theta) Rx(phi). Two constant rotations relate the paper's axes to the
    model's: ``world`` (paper inertial axes in Pinocchio world axes, so r_world = world @ r_paper)
    and ``body`` (paper body axes in the URDF base link's axes). Hence R_wb = world R_paper body^T.

    Velocities: the free-flyer's v = (base-frame linear velocity, base-frame angular velocity);
    omega_paper_body = W(phi, theta) (phi', theta', psi') with W the body-rate matrix of this
    sequence, rows (1, 0, -s_theta), (0, c_phi, s_phi c_theta), (0, -s_phi, c_phi c_theta).
    Euler angles are read back in (-pi, pi] x [-pi/2, pi/2] x (-pi, pi] (unwrapped in time along
    trajectories); W is singular at theta = +-pi/2 (gimbal lock).
    """

    def __init__(self, names, joints: JointCoordinateMap, root: str = "root_joint", world=None, body=None):
        self.joints = joints
        self.names = tuple(names) + joints.names
        if len(self.names) != 6 + joints.size:
            raise ValueError("a floating base needs 6 names (3 positions, roll, pitch, yaw)")
        self.root = root
        self.world = np.eye(3) if world is None else np.asarray(world, dtype=float)
        self.body = np.eye(3) if body is None else np.asarray(body, dtype=float)
        self.units = ("m",) * 3 + ("rad",) * 3 + joints.units

    @property
    def size(self) -> int:
        return len(self.names)

    # --- rotations -------------------------------------------------------------------------
    @staticmethod
    def paper_rotation(angles) -> np.ndarray:
        """R_paper = Rz(psi) Ry(theta) Rx(phi): the base's axes in the paper's inertial axes."""
        phi, theta, psi = angles
        return _rz(psi) @ _ry(theta) @ _rx(phi)

    @staticmethod
    def rate_matrix(angles) -> np.ndarray:
        """W with omega (paper body axes) = W (phi', theta', psi')."""
        phi, theta, _ = angles
        cf, sf, ct, st = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta)
        return np.array([[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]])

    def _root(self, model):
        if not model.existJointName(self.root) or model.joints[model.getJointId(self.root)].nv != 6:
            from .errors import ModelError
            raise ModelError(f"FloatingBaseMap needs a free-flyer root joint {self.root!r}; the model's "
                             f"joints are {list(model.names[1:])}")
        j = model.joints[model.getJointId(self.root)]
        return j.idx_q, j.idx_v

    def base_rotation(self, angles) -> np.ndarray:
        """R_wb, the URDF base link's axes in world axes."""
        return self.world @ self.paper_rotation(angles) @ self.body.T

    # --- maps ------------------------------------------------------------------------------
    def to_model(self, model: pin.Model, p, pd=None, q_rest=None):
        p = as_vector(p, self.size, "paper coordinates " + ",".join(self.names))
        pd = np.zeros(self.size) if pd is None else as_vector(pd, self.size, "paper velocities")
        q, v = self.joints.to_model(model, p[6:], pd[6:], q_rest)
        iq, iv = self._root(model)
        R = self.base_rotation(p[3:6])
        q[iq:iq + 3] = self.world @ p[:3]
        q[iq + 3:iq + 7] = pin.Quaternion(R).coeffs()
        J = self.jacobian(model, p)
        v[iv:iv + 6] = J[iv:iv + 6, :6] @ pd[:6]
        return q, v

    def from_model(self, model: pin.Model, q, v=None):
        iq, iv = self._root(model)
        pj, pdj = self.joints.from_model(model, q, v)
        quat = np.asarray(q[iq + 3:iq + 7], dtype=float)
        R = pin.Quaternion(quat / np.linalg.norm(quat)).matrix()
        angles = pin.rpy.matrixToRpy(self.world.T @ R @ self.body)
        p = np.concatenate([self.world.T @ q[iq:iq + 3], angles, pj])
        pd = np.zeros(self.size)
        if v is not None:
            J = self.jacobian(model, p)[iv:iv + 6, :6]
            pd[:6] = np.linalg.solve(J, v[iv:iv + 6])
            pd[6:] = pdj
        return p, pd

    def from_trajectory(self, model: pin.Model, Q, V, t=None):
        P = np.empty((len(Q), self.size))
        PD = np.empty((len(Q), self.size))
        for k in range(len(Q)):
            P[k], PD[k] = self.from_model(model, Q[k], V[k])
        P[:, 3:6] = np.array([_unwrap(P[:, i], PD[:, i], t) for i in (3, 4, 5)]).T
        P[:, 6:], PD[:, 6:] = self.joints.from_trajectory(model, Q, V, t)
        return P, PD

    def jacobian(self, model: pin.Model, p=None) -> np.ndarray:
        """J (nv x n_p), v = J(p) p_dot: base rows depend on the Euler angles."""
        p = as_vector(p, self.size, "paper coordinates")
        J = self.joints.jacobian(model)
        J = np.hstack([np.zeros((model.nv, 6)), J])
        _, iv = self._root(model)
        Rp = self.paper_rotation(p[3:6])
        J[iv:iv + 3, 0:3] = self.body @ Rp.T          # R_wb^T world = body R_paper^T
        J[iv + 3:iv + 6, 3:6] = self.body @ self.rate_matrix(p[3:6])
        return J

    def jacobian_derivatives(self, model: pin.Model, p) -> np.ndarray:
        """dJ/dp (nv, n_p, n_p): [:, :, k] = dJ/dp_k (only the Euler angles enter J)."""
        p = as_vector(p, self.size, "paper coordinates")
        out = np.zeros((model.nv, self.size, self.size))
        _, iv = self._root(model)
        phi, theta, psi = p[3:6]
        Rz, Ry, Rx = _rz(psi), _ry(theta), _rx(phi)
        dR = {3: Rz @ Ry @ _drot(_rx, phi), 4: Rz @ _drot(_ry, theta) @ Rx, 5: _drot(_rz, psi) @ Ry @ Rx}
        cf, sf, ct, st = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta)
        dW = {3: np.array([[0, 0, 0], [0, -sf, cf * ct], [0, -cf, -sf * ct]]),
              4: np.array([[0, 0, -ct], [0, 0, -sf * st], [0, 0, -cf * st]]),
              5: np.zeros((3, 3))}
        for k in (3, 4, 5):
            out[iv:iv + 3, 0:3, k] = self.body @ dR[k].T
            out[iv + 3:iv + 6, 3:6, k] = self.body @ dW[k]
        return out

    def acceleration_to_model(self, model: pin.Model, p, pd, pdd) -> np.ndarray:
        """a = J(p) p'' + J'(p, p') p' (the free-flyer's a is the time derivative of its v)."""
        p = as_vector(p, self.size, "paper coordinates")
        pd = as_vector(pd, self.size, "paper velocities")
        pdd = as_vector(pdd, self.size, "paper accelerations")
        Jdot = self.jacobian_derivatives(model, p) @ pd
        return self.jacobian(model, p) @ pdd + Jdot @ pd
