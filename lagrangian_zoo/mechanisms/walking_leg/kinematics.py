"""walking_leg's kinematics as the paper writes them: the frames of eqs. 11, 13, 15, the Euler-rate
matrix of eq. 12 and its rate, the foot position of eq. 42, and the inverse kinematics of eq. 43
(closed form, a numerical check, the free foot at its spring's rest angle, the loaded foot)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ...errors import ZooError
from .model import CONTACT, COORDINATES, FOOT_FRAME, LEG_JOINTS, P


def A01(phi, theta, psi) -> np.ndarray:
    """Eq. 11: components in e0 = A01 @ components in E."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return (np.array([[1, 0, 0], [0, cf, sf], [0, -sf, cf]]) @ np.array([[ct, 0, -st], [0, 1, 0], [st, 0, ct]])
            @ np.array([[cp, sp, 0], [-sp, cp, 0], [0, 0, 1]]))


def omega0_matrix(phi, theta) -> np.ndarray:
    """Eq. 12: omega0 (e0 components) = W @ (phi', theta', psi')."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    return np.array([[1, 0, -st], [0, cf, sf * ct], [0, -sf, cf * ct]])


def A10(q1) -> np.ndarray:
    """Eq. 13 (row 3 reconstructed as e11 x e12; the transcription merges two of its entries)."""
    c, s = math.cos(q1), math.sin(q1)
    return np.array([[0, 0, 1], [-s, c, 0], [-c, -s, 0]])


def A_joint(qi) -> np.ndarray:
    """Eq. 15: [A]_{i,i-1}, i = 2, 3, 4 (a rotation by q_i about the third axis)."""
    c, s = math.cos(qi), math.sin(qi)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def foot_position(params, q) -> np.ndarray:
    """X_d of eqs. 40-42: foot contact point from the shoulder, e0 components [m] (eq. 42's sum)."""
    L1, L2, L3, L4 = (params[k] for k in ("L1", "L2", "L3", "L4"))
    q1, q2, q3, q4 = q
    h = L2 * math.sin(q2) + L3 * math.sin(q2 + q3) + L4 * math.sin(q2 + q3 + q4)
    z = L1 + L2 * math.cos(q2) + L3 * math.cos(q2 + q3) + L4 * math.cos(q2 + q3 + q4)
    return np.array([-math.sin(q1) * h, math.cos(q1) * h, z])


def omega0_matrix_rate(phi, theta, dphi, dtheta):
    """d/dt of ``omega0_matrix(phi, theta)`` (3 x 3) at the Euler rates dphi, dtheta [rad/s]."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    return (np.array([[0, 0, 0], [0, -sf, cf * ct], [0, -cf, -sf * ct]]) * dphi
            + np.array([[0, 0, -ct], [0, 0, -sf * st], [0, 0, -cf * st]]) * dtheta)


def body_relative_target(params, p6, foothold):
    """X_d (e0, from the shoulder, eq. 40) of a foothold R_d (E) for the body at p6."""
    X0 = np.array([params["X01"], params["X02"], params["X03"]])
    return A01(*p6[3:6]) @ (np.asarray(foothold) - np.asarray(p6[:3])) - X0


# ===================================== inverse kinematics =====================================

class IKError(ZooError):
    """An IK target outside the leg's workspace, or a foot angle outside [-1, 1]."""


@dataclass(frozen=True)
class Branch:
    """Signs that pick one of eq. 43's solutions: shoulder = sign of the horizontal reach along e12
    (+1: q1 = atan2(-X1, X2), the paper's tan q1 = -X1/X2; -1: q1 + pi), knee = sign of sin q3,
    foot = sign of sin(q2 + q3 + q4)."""
    shoulder: int = 1
    knee: int = -1
    foot: int = 1

    @classmethod
    def parse(cls, text) -> "Branch":
        """'shoulder=+,knee=-,foot=+' (any subset; defaults +, -, +), or a Branch."""
        if isinstance(text, Branch):
            return text
        if text is None or str(text).strip() == "":
            return cls()
        values = {}
        for item in str(text).split(","):
            key, sep, val = item.strip().partition("=")
            if not sep or key not in ("shoulder", "knee", "foot") or val.strip() not in ("+", "-", "+1", "-1", "1"):
                raise IKError(f"IK branch {text!r} not understood; write e.g. shoulder=+,knee=-,foot=+ "
                              f"(keys shoulder, knee, foot; values + or -)")
            values[key] = -1 if val.strip().startswith("-") else 1
        return cls(**values)

    def __str__(self):
        return ",".join(f"{k}={'+' if getattr(self, k) > 0 else '-'}" for k in ("shoulder", "knee", "foot"))


BRANCHES = tuple(Branch(s, k, f) for s in (1, -1) for k in (1, -1) for f in (1, -1))


# |cos q3| beyond 1 by this much is the round-off of d2 - L2^2 - L3^2 at the edge of reach (a few ulp of
# (L2 + L3)^2, relative to 2 L2 L3), not a target out of reach
REACH_ROUND_OFF = 1e-12


def ik_closed_form(params, target, foot_angle: float = 1.0, branch=None) -> np.ndarray:
    """Eq. 43: joint angles (q1, q2, q3, q4) [rad] putting the foot at ``target`` = X_d (e0
    components from the shoulder [m]) with n_d3 = cos(q2 + q3 + q4) = ``foot_angle``.

    Raises IKError for |n_d3| > 1 and for a target outside the workspace (|cos q3| > 1), naming
    the target and the reach of the hip-knee pair.
    """
    br = Branch.parse(branch)
    X = np.asarray(target, dtype=float).reshape(-1)
    if X.size != 3 or not np.all(np.isfinite(X)):
        raise IKError(f"IK target {target!r} must be three finite numbers X,Y,Z [m]")
    n = float(foot_angle)
    if not (math.isfinite(n) and -1.0 <= n <= 1.0):
        raise IKError(f"foot angle n_d3 = {foot_angle!r} is the cosine of the foot's angle to the body's "
                      f"vertical e03; allowed: [-1, 1]")
    L1, L2, L3, L4 = (params[k] for k in ("L1", "L2", "L3", "L4"))
    r = math.hypot(X[0], X[1])
    q1 = math.atan2(-X[0], X[1]) if br.shoulder > 0 else math.atan2(X[0], -X[1])
    h = br.shoulder * r
    q234 = br.foot * math.acos(n)
    rho1 = X[2] - L1 - L4 * n
    rho2 = h - L4 * math.sin(q234)
    d2 = rho1 ** 2 + rho2 ** 2
    c3 = (d2 - L2 ** 2 - L3 ** 2) / (2 * L2 * L3)
    if abs(c3) > 1.0 + REACH_ROUND_OFF:
        shown = ", ".join(f"{x:.6g}" for x in X)
        raise IKError(f"IK target X_d = ({shown}) m with n_d3 = {n:g} ({br}) is out of reach: the hip-to-ankle "
                      f"distance {math.sqrt(d2):.6g} m is outside [|L2 - L3|, L2 + L3] = [{abs(L2 - L3):.6g}, "
                      f"{L2 + L3:.6g}] m (cos q3 = {c3:.6g}); the foot reaches at most "
                      f"{L1 + L2 + L3 + L4:.6g} m from the shoulder")
    q3 = br.knee * math.acos(min(1.0, max(-1.0, c3)))   # a target at the exact edge: |c3| = 1 + round-off
    a, b = L3 * math.cos(q3) + L2, L3 * math.sin(q3)
    q2 = math.atan2(a * rho2 - b * rho1, a * rho1 + b * rho2)
    q4 = q234 - q2 - q3
    return np.array([q1, q2, q3, (q4 + math.pi) % (2 * math.pi) - math.pi])


def leg_kinematics(mech, qleg):
    """(foot position from the shoulder in e0 [m], n_d3, 4 x 4 Jacobian of (X_d, n_d3)) from Pinocchio
    with the body at the origin, level."""
    model, data = mech.model, mech.data
    q = pin.neutral(model)
    q[7:11] = qleg
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    fid = model.getFrameId(FOOT_FRAME)
    M = data.oMf[fid]
    shoulder = P @ np.array([mech.params["X01"], mech.params["X02"], mech.params["X03"]])
    X = P @ (M.translation - shoulder)
    J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, 6:10]
    e41 = M.rotation[:, 0]
    e03 = P[:, 2]
    Jn = np.array([np.cross(J[3:, k], e41) @ e03 for k in range(4)])
    return X, float(e41 @ e03), np.vstack([P @ J[:3], Jn])


def ik_numerical(mech, target, foot_angle: float = 1.0, q_start=None, damping: float = 1e-3,
                 tol: float = 1e-12, max_iter: int = 200) -> np.ndarray:
    """Damped least squares on (X_d, n_d3) with Pinocchio's frame Jacobian of the foot tip:
    dq = J^T (J J^T + damping^2 I)^-1 e, from q_start (default: a standing posture)."""
    X = np.asarray(target, dtype=float).reshape(3)
    goal = np.append(X, float(foot_angle))
    q = np.array([0.0, 1.2, -1.6, 0.4]) if q_start is None else np.array(q_start, dtype=float)
    for _ in range(max_iter):
        Xq, n, J = leg_kinematics(mech, q)
        e = goal - np.append(Xq, n)
        if np.abs(e).max() < tol:
            return q
        q = q + J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(4), e)
    raise IKError(f"numerical IK did not converge to X_d = {X.tolist()} m, n_d3 = {foot_angle} "
                  f"(residual {np.abs(e).max():.3g}) in {max_iter} iterations")


class LegIK:
    """What `lagrangian-zoo ik walking_leg` calls: eq. 43 (closed form) checked by Pinocchio's FK."""
    target_doc = ("X_d: foot contact point from the shoulder, paper body axes e0 (forward, right, down) [m]; "
                  "foot angle n_d3 = cos(q2+q3+q4), the foot's cosine to e03")
    options = ("foot_angle", "branch")

    def solve(self, mech, target, foot_angle=1.0, branch=None) -> dict:
        q = ik_closed_form(mech.params, target, foot_angle, branch)
        X, n, _ = leg_kinematics(mech, q)
        return {"joints": dict(zip(LEG_JOINTS, q.tolist())),
                "coordinates": dict(zip(("q1", "q2", "q3", "q4"), q.tolist())),
                "branch": str(Branch.parse(branch)), "target": [float(x) for x in target],
                "foot_angle": float(foot_angle),
                "fk_error_m": float(np.linalg.norm(X - np.asarray(target, dtype=float))),
                "foot_angle_error": abs(n - float(foot_angle))}


def ik_free_foot(params, target, branch=None, q4=None, tol=1e-13, max_iter=100) -> np.ndarray:
    """Eq. 43 with the foot angle that leaves the foot joint at ``q4`` (default: the spring's rest
    angle q40, all an unloaded passive foot can hold): n_d3 = cos(q2 + q3 + q4), solved by
    fixed-point iteration on n_d3 (each step one closed form; converges linearly)."""
    q4 = params["q40"] if q4 is None else q4
    br = Branch.parse(branch)
    for foot in (br.foot, -br.foot):  # the foot sign is the one q2 + q3 + q4 turns out to have
        b = Branch(br.shoulder, br.knee, foot)
        q = ik_closed_form(params, target, 1.0, b)
        for _ in range(max_iter):
            q_new = ik_closed_form(params, target, math.cos(q[1] + q[2] + q4), b)
            if np.abs(np.angle(np.exp(1j * (q_new - q)))).max() < tol:
                break
            q = q_new
        if abs(np.angle(np.exp(1j * (q_new[3] - q4)))) < 1e-9:
            return q_new
    raise IKError(f"no foot angle keeps the foot at q4 = {q4:g} rad for X_d = {np.round(target, 6).tolist()} m "
                  f"(the iteration on n_d3 did not converge)")


def loaded_posture(mech, p6, foothold, force, q_start, branch, iterations=50):
    """Leg angles in static equilibrium with the foot tip at ``foothold`` (E [m]) pressed into the
    compliant ground by ``force`` (E components [N], on the foot): the foot spring deflected by the
    ankle moment, q4 = q40 + ((J^T F)_4 - g_4) / k4, and eq. 43 for the rest with the foot angle
    that this q4 gives. Fixed-point iteration from q_start (converges in a few steps: the spring is
    stiff against the ankle moment)."""
    prm, model, data = mech.params, mech.model, mech.data
    fid = model.getFrameId(FOOT_FRAME)
    force = np.asarray(force, dtype=float)
    # the tip sits F_n / k below the ground (E3 down: +)
    target_point = np.asarray(foothold, dtype=float) + np.array([0.0, 0.0, -force[2] / CONTACT["k"]])
    X = body_relative_target(prm, p6, target_point)
    q = np.array(q_start, dtype=float)
    for _ in range(iterations):
        qm, _ = COORDINATES.to_model(model, np.concatenate([p6, q]))
        pin.computeJointJacobians(model, data, qm)
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, 9]
        g4 = pin.computeGeneralizedGravity(model, data, qm)[9]
        q4 = prm["q40"] + (J @ (P @ force) - g4) / prm["k4"]
        q = ik_closed_form(prm, X, math.cos(q[1] + q[2] + q4), branch)
    return q
