"""Four-link walking leg on a moving vehicle body (free-flyer root), with a sprung foot.

Paper: "Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle",
Journal of the Arkansas Academy of Science 53 (1999) (Newton-Euler equations with base motion,
eqs. 1-39; inverse kinematics, eqs. 40-43). Parameters: the Solo-12 front leg (F. Grimminger et
al., "An Open Torque-Controlled Modular Robot Architecture for Legged Locomotion Research", IEEE
RA-L 5(2), 2020; URDF of example-robot-data); mapping in robots/walking_leg/README.md.

Axes (settled from the equations, model card): the paper's inertial frame E and body frame e0 have
E3 / e03 pointing DOWN, along gravity (E1 forward, E2 to the right): eq. 11 is the aerospace
yaw-pitch-roll sequence, eq. 13 puts the shoulder axis e11 on e03 with the hip/knee/foot axes
e_i3 perpendicular to it, and eq. 43's n_d3 = cos(q2+q3+q4) is the foot's cosine to e03. The
text's "E2 aligned with gravity" contradicts them and is not used. Pinocchio's world is z up:
r_world = P r_E with P = diag(1, -1, -1); the URDF body link is x forward, y left, z up, and
e0 = (x, -y, -z) of it.

Paper coordinates: R01, R02, R03 (vehicle COM in E [m]), phi, theta, psi (roll, pitch, yaw
[rad], eq. 11), q1 shoulder, q2 hip, q3 knee, q4 foot [rad] (= the URDF joint angles).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..coordinates import FloatingBaseMap, JointCoordinateMap
from ..errors import ZooError
from ..forces import GroundContact, JointSpring
from ..paths import robots_dir
from ..spec import Citation, MechanismSpec, Parameter, Scenario

CITATION = Citation(
    title="Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle",
    kind="journal article", venue="Journal of the Arkansas Academy of Science 53", year=1999,
    url="http://scholarworks.uark.edu/jaas/vol53/iss1/24",
    note="the authors are not given in the transcription the model was built from; the URL is the one "
         "printed in it; no DOI is known")
SOLO = "Solo-12 (example-robot-data solo12.urdf)"
CHOSEN = "chosen"
PARAMETERS = (
    Parameter("m0", 1.63315091, "kg", "positive", f"{SOLO} base_link mass", "vehicle body mass"),
    Parameter("I0xx", 0.00578574, "kg m^2", "positive", f"{SOLO} base_link ixx", "body inertia, forward axis"),
    Parameter("I0yy", 0.01938108, "kg m^2", "positive", f"{SOLO} base_link iyy", "body inertia, lateral axis"),
    Parameter("I0zz", 0.02476124, "kg m^2", "positive", f"{SOLO} base_link izz", "body inertia, vertical axis"),
    Parameter("X01", 0.19, "m", "any", f"{SOLO} FR_HAA origin x", "shoulder from body COM, e01 (forward)"),
    Parameter("X02", 0.1046, "m", "any", f"{SOLO} FR_HAA origin -y", "shoulder from body COM, e02 (right)"),
    Parameter("X03", 0.0, "m", "any", f"{SOLO} FR_HAA origin -z", "shoulder from body COM, e03 (down)"),
    Parameter("L1", 0.03, "m", "positive", f"{CHOSEN}: Solo's HAA-HFE offset is 0; a short shoulder shaft",
              "link 1 length (shoulder to hip, along the shoulder axis)"),
    Parameter("L2", 0.16, "m", "positive", f"{SOLO} FL_KFE origin z = -0.16", "link 2 (thigh) length"),
    Parameter("L3", 0.16, "m", "positive", f"{SOLO} foot origin z = -0.16", "link 3 (shank) length"),
    Parameter("L4", 0.04, "m", "positive", f"{CHOSEN}: Solo's foot is fixed (the paper's sprung foot)",
              "link 4 (foot) length, ankle to contact point"),
    Parameter("xC1", lambda p: p["L1"] / 2, "m", "positive", f"{CHOSEN}: L1/2", "link 1 COM from the shoulder"),
    Parameter("xC2", 0.078707, "m", "positive", f"{SOLO} FL_UPPER_LEG COM z", "link 2 COM from the hip"),
    Parameter("xC3", 0.08928215, "m", "positive", f"{SOLO} FL_LOWER_LEG COM z", "link 3 COM from the knee"),
    Parameter("xC4", lambda p: p["L4"] / 2, "m", "positive", f"{CHOSEN}: L4/2", "link 4 COM from the ankle"),
    Parameter("m1", 0.15, "kg", "positive", f"{SOLO} FL_SHOULDER mass", "link 1 mass"),
    Parameter("m2", 0.14853845, "kg", "positive", f"{SOLO} FL_UPPER_LEG mass", "link 2 mass"),
    Parameter("m3", 0.03070001, "kg", "positive", f"{SOLO} FL_LOWER_LEG mass", "link 3 mass"),
    Parameter("m4", 0.00693606, "kg", "positive", f"{SOLO} FL_FOOT mass", "link 4 (foot) mass"),
    Parameter("I1_11", 1e-8, "kg m^2", "positive", f"{SOLO} FL_SHOULDER (1e-8 diag)", "link 1, along the link"),
    Parameter("I1_22", 1e-8, "kg m^2", "positive", f"{SOLO} FL_SHOULDER", "link 1, e12"),
    Parameter("I1_33", 1e-8, "kg m^2", "positive", f"{SOLO} FL_SHOULDER", "link 1, e13"),
    Parameter("I2_11", 3.024e-5, "kg m^2", "positive", f"{SOLO} FL_UPPER_LEG izz (along the leg)", "link 2, along"),
    Parameter("I2_22", 4.1107e-4, "kg m^2", "positive", f"{SOLO} FL_UPPER_LEG ixx", "link 2, in-plane normal"),
    Parameter("I2_33", 4.1193e-4, "kg m^2", "positive", f"{SOLO} FL_UPPER_LEG iyy (about HFE)", "link 2, joint axis"),
    Parameter("I3_11", 2.16e-6, "kg m^2", "positive", f"{SOLO} FL_LOWER_LEG izz", "link 3, along"),
    Parameter("I3_22", 1.2024e-4, "kg m^2", "positive", f"{SOLO} FL_LOWER_LEG ixx", "link 3, in-plane normal"),
    Parameter("I3_33", 1.2029e-4, "kg m^2", "positive", f"{SOLO} FL_LOWER_LEG iyy (about KFE)", "link 3, joint axis"),
    Parameter("I4_11", 5.3e-7, "kg m^2", "positive", f"{SOLO} FL_FOOT izz", "link 4, along"),
    Parameter("I4_22", 5.7e-7, "kg m^2", "positive", f"{SOLO} FL_FOOT ixx", "link 4, in-plane normal"),
    Parameter("I4_33", 8.4e-7, "kg m^2", "positive", f"{SOLO} FL_FOOT iyy", "link 4, joint axis"),
    Parameter("k4", 2.0, "N m/rad", "nonnegative", f"{CHOSEN}: ~0.15 rad deflection under the stance load",
              "foot spring stiffness", target="plant"),
    Parameter("q40", 0.0, "rad", "any", f"{CHOSEN}: foot in line with the shank at rest", "foot spring rest angle",
              target="plant"),
    Parameter("c4", 0.002, "N m s/rad", "nonnegative", f"{CHOSEN}: damping ratio ~0.4 of the free foot",
              "foot spring damping (URDF joint damping of the foot)"),
    Parameter("g", 9.81, "m/s^2", "nonnegative", "standard gravity", "gravity, along E3 (down)", target="model"),
)

# Pinocchio world (z up) <-> the paper's E (E3 down), and the URDF body link <-> e0: the same flip
P = np.diag([1.0, -1.0, -1.0])
LEG_JOINTS = ("shoulder", "hip", "knee", "foot")
COORDINATES = FloatingBaseMap(("R01", "R02", "R03", "phi", "theta", "psi"),
                              JointCoordinateMap(names=("q1", "q2", "q3", "q4"), joints=LEG_JOINTS),
                              world=P, body=P)
FOOT_FRAME = "foot_tip"


def plant_extras(mech) -> dict:
    """The foot spring (stiffness k4, rest angle q40); its damper c4 is the foot joint's URDF damping,
    applied by the Plant with the joint friction (off in friction=False scenarios such as passive)."""
    return {"elements": [JointSpring("foot", k=mech.params["k4"], theta0=mech.params["q40"])]}


# ================================ kinematics of the paper =====================================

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


def _leg_kinematics(mech, qleg):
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
        Xq, n, J = _leg_kinematics(mech, q)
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
        X, n, _ = _leg_kinematics(mech, q)
        return {"joints": dict(zip(LEG_JOINTS, q.tolist())),
                "coordinates": dict(zip(("q1", "q2", "q3", "q4"), q.tolist())),
                "branch": str(Branch.parse(branch)), "target": [float(x) for x in target],
                "foot_angle": float(foot_angle),
                "fk_error_m": float(np.linalg.norm(X - np.asarray(target, dtype=float))),
                "foot_angle_error": abs(n - float(foot_angle))}


# ======================== Newton-Euler recursion of the paper (eqs. 5-17) =======================

def newton_euler(params, p, pd, pdd, F_G=(0.0, 0.0, 0.0), eq6_as_printed: bool = False) -> np.ndarray:
    """Joint torques (tau1..tau4) [N m] from eqs. 5-8, written from the paper's definitions alone
    (no Pinocchio): frames of eqs. 11, 13, 15, angular velocities of eqs. 12, 14, 16, 17, centre-of-mass
    positions of eq. 9 differentiated twice, gravity G_i = m_i g E3, ground force F_G at the foot tip
    (E components [N]). p, pd, pdd: paper coordinates and their first and second time derivatives.
    tau1 is the e11 component of eq. 8's vector, tau_i (i = 2, 3, 4) the e_i3 components of eqs. 7, 6, 5.
    Erratum: eq. 6 (the knee) as printed drops -(x3 + x4) x F_G, which eqs. 5, 7, 8 and eq. 23's row 3
    have; it is included unless ``eq6_as_printed`` (then tau3 lacks the ground force's moment).
    """
    p, pd, pdd = (np.asarray(x, dtype=float) for x in (p, pd, pdd))
    F_G = np.asarray(F_G, dtype=float)
    g = params["g"]
    phi, theta, _ = p[3:6]
    dphi, dtheta, _ = pd[3:6]
    A0 = A01(*p[3:6])
    W = omega0_matrix(phi, theta)
    Wdot = omega0_matrix_rate(phi, theta, dphi, dtheta)
    # body: omega0 and alpha0 = d omega0/dt (eq. 25) in E components
    w = A0.T @ W @ pd[3:6]
    alpha = A0.T @ (W @ pdd[3:6] + Wdot @ pd[3:6])
    # rows of A_{i,E}: the unit vectors of frame i in E components
    frames = []
    A = A10(p[6]) @ A0
    frames.append(A)
    for i in (7, 8, 9):
        A = A_joint(p[i]) @ A
        frames.append(A)
    axes = [frames[0][0]] + [frames[k][2] for k in (1, 2, 3)]          # e11, e23, e33, e43
    L = [params["L1"], params["L2"], params["L3"], params["L4"]]
    xC = [params["xC1"], params["xC2"], params["xC3"], params["xC4"]]
    m = [params["m1"], params["m2"], params["m3"], params["m4"]]
    Idiag = [np.array([params[f"I{i}_11"], params[f"I{i}_22"], params[f"I{i}_33"]]) for i in (1, 2, 3, 4)]
    X0 = A0.T @ np.array([params["X01"], params["X02"], params["X03"]])
    # acceleration of the shoulder point (eq. 26): R0'' + alpha0 x X0 + omega0 x (omega0 x X0)
    a_joint = pdd[:3] + np.cross(alpha, X0) + np.cross(w, np.cross(w, X0))
    omegas, alphas, a_com, x, xc = [], [], [], [], []
    for i in range(4):
        e1 = frames[i][0]
        Omega = pd[6 + i] * axes[i]
        alpha = alpha + pdd[6 + i] * axes[i] + np.cross(w, Omega)      # d/dt of eq. 17
        w = w + Omega                                                  # eq. 17
        xi, xci = L[i] * e1, xC[i] * e1
        a_com.append(a_joint + np.cross(alpha, xci) + np.cross(w, np.cross(w, xci)))
        a_joint = a_joint + np.cross(alpha, xi) + np.cross(w, np.cross(w, xi))
        omegas.append(w.copy())
        alphas.append(alpha.copy())
        x.append(xi)
        xc.append(xci)
    tau = np.zeros(4)
    E3 = np.array([0.0, 0.0, 1.0])
    for i in range(4):        # eq. 8 (i = 0), 7, 6, 5: links i..4 about joint i
        total = np.zeros(3)
        for j in range(i, 4):
            Ij = frames[j].T @ np.diag(Idiag[j]) @ frames[j]           # inertia tensor in E
            dH = Ij @ alphas[j] + np.cross(omegas[j], Ij @ omegas[j])  # d(I_j . omega_j)/dt
            r = sum(x[i:j], np.zeros(3)) + xc[j]                        # x_i + ... + x_{j-1} + x_Cj
            total += dH + np.cross(r, m[j] * a_com[j] - m[j] * g * E3)
        if not (eq6_as_printed and i == 2):     # i = 2: eq. 6, the knee
            total -= np.cross(sum(x[i:], np.zeros(3)), F_G)
        tau[i] = total @ axes[i]
    return tau


def omega0_matrix_rate(phi, theta, dphi, dtheta):
    """d/dt of ``omega0_matrix(phi, theta)`` (3 x 3) at the Euler rates dphi, dtheta [rad/s]."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    return (np.array([[0, 0, 0], [0, -sf, cf * ct], [0, -cf, -sf * ct]]) * dphi
            + np.array([[0, 0, -ct], [0, 0, -sf * st], [0, 0, -cf * st]]) * dtheta)


def _paper_kinematics(params, p, pd, pdd):
    """E components from the paper's definitions (eqs. 9, 11-17): body rate omega0 and its derivative
    alpha0, the frames' unit vectors (rows of A_{i,E}, i = 1..4), the joint axes e11, e23, e33, e43,
    the link vectors x_i = L_i e_i1 and x_Ci = x_Ci e_i1, and the relative rates Omega_i = q_i' axis_i."""
    phi, theta, _ = p[3:6]
    dphi, dtheta, _ = pd[3:6]
    A0 = A01(*p[3:6])
    W = omega0_matrix(phi, theta)
    Wdot = omega0_matrix_rate(phi, theta, dphi, dtheta)
    frames, A = [], A10(p[6]) @ A0
    frames.append(A)
    for i in (7, 8, 9):
        A = A_joint(p[i]) @ A
        frames.append(A)
    axes = [frames[0][0]] + [frames[k][2] for k in (1, 2, 3)]
    L = [params[f"L{i}"] for i in (1, 2, 3, 4)]
    xC = [params[f"xC{i}"] for i in (1, 2, 3, 4)]
    return {"w0": A0.T @ W @ pd[3:6], "alpha0": A0.T @ (W @ pdd[3:6] + Wdot @ pd[3:6]), "A0": A0,
            "frames": frames, "axes": axes, "x": [L[i] * frames[i][0] for i in range(4)],
            "xc": [xC[i] * frames[i][0] for i in range(4)], "Omega": [pd[6 + i] * axes[i] for i in range(4)]}


def base_motion_terms(params, p, pd, pdd, q4_as_printed: bool = True) -> dict:
    """Eqs. 25-39, the leg's base-motion terms, as printed (E components; p, pd, pdd: paper coordinates
    and their derivatives; the leg's accelerations do not enter). Keys: a0 (eq. 25), a1 (eq. 26), p1,
    p2, p3, p4 (eqs. 27-30; eq. 28, p2, is missing from the transcription and follows the pattern of
    eqs. 27, 29, 30), Q1..Q4 (eqs. 31-34), d1..d4 (eqs. 35-38, vectors) and d1_axis..d4_axis (eq. 39:
    each d_i along its joint's motor axis e11, e23, e33, e43 [N m]).
    Erratum: eq. 34's last bracket has I3 where I4 belongs; ``q4_as_printed=False`` corrects it."""
    p, pd, pdd = (np.asarray(x, dtype=float) for x in (p, pd, pdd))
    k = _paper_kinematics(params, p, pd, pdd)
    w0, a0, x, xc, Om = k["w0"], k["alpha0"], k["x"], k["xc"], k["Omega"]
    m = [params[f"m{i}"] for i in (1, 2, 3, 4)]
    inertia = [k["frames"][i].T @ np.diag([params[f"I{i + 1}_{a}"] for a in ("11", "22", "33")]) @ k["frames"][i]
               for i in range(4)]

    def cr(u):                       # the tensor u x I as the matrix [u]x
        return np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    X0 = k["A0"].T @ np.array([params["X01"], params["X02"], params["X03"]])
    out = {"a0": a0, "a1": pdd[:3] + np.cross(a0, X0) + np.cross(w0, np.cross(w0, X0))}   # eqs. 25, 26
    for i in range(4):               # eqs. 27-30: r = x_1 + ... + x_i-1 + x_Ci, its rate relative to e0
        r = sum(x[:i], np.zeros(3)) + xc[i]
        rel = sum((np.cross(Om[j], sum(x[j:i], np.zeros(3)) + xc[i]) for j in range(i + 1)), np.zeros(3))
        out[f"p{i + 1}"] = (out["a1"] + np.cross(a0, r) + np.cross(w0, np.cross(w0, r))
                            + 2 * np.cross(w0, rel))
    for i in range(4):               # eqs. 31-34
        Om_sum = sum(Om[:i + 1], np.zeros(3))
        I_i = inertia[i]
        I_last = inertia[2] if (i == 3 and q4_as_printed) else I_i
        out[f"Q{i + 1}"] = (I_i @ (a0 + np.cross(w0, Om_sum)) + (cr(w0) @ I_i - I_i @ cr(w0)) @ (w0 + Om_sum)
                            + (cr(Om_sum) @ I_last - I_last @ cr(Om_sum)) @ w0)
    for i in range(4):               # eqs. 35-38: links i..4 about joint i
        d = np.zeros(3)
        for j in range(i, 4):
            d -= out[f"Q{j + 1}"] + m[j] * np.cross(sum(x[i:j], np.zeros(3)) + xc[j], out[f"p{j + 1}"])
        out[f"d{i + 1}"] = d
        out[f"d{i + 1}_axis"] = float(d @ k["axes"][i])      # eq. 39
    return out


def paper_equations(mech):
    """The paper's equations of motion (eqs. 5-8, ``newton_euler``, eq. 6 corrected) as
    acceleration(p, pd, u, body_acc=None, F_G=(0, 0, 0)) -> pdd (10,) [m/s^2, rad/s^2].

    The paper's equations assume a prescribed body motion: they give the joint torques for a given
    motion of the body (R0, phi, theta, psi), not the body's acceleration. So the body's six
    accelerations are an input (body_acc, default 0: the body at constant rates) returned as given,
    and the leg's four follow from tau(q'') = (tau1, tau2, tau3, foot spring -k4 (q4 - q40)) with u =
    (tau1, tau2, tau3) [N m] and the ground force F_G [N, E components] at the foot tip; tau is
    affine in the leg's accelerations, its matrix formed from five evaluations. Foot damper c4 off
    (the joint friction's, as the other mechanisms' paper equations)."""
    params = dict(mech.params)

    def acceleration(p, pd, u, body_acc=None, F_G=(0.0, 0.0, 0.0)):
        p, pd = np.asarray(p, dtype=float), np.asarray(pd, dtype=float)
        pdd = np.zeros(10)
        pdd[:6] = 0.0 if body_acc is None else np.asarray(body_acc, dtype=float)
        b = newton_euler(params, p, pd, pdd, F_G)
        H = np.empty((4, 4))
        for k in range(4):
            e = pdd.copy()
            e[6 + k] = 1.0
            H[:, k] = newton_euler(params, p, pd, e, F_G) - b
        tau = np.array([*np.asarray(u, dtype=float), -params["k4"] * (p[9] - params["q40"])])
        pdd[6:] = np.linalg.solve(H, tau - b)
        return pdd
    return acceleration


def pinocchio_torques(mech, p, pd, pdd, F_G=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Pinocchio's rnea (free-flyer base acceleration included) with the ground force F_G (E
    components [N]) at the foot tip, joint rows only."""
    model, data = mech.model, mech.data
    q, v = COORDINATES.to_model(model, p, pd)
    a = COORDINATES.acceleration_to_model(model, p, pd, pdd)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    fid = model.getFrameId(FOOT_FRAME)
    jid = model.frames[fid].parentJoint
    R = data.oMi[jid].rotation
    f_local = R.T @ (P @ np.asarray(F_G, dtype=float))
    r_local = model.frames[fid].placement.translation
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[jid] = pin.Force(f_local, np.cross(r_local, f_local))
    return pin.rnea(model, data, q, v, a, fext)[6:10]


# ========================================= scenarios ==========================================

def smooth_step(t, t0, t1):
    """Minimum-jerk 0 -> 1 over [t0, t1] and its first two derivatives [1, 1/s, 1/s^2]."""
    if t <= t0:
        return 0.0, 0.0, 0.0
    if t >= t1:
        return 1.0, 0.0, 0.0
    T = t1 - t0
    x = (t - t0) / T
    return (10 * x ** 3 - 15 * x ** 4 + 6 * x ** 5, (30 * x ** 2 - 60 * x ** 3 + 30 * x ** 4) / T,
            (60 * x - 180 * x ** 2 + 120 * x ** 3) / T ** 2)


def base_motion(mech, fn):
    """A PrescribedMotion of the free-flyer root from fn(t) -> (p, p', p'') of the paper's six base
    coordinates (R01, R02, R03 [m], phi, theta, psi [rad]) and their derivatives."""
    from ..plant import PrescribedMotion
    model = mech.model

    def motion(t):
        p6, pd6, pdd6 = (np.asarray(x, dtype=float) for x in fn(t))
        p, pd, pdd = (np.concatenate([x, np.zeros(4)]) for x in (p6, pd6, pdd6))
        q, v = COORDINATES.to_model(model, p, pd)
        a = COORDINATES.acceleration_to_model(model, p, pd, pdd)
        return q[:7], v[:6], a[:6]

    return PrescribedMotion("root_joint", motion)


def body_relative_target(params, p6, foothold):
    """X_d (e0, from the shoulder, eq. 40) of a foothold R_d (E) for the body at p6."""
    X0 = np.array([params["X01"], params["X02"], params["X03"]])
    return A01(*p6[3:6]) @ (np.asarray(foothold) - np.asarray(p6[:3])) - X0


# Ground contact (stance): compliant, chosen because (1) the Plant's force-element path and both
# integrators take it as it is, with lift-off and touchdown happening by themselves (a rigid
# constraint would need a switched constraint set and impact maps), (2) its energy is a potential
# and its losses are counted, so the energy balance check covers the contact, and (3) the foot
# spring it loads is itself compliant. k: 1 mm of penetration under 20 N; c: about critical for
# the foot's effective mass (~0.05 kg); mu 0.8 (rubber foot on a hard floor, a typical value);
# v_eps 0.01 m/s: regularised Coulomb, a planted foot creeps at most ~v_eps |F_t| / (mu F_n).
CONTACT = {"k": 2.0e4, "c": 10.0, "mu": 0.8, "v_eps": 0.05}
# stance posture (rad): thigh up and out, shank down, the foot inclined 0.6 rad from the vertical
# with the spring at its rest angle (q4 = q40): the ground force then has a lever about the ankle
STANCE_POSTURE = (0.0, 2.0, -2.6)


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


def _ik_reference(params, target_fn, branch, t_end, samples=1201):
    """r(t), r'(t) of the actuated joints from eq. 43 (free foot at its rest angle) along a
    body-relative target X_d(t), t in [0, t_end]: the IK solved at ``samples`` times and
    interpolated by a cubic spline (r' its derivative; interpolation error ~(t_end/samples)^4 times the
    fourth derivative,
    below 1e-9 rad here), so that the controller does not iterate eq. 43 at every integrator stage."""
    from scipy.interpolate import CubicSpline
    ts = np.linspace(0.0, t_end, samples)
    Q = np.unwrap(np.array([ik_free_foot(params, target_fn(t), branch)[:3] for t in ts]), axis=0)
    spline = CubicSpline(ts, Q, axis=0)
    dspline = spline.derivative()

    def ref(t):
        t = min(max(t, 0.0), t_end)
        return spline(t), dspline(t)
    return ref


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


def _control_period(rate):
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not (math.isfinite(rate) and rate > 0):
        raise ZooError(f"control rate {rate!r} Hz is not allowed; it must be a number > 0")
    return 1.0 / float(rate)


def stance(mech, load_fraction: float = 0.25, drop: float = 0.03, kp: float = 20.0, kd: float = 0.3,
           t_final: float = 0.7, dt: float = 5e-5, rate: float = 1000.0) -> Scenario:
    """The body, prescribed, descends `drop` [m] in 0.3 s and plants the foot at an IK foothold; the leg
    (PD + gravity compensation, kp [N m/rad], kd [N m s/rad]) then presses with a feedforward -J^T F_des
    ramped in over 0.35-0.55 s, F_des = the leg's weight + `load_fraction` of the body's (Solo stands on
    four legs: 0.25), carried through the sprung foot (compliant ground contact with friction cone).
    rate: control rate [Hz] (zero-order hold; 1 kHz, the usual torque-loop rate of legged robots)."""
    from ..control import JointPD
    prm = mech.params
    if not (0 <= load_fraction <= 1 and drop > 0):
        raise ZooError(f"stance: load_fraction {load_fraction!r} must be in [0, 1] and drop {drop!r} m > 0")
    qleg = np.array([*STANCE_POSTURE, prm["q40"]])
    X = foot_position(prm, qleg)
    n = math.cos(qleg[1:].sum())
    branch = Branch(shoulder=1 if X[1] * math.cos(qleg[0]) - X[0] * math.sin(qleg[0]) >= 0 else -1,
                    knee=int(np.sign(math.sin(qleg[2]))) or 1, foot=int(np.sign(math.sin(qleg[1:].sum()))) or 1)
    height = X[2] + prm["X03"]          # body COM above the ground when the foot just touches
    R0_end = np.array([0.0, 0.0, -height])
    foothold = R0_end + np.array([prm["X01"], prm["X02"], prm["X03"]]) + X
    foothold[2] = 0.0

    def body(t):
        s, sd, sdd = smooth_step(t, 0.0, 0.3)
        return (np.array([0.0, 0.0, -height - drop * (1 - s), 0.0, 0.0, 0.0]),
                np.array([0.0, 0.0, drop * sd, 0, 0, 0]), np.array([0.0, 0.0, drop * sdd, 0, 0, 0]))

    p_end = body(1.0)[0]
    q_free = ik_closed_form(prm, body_relative_target(prm, p_end, foothold), n, branch)
    model = mech.model
    data = model.createData()
    fid = model.getFrameId(FOOT_FRAME)
    leg_mass = sum(prm[f"m{i}"] for i in (1, 2, 3, 4))
    F_des = (leg_mass + load_fraction * prm["m0"]) * prm["g"]
    # the PD setpoint moves from the free posture (foot touching, spring at rest) to the loaded one
    # (spring deflected, foot pressed in) as the load comes on, so that the joints end on target
    q_load = loaded_posture(mech, p_end, foothold, [0.0, 0.0, -F_des], q_free, branch)

    def reference(t):
        s, sd, _ = smooth_step(t, 0.35, 0.55)
        return q_free[:3] + s * (q_load[:3] - q_free[:3]), sd * (q_load[:3] - q_free[:3])

    def feedforward(t, q, v):
        ramp = smooth_step(t, 0.35, 0.55)[0]
        if ramp == 0.0:
            return np.zeros(3)
        pin.computeJointJacobians(model, data, q)
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, 6:9]
        return -J.T @ np.array([0.0, 0.0, ramp * F_des])

    ctrl = JointPD(mech, reference, kp=kp, kd=kd, feedforward=feedforward)
    p0 = np.concatenate([body(0.0)[0], q_free])
    from ..inputs import ZeroOrderHold
    sc = Scenario("stance", stance.__doc__, p0=p0.tolist(), pd0=[0.0] * 10, t_final=t_final, dt=dt,
                  inputs=ZeroOrderHold(ctrl, _control_period(rate)), elements=(GroundContact(FOOT_FRAME, **CONTACT),),
                  prescribed=base_motion(mech, body),
                  extras={"foothold": foothold, "foot_angle": n, "supported_force": F_des, "branch": str(branch),
                          "q_free": q_free, "q_loaded": q_load})
    return sc


def swing(mech, duration: float = 0.6, step: float = 0.12, lift: float = 0.05, accel: float = 1.0,
          yaw: float = 0.3, roll: float = 0.1, kp: float = 20.0, kd: float = 0.3,
          dt: float = 1e-3, rate: float = 1000.0) -> Scenario:
    """Swing phase: the body (prescribed) accelerates forward at `accel` [m/s^2] and yaws/rolls
    (amplitudes `yaw`, `roll` [rad], one period over the swing) while the leg, by joint-space PD with
    gravity compensation (kp [N m/rad], kd [N m s/rad]), tracks the IK (eq. 43) of a swing path:
    the foot moves `step` [m] from behind to ahead of its mid point and lifts `lift` [m]
    (minimum-jerk in time, over `duration` [s]); the passive foot is held at its spring's rest angle,
    so n_d3 is the one that gives q4 = q40 (``ik_free_foot``). dt: RK4 step [s]; rate: control
    rate [Hz] (zero-order hold)."""
    from ..control import JointPD
    prm = mech.params
    branch = Branch()
    mid = np.array([0.0, 0.12, 0.28])
    w = 2 * math.pi / duration

    def target(t):
        s = smooth_step(t, 0.0, duration)[0]
        return mid + np.array([step * (s - 0.5), 0.0, -lift * math.sin(math.pi * s)])

    def body(t):
        return (np.array([0.5 * accel * t * t, 0.0, -0.6, roll * math.sin(w * t), 0.0, yaw * math.sin(w * t)]),
                np.array([accel * t, 0.0, 0.0, roll * w * math.cos(w * t), 0.0, yaw * w * math.cos(w * t)]),
                np.array([accel, 0.0, 0.0, -roll * w * w * math.sin(w * t), 0.0, -yaw * w * w * math.sin(w * t)]))

    ref = _ik_reference(prm, target, branch, duration)
    ctrl = JointPD(mech, ref, kp=kp, kd=kd)
    q0 = ik_free_foot(prm, target(0.0), branch)
    p0 = np.concatenate([body(0.0)[0], q0])
    pd0 = np.concatenate([body(0.0)[1], np.zeros(4)])
    from ..inputs import ZeroOrderHold
    sc = Scenario("swing", swing.__doc__, p0=p0.tolist(), pd0=pd0.tolist(), t_final=duration, dt=dt,
                  inputs=ZeroOrderHold(ctrl, _control_period(rate)), prescribed=base_motion(mech, body),
                  extras={"target": target, "reference": ref})
    return sc


def passive(mech) -> Scenario:
    """Free-floating in zero gravity, no contact, no damping; released tumbling (body rates ~1 rad/s,
    joint rates ~2 rad/s): momentum about the COM and energy are conserved. RK4 step 5e-5 s: the
    7 g foot on its spring is a fast mode (energy drift 1.3e-7 in 0.2 s; 0.22 at 1 ms)."""
    p0 = [0.0, 0.0, -0.5, 0.1, -0.05, 0.2, 0.3, 1.2, -1.5, 0.3]
    pd0 = [0.2, -0.1, 0.3, 0.8, -0.6, 1.0, 1.5, -2.0, 2.5, -3.0]
    return Scenario("passive", passive.__doc__, p0=p0, pd0=pd0, t_final=2.0, dt=5e-5, friction=False,
                    params={"g": 0.0})


# ==============================================================================================
# Printed terms of the paper, for the cross-check (kind "quantity"; lagrangian_zoo.crosscheck)
#
# Transcribed from the paper's eqs. 9, 11-17 and 20-24 in sympy syntax over the paper coordinates
# (R01 R02 R03 phi theta psi q1..q4), their rates (d + name) and the parameters above. Each term
# is compared with a reference computed from Pinocchio on the URDF (frames, velocities, CRBA, RNEA,
# the foot's frame Jacobian), never from these formulas. Where the transcription is garbled, the
# term is "unreadable" (what can be read is kept) and reconstructed from the paper's own
# definitions (eqs. 19-20: alpha, beta, J, K); where it is legible but wrong, a correction says why.
#
# Readings (stated in the model card, with the counts of each): beta13 = L4 S234 and beta23 = L4 C234
# follow the printed pattern of eq. 19 (their definitions are lost in the transcription), the gammas
# are read from the printed entries (_DEF); eq. 22's product vector: joint rates (chosen) or link
# rates; eq. 23's F_G: on the foot's axes (chosen) or the shoulder's (e11, e12, e13), both with one
# entry in row 1's column 3; the gravity vector of eq. 24 is the gravity acceleration resolved on
# (e13, e11, e12), the order that puts row 1's one entry in column 1 and rows 2-4's in columns 2-3.
# ==============================================================================================

_S = {"S2": "sin(q2)", "C2": "cos(q2)", "S23": "sin(q2 + q3)", "C23": "cos(q2 + q3)",
      "S234": "sin(q2 + q3 + q4)", "C234": "cos(q2 + q3 + q4)"}
_DEF = {  # eq. 19 (and the pattern for beta13, beta23)
    "alpha11": "xC2*S2", "alpha21": "xC2*C2", "alpha12": "xC3*S23", "alpha22": "xC3*C23",
    "alpha13": "xC4*S234", "alpha23": "xC4*C234", "beta11": "L2*S2", "beta21": "L2*C2",
    "beta12": "L3*S23", "beta22": "L3*C23", "beta13": "L4*S234", "beta23": "L4*C234",
    # eq. 20
    "J1": "(I4_33 + m4*xC4**2)", "J2": "(I4_33 + m4*xC4**2 + I3_33 + m3*xC3**2)",
    "J3": "(I4_33 + m4*xC4**2 + I3_33 + m3*xC3**2 + I2_33 + m2*xC2**2)",
    # the gammas of eqs. 21-23 are never defined in the transcription (the text after eq. 19 is lost).
    # Read from the printed entries themselves: lever arms of the links' relative angles, gamma1k the
    # sines, gamma2k the cosines (k = 1: shank-foot, 2: thigh-foot, 3: thigh-shank), gamma14 = L4. With
    # these, eq. 23 in the foot frame agrees entry by entry, and eq. 22's b26, b27, b35 in joint rates
    # show the pattern of the Christoffel terms (model card, "Readings").
    "gamma11": "L3*sin(q4)", "gamma12": "L2*sin(q3 + q4)", "gamma13": "L2*sin(q3)",
    "gamma21": "L3*cos(q4)", "gamma22": "L2*cos(q3 + q4)", "gamma23": "L2*cos(q3)", "gamma14": "L4",
}


def _expand(text: str) -> str:
    """The paper's abbreviations (eqs. 19-20) written out, so every term is over coordinates and
    parameters only."""
    import re
    for key in sorted(_DEF, key=len, reverse=True):
        text = re.sub(rf"\b{key}\b", f"({_DEF[key]})", text)
    for key in sorted(_S, key=len, reverse=True):
        text = re.sub(rf"\b{key}\b", _S[key], text)
    return text


# eq. 11's three printed factors multiplied out (by hand; the check compares each entry)
_A01 = (("cos(theta)*cos(psi)", "cos(theta)*sin(psi)", "-sin(theta)"),
        ("sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi)", "sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi)",
         "sin(phi)*cos(theta)"),
        ("cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi)", "cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi)",
         "cos(phi)*cos(theta)"))


_OMEGA0 = ("dphi - dpsi*sin(theta)", "dtheta*cos(phi) + dpsi*sin(phi)*cos(theta)",
           "dpsi*cos(phi)*cos(theta) - dtheta*sin(phi)")                  # eq. 12
_A10 = {"11": "0", "12": "0", "13": "1", "21": "-sin(q1)", "22": "cos(q1)", "23": "0"}  # eq. 13, rows 1-2
_A10_ROW3 = ("-cos(q1)", "-sin(q1)", "0")   # reconstructed: e13 = e11 x e12
_AJ = {"11": "cos({q})", "12": "sin({q})", "13": "0", "21": "-sin({q})", "22": "cos({q})", "23": "0",
       "31": "0", "32": "0", "33": "1"}                                      # eq. 15


def _omega_chain():
    """Eq. 17 with eqs. 12, 14, 16: omega_i in e0 components (e11 = e03; e_i3 = e13 = (-c1, -s1, 0))."""
    out = {}
    for i in (1, 2, 3, 4):
        rates = " + ".join(f"dq{k}" for k in range(2, i + 1))
        w = list(_OMEGA0)
        w[2] = f"{w[2]} + dq1"
        if i > 1:
            w[0] = f"{w[0]} - ({rates})*cos(q1)"
            w[1] = f"{w[1]} - ({rates})*sin(q1)"
        for k in range(3):
            out[f"omega{i}_{k + 1}"] = w[k]
    return out


def _com_terms():
    """Eq. 9, R_Ci = R0 + X0 + sum x_j + x_Ci, E components: x_1 = L1 e11, x_i = L_i e_i1 with
    e_i1 = C e11 + S e12 from eqs. 13, 15 (rows 1-2 of eq. 13 only), e0 -> E by eq. 11 (A01^T)."""
    angles = ("", "q2", "q2 + q3", "q2 + q3 + q4")
    out = {}
    for i in range(4):
        # the point in e0 components: along e11 = e03 (vertical) and e12 = (-s1, c1, 0) (horizontal)
        vert = [f"L{j + 1}*cos({angles[j]})" if j else "L1" for j in range(i)]
        horiz = [f"L{j + 1}*sin({angles[j]})" for j in range(1, i)]
        vert.append(f"xC{i + 1}*cos({angles[i]})" if i else "xC1")
        if i:
            horiz.append(f"xC{i + 1}*sin({angles[i]})")
        h = "(" + " + ".join(horiz) + ")" if horiz else "0"
        r = (f"(X01 - sin(q1)*{h})", f"(X02 + cos(q1)*{h})", f"(X03 + {' + '.join(vert)})")
        for k in range(3):
            terms = " + ".join(f"({_A01[j][k]})*{r[j]}" for j in range(3))
            out[f"RC{i + 1}_{k + 1}"] = f"R0{k + 1} + {terms}"
    return out


# eq. 21: H; eq. 20 K's enter B only
_H = {
    "11": None, "12": "0", "13": "0", "14": "0",
    "22": None, "23": None, "24": None, "33": None, "34": None, "44": "I4_33 + m4*xC4**2",
}
_H_UNREADABLE = {
    "11": "b11 = I1,11 + I2,11 C1^2 + I3,12 S2^2 + m1 s11^2 + I3,11 C11^2 + I3,12 S21^2 + m2(t11 + t12 + t13 + t14)^2",
    "22": "J3 + m3(L1^2 + 2 xCI tII) + m4[L1^2 + L3^2 + 2(L3 tII + xC4(t24 + tII))] (the gamma/tau are never defined)",
    "23": "J1 + m4 L3^2 + (m1 xC1 + m4 L2) g23 + m4 xC4(2 g11 + g22) (printed as h12; gammas undefined)",
    "24": "J1 + m4 xC4(g21 + g21) (printed as h42 = h14)",
    "33": "J1 + m4(L3^2 + 2 xC4 g11) (printed as h13)",
    "34": "I1 + m4 xC4 g21 (printed as n43 h34)",
}
# reading "gammas" of h23, h24, h33, h34: the printed texts taken as the entries they stand beside (their
# labels h12, h42 = h14, h13, n43 h34 are garbled), "I1" (undefined: a random symbol) as printed
_H_GAMMA = {
    "23": ("J1 + m4*L3**2 + (m1*xC1 + m4*L2)*gamma23 + m4*xC4*(2*gamma11 + gamma22)",
           "J2 (not J1), m3 xC3 + m4 L3 (not m1 xC1 + m4 L2) and gamma21 (not gamma11): four misprints"),
    "24": ("J1 + m4*xC4*(gamma21 + gamma21)", "gamma22 + gamma21: the second gamma21 is gamma22"),
    "33": ("J1 + m4*(L3**2 + 2*xC4*gamma11)", "J2 (not J1) and gamma21 (not gamma11)"),
    "34": ("I1 + m4*xC4*gamma21", "J1 printed as I1 (undefined)"),
}
_H_RECON = {   # from eqs. 19-20 and the links of eq. 9 (the shoulder axis e11, the planar hip-knee-foot)
    "11": "I1_11 + I2_11*C2**2 + I2_22*S2**2 + I3_11*C23**2 + I3_22*S23**2 + I4_11*C234**2 + I4_22*S234**2"
          " + m2*alpha11**2 + m3*(beta11 + alpha12)**2 + m4*(beta11 + beta12 + alpha13)**2",
    "22": "J3 + m3*(L2**2 + 2*L2*xC3*cos(q3)) + m4*(L2**2 + L3**2 + 2*(L2*L3*cos(q3) + xC4*(L2*cos(q3 + q4)"
          " + L3*cos(q4))))",
    "23": "J2 + m4*L3**2 + (m3*xC3 + m4*L3)*L2*cos(q3) + m4*xC4*(2*L3*cos(q4) + L2*cos(q3 + q4))",
    "24": "J1 + m4*xC4*(L2*cos(q3 + q4) + L3*cos(q4))",
    "33": "J2 + m4*(L3**2 + 2*xC4*L3*cos(q4))",
    "34": "J1 + m4*xC4*L3*cos(q4)",
}
# eq. 23, reading "e1 frame": F_G on (e11, e12, e13); tau = ... + A F_G
_A = {"11": "0", "12": "0", "13": "-beta11 - beta12 - beta13", "21": None, "22": None, "23": "0",
      "31": None, "32": None, "33": "0", "41": "0", "42": None, "43": "0"}
_A_UNREADABLE = {"21": "a2 = g11 + g12 (gamma undefined)", "22": "a3 = g21 + g22 + g14",
                 "31": "a4 = g11", "32": "a5 = g21 + g14", "42": "a6 = g14"}
_A_RECON = {"21": "beta11 + beta12 + beta13", "22": "-(beta21 + beta22 + beta23)",
            "31": "beta12 + beta13", "32": "-(beta22 + beta23)", "42": "-beta23"}
# eq. 23, reading "foot frame" (chosen): F_G on the foot's axes (e41, e42, e43), the frame of the foot's
# force sensor (Fig. 1), and tau + A F_G = ... (A = J^T of the foot tip): every printed entry of rows
# 2-4 reads with the gammas above; a force along e41 has no lever about the ankle (A_41 = 0)
_A_FOOT = {"11": "0", "12": "0", "13": "-beta11 - beta12 - beta13", "21": "gamma11 + gamma12",
           "22": "gamma21 + gamma22 + gamma14", "23": "0", "31": "gamma11", "32": "gamma21 + gamma14", "33": "0",
           "41": "0", "42": "gamma14", "43": "0"}
_A_FOOT_CORR = {"13": ("beta11 + beta12 + beta13",
                       "row 1 of eq. 23 has the opposite sign convention from rows 2-4 (tau + A F_G = ...; with "
                       "rows 2-4's convention the shoulder's lever is +(beta11 + beta12 + beta13)); eq. 24's row 1 "
                       "has the same sign flip against its rows 2-4 (G_11)")}
# eq. 24: gravity acceleration on (e13, e11, e12); tau = ... + G g
_G = {"11": "m2*alpha11 + m2*(beta11 + alpha12) + m4*(beta11 + beta12 + alpha13)",
      "12": "0", "13": "0", "21": "0", "22": "g1", "23": None, "31": "0", "32": None,
      "33": "-m3*alpha22 - m4*(beta22 + alpha23)", "41": "0", "42": None, "43": None}
_G_UNREADABLE = {"23": "g2 = -m1 a21 - m2(b21 + a22) - m4(b12 + b22 + a23)",
                 "32": "g3 = m3 a12 + m4(b12 + a12)", "42": "g5 = -m4 a21 - m4 a22",
                 "43": "u_n = -m_n n_23 (g6)"}
_G1 = "m2*alpha11 + m3*(beta11 + alpha12) + m4*(beta11 + beta12 + alpha13)"
_G_RECON = {"23": "-m2*alpha21 - m3*(beta21 + alpha22) - m4*(beta21 + beta22 + alpha23)",
            "32": "m3*alpha12 + m4*(beta12 + alpha13)", "42": "m4*alpha13", "43": "-m4*alpha23"}


# eq. 22: B (4 x 7) times the velocity products; the product vector is not printed. Reading "link
# rates" (the other reading, "joint rates", is below and chosen): (q1'^2, q1'q2', q1'q3', q1'q4',
# w2^2, w3^2, w4^2) with w2 = q2', w3 = q2' + q3', w4 = q2' + q3' + q4'
# (the link rates of the hip-knee-foot plane): row 1's only entries are the q1' q_j' products of
# d(h11 q1')/dt, rows 2-4 the centrifugal q1'^2 of -(1/2) dh11/dq_i and the planar chain's, whose
# velocity terms are centripetal, w_k^2 only. K1..K3 of eq. 20.
_K = {"K1": "2*(I2_11 - I2_22)*S2*C2", "K2": "2*(I3_11 - I3_22)*S23*C23", "K3": "2*(I4_11 - I4_22)*S234*C234"}
_B = {
    "12": "K1 + K2 + K3 + 2*m2*alpha11*alpha21 + 2*m3*(beta11 + alpha12)*(beta21 + alpha22)"
          " + 2*m4*(beta11 + beta12 + alpha13)*(beta21 + beta22 + alpha23)",   # printed alpha32: read alpha23
    "13": "K2 + K1 + 2*m3*(beta11 + alpha12)*alpha22 + 2*m4*(beta11 + beta12 + alpha13)*(beta22 + alpha23)",
    "14": "K3 + 2*m4*(beta11 + beta12 + alpha12)*alpha22",
    "21": "1/2*(K1 + K2 + K3) - m2*alpha11*alpha21 - m3*(beta11 + alpha12)*(beta21 + alpha22)"
          " - m4*(beta11 + beta12 + alpha13)*(beta21 + beta22 + alpha23)",
    "31": "1/2*(K1 + K3) - m3*(beta11 + alpha12)*alpha22 - m4*(beta11 + beta12 + alpha13)*(beta11 + alpha23)",
    "41": "1/2*K3 - m4*(beta11 + beta12 + alpha13)*alpha22",
    "11": "0", "15": "0", "16": "0", "17": "0", "22": "0", "23": "0", "24": "0", "25": "0", "26": None,
    "27": None, "32": "0", "33": "0", "34": "0", "35": None, "36": "0", "37": "0", "42": "0", "43": "0",
    "44": "0", "45": None, "46": None, "47": None,
}
_B_CORR = {
    "12": ("-(K1 + K2 + K3) + 2*m2*alpha11*alpha21 + 2*m3*(beta11 + alpha12)*(beta21 + alpha22)"
           " + 2*m4*(beta11 + beta12 + alpha13)*(beta21 + beta22 + alpha23)",
           "b12 = dh11/dq2: the K's enter with the sign of b21 = -(1/2) dh11/dq2 (eq. 20's K_i = "
           "-d(I_i,11 C^2 + I_i,22 S^2)/dq2)"),
    "13": ("-(K2 + K3) + 2*m3*(beta11 + alpha12)*alpha22 + 2*m4*(beta11 + beta12 + alpha13)*(beta22 + alpha23)",
           "b13 = dh11/dq3: K3 (link 4 turns with q3), not K1, with the K's sign as in b12"),
    "14": ("-K3 + 2*m4*(beta11 + beta12 + alpha13)*alpha23",
           "b14 = dh11/dq4: alpha13 and alpha23 (link 4's COM), the K sign as in b12"),
    "31": ("1/2*(K2 + K3) - m3*(beta11 + alpha12)*alpha22 - m4*(beta11 + beta12 + alpha13)*(beta22 + alpha23)",
           "b31 = -(1/2) dh11/dq3 = -b13/2: K2 + K3 and beta22 (printed K1, beta11)"),
    "41": ("1/2*K3 - m4*(beta11 + beta12 + alpha13)*alpha23", "b41 = -b14/2: alpha23, not alpha22"),
    "25": (None, "printed 0, but the hip's centripetal acceleration L2 w2^2 carried by links 3 and 4 has "
           "the levers xC3 S3, L3 S3 + xC4 S34 about the hip (eq. 7)"),
    "36": (None, "printed 0, but link 4's COM is off the shank's line by xC4 S4: the shank's centripetal "
           "acceleration L3 w3^2 has a lever about the knee (eq. 6)"),
    "37": (None, "printed 0, but the foot's own centripetal acceleration xC4 w4^2 has the lever L3 S4 "
           "about the knee (eq. 6)"),
}
_B_UNREADABLE = {"26": "b28 = -2(m3 xC3 T13 + m4 xC4 T12)", "27": "b27 = -(m3 xC3 T13 + m4 xC4 T12)",
                 "35": "b35 = (m3 xC3 + m4 L3) g11 + m4 xC4 g12", "45": "b42 = m4 xC4(g11 + g12 + xC4)",
                 "46": "b46 = 2 m4 xC4(g11 + g12 + xC4)", "47": "b_st = m4 x_cs(g11 + g12 + x_cd)"}


def _centripetal(i, k):
    """Coefficient of w_k^2 in tau_i (i, k = 2..4) from eqs. 5-8: sum over links j >= i of
    m_j (s_i + ... + x_Cj) x (centripetal acceleration of C_j), the acceleration's w_k^2 part being
    -L_k e_k1 (k < j) or -x_Cj e_j1 (k = j); (e_l1 x e_k1) . e3 = sin(theta_k - theta_l)."""
    def angle(a, b):   # theta_b - theta_a of the links' absolute angles in the leg plane: (sign, sin)
        lo, hi = min(a, b), max(a, b)
        return (1 if b > a else -1), "sin(" + " + ".join(f"q{n}" for n in range(lo + 1, hi + 1)) + ")"
    text = ""
    for j in range(max(i, k), 5):
        acc = f"L{k}" if k < j else f"xC{j}"
        for l_ in range(i, j + 1):
            if l_ == k:
                continue
            lever = f"L{l_}" if l_ < j else f"xC{j}"
            sign, sn = angle(l_, k)
            text += (" - " if sign > 0 else " + ") + f"m{j}*{lever}*{acc}*{sn}"
    text = text.strip()
    return ("-" + text[2:] if text.startswith("- ") else text[2:]) if text else "0"


_B_RECON = {f"{i}{k + 3}": _centripetal(i, k) for i in (2, 3, 4) for k in (2, 3, 4)}
# the velocities that pick one column of the product vector (q1', q2', q3', q4')
_B_COLUMNS = {1: (1, 0, 0, 0), 5: (0, 1, -1, 0), 6: (0, 0, 1, -1), 7: (0, 0, 0, 1)}

# eq. 22, reading "joint rates" (chosen): the product vector is (q1'^2, q1'q2', q1'q3', q1'q4', q2'^2,
# q2'q3', q3'^2). Columns 1-4 read as in the link-rate reading; columns 5-7 as printed, with the gammas
# above. The vector has no q4' products: their coefficients in rows 2 and 3 are not zero, so the reading
# names six omitted entries b28 ... b3_10 (columns 8-10: q2'q4', q3'q4', q4'^2; row 4's are zero).
_B_JOINT = {"25": "0", "26": "-2*(m3*xC3*gamma13 + m4*xC4*gamma12)", "27": "-(m3*xC3*gamma13 + m4*xC4*gamma12)",
            "35": "(m3*xC3 + m4*L3)*gamma11 + m4*xC4*gamma12", "36": "0", "37": "0",
            "45": None, "46": None, "47": None}
_B_JOINT_CORR = {
    "26": ("-2*(m3*xC3*gamma13 + m4*L3*gamma13 + m4*xC4*gamma12)",
           "b26 = dh22/dq3 = 2 b27: the printed 2:1 pattern, but m4 L3 gamma13 (link 4's mass at the knee, "
           "L3 from it) is missing"),
    "27": ("-(m3*xC3*gamma13 + m4*L3*gamma13 + m4*xC4*gamma12)",
           "b27 = dh23/dq3 - (1/2) dh33/dq2: m4 L3 gamma13 is missing, as in b26"),
    "35": ("(m3*xC3 + m4*L3)*gamma13 + m4*xC4*gamma12",
           "b35 = -(1/2) dh22/dq3 = -b26/2: gamma13 (the thigh-shank angle q3), printed gamma11"),
}
_B_JOINT_RECON = {"45": "m4*xC4*(gamma11 + gamma12)", "46": "2*m4*xC4*gamma11", "47": "m4*xC4*gamma11"}
_B_JOINT_OMITTED = {"28": "-2*m4*xC4*(gamma11 + gamma12)", "29": "-2*m4*xC4*(gamma11 + gamma12)",
                    "2_10": "-m4*xC4*(gamma11 + gamma12)", "38": "-2*m4*xC4*gamma11", "39": "-2*m4*xC4*gamma11",
                    "3_10": "-m4*xC4*gamma11"}
_JOINT_PRODUCTS = {5: (2, 2), 6: (2, 3), 7: (3, 3), 8: (2, 4), 9: (3, 4), 10: (4, 4)}   # (k, l): q_k' q_l'


def _velocity_torque(mech, values, i):
    """qd (4,) -> row i of the leg's velocity torques at the state ``values``, body fixed: Pinocchio's
    rnea at zero acceleration minus gravity (a quadratic form in the leg's joint rates)."""
    model, data, q, _ = _pin_state(mech, values)

    def tau(qd):
        v = np.zeros(model.nv)
        v[6:] = qd
        return (pin.rnea(model, data, q, v, np.zeros(model.nv))
                - pin.computeGeneralizedGravity(model, data, q))[5 + i]
    return tau


def _ref_B_joint(i, j):
    """Coefficient of q_k' q_l' (``_JOINT_PRODUCTS[j]``; columns 1-4 as in ``_ref_B``) in row i of the
    leg's velocity torques, fixed body, by polarisation of Pinocchio's rnea."""
    if j not in _JOINT_PRODUCTS:
        return _ref_B(i, j)

    def fn(mech, values):
        tau = _velocity_torque(mech, values, i)
        k, l_ = _JOINT_PRODUCTS[j]
        ek, el = np.eye(4)[k - 1], np.eye(4)[l_ - 1]
        return float(tau(ek)) if k == l_ else float(tau(ek + el) - tau(ek) - tau(el))
    return fn


def _ref_B(i, j):
    """Coefficient of product j in row i of the leg's velocity torques (fixed body, Pinocchio's
    rnea at zero acceleration minus gravity), by polarisation of the quadratic form."""
    def fn(mech, values):
        tau = _velocity_torque(mech, values, i)
        if j in _B_COLUMNS:
            return float(tau(np.array(_B_COLUMNS[j], dtype=float)))
        e1, ek = np.eye(4)[0], np.eye(4)[j - 1]
        return float(tau(e1 + ek) - tau(e1) - tau(ek))
    return fn


_DATAS: dict = {}   # id(model) -> (model, data): the model is kept, so its id is not reused


def _data_of(model):
    """One pin.Data per model, reused by every _pin_state call (each refreshes it with its own
    forward kinematics; createData cost ~0.2 ms, most of a reference value's time in `check`)."""
    entry = _DATAS.get(id(model))
    if entry is None or entry[0] is not model:
        if len(_DATAS) > 16:
            _DATAS.clear()
        entry = _DATAS[id(model)] = (model, model.createData())
    return entry[1]


def _pin_state(mech, values, acc=False):
    """Pinocchio model and data at the sampled state, built without the paper's formulas: the
    base rotation R_wb = P rpyToMatrix(phi, theta, psi) P and its angular velocity from Pinocchio's
    own rpy Jacobian (pin.rpy.computeRpyJacobian), not from eq. 12."""
    model = mech.model
    data = _data_of(model)
    names = COORDINATES.names
    p = np.array([values[n] for n in names])
    pd = np.array([values.get("d" + n, 0.0) for n in names])
    q = pin.neutral(model)
    R = P @ pin.rpy.rpyToMatrix(*p[3:6]) @ P
    q[:3] = P @ p[:3]
    q[3:7] = pin.Quaternion(R).coeffs()
    q[7:11] = p[6:]
    v = np.zeros(model.nv)
    v[:3] = R.T @ (P @ pd[:3])
    v[3:6] = P @ (pin.rpy.computeRpyJacobian(p[3:6], pin.ReferenceFrame.LOCAL) @ pd[3:6])
    v[6:] = pd[6:]
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    return model, data, q, v


def _frame_R(model, data, name):
    if model.existJointName(name):
        return data.oMi[model.getJointId(name)].rotation
    return data.oMf[model.getFrameId(name)].rotation


def _ref_rotation(parent, child, i, j):
    """[A]_{child,parent}[i, j] = e_child_i . e_parent_j from Pinocchio's placements."""
    def fn(mech, values):
        model, data, _, _ = _pin_state(mech, values)
        Rp = P if parent == "E" else _frame_R(model, data, parent)
        return float((Rp.T @ _frame_R(model, data, child)).T[i, j])
    return fn


def _ref_omega(link, k):
    """omega of `link` (body_e0 or a joint's link) in e0 components, from Pinocchio's velocities."""
    def fn(mech, values):
        model, data, _, _ = _pin_state(mech, values)
        jid = model.getJointId(link)
        w_world = data.oMi[jid].rotation @ data.v[jid].angular
        return float((_frame_R(model, data, "body_e0").T @ w_world)[k])
    return fn


def _ref_com(link_joint, k):
    def fn(mech, values):
        model, data, _, _ = _pin_state(mech, values)
        jid = model.getJointId(link_joint)
        return float((P @ data.oMi[jid].act(model.inertias[jid].lever))[k])
    return fn


def _ref_H(i, j):
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        return float(pin.crba(model, data, q)[5 + i, 5 + j])
    return fn


def _ref_A(i, j):
    """-(J^T e1j)_i: the joint torque per unit ground force along e1j at the foot tip."""
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        pin.computeJointJacobians(model, data, q)
        Jf = pin.getFrameJacobian(model, data, model.getFrameId(FOOT_FRAME), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        e1 = data.oMi[model.getJointId("shoulder")].rotation[:, j]
        return float(-(Jf[:3, 5 + i] @ e1))
    return fn


def _ref_A_foot(i, j):
    """+(J^T e4j)_i: the joint torque per unit ground force along e4j at the foot tip (tau + A F_G = ...)."""
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        pin.computeJointJacobians(model, data, q)
        Jf = pin.getFrameJacobian(model, data, model.getFrameId(FOOT_FRAME), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        e4 = data.oMi[model.getJointId("foot")].rotation[:, j]
        return float(Jf[:3, 5 + i] @ e4)
    return fn


def _ref_G(i, j):
    """d tau_i / d g_k: the generalised gravity per unit gravity acceleration along (e13, e11, e12)[j]."""
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        e1 = data.oMi[model.getJointId("shoulder")].rotation
        axis = e1[:, (2, 0, 1)[j]]
        saved = model.gravity.linear.copy()
        try:
            model.gravity.linear = axis
            return float(pin.computeGeneralizedGravity(model, data, q)[5 + i])
        finally:
            model.gravity.linear = saved
    return fn


READINGS = {"B": ("joint rates", "link rates"), "A": ("foot frame", "e1 frame"),
            "H": ("unreadable", "gammas")}   # the chosen one first


def printed_term_data(b_basis: str = "joint rates", a_frame: str = "foot frame", h_form: str = "unreadable"):
    """The terms as plain data: (name, printed or None, equation, reference key, unreadable text,
    correction expression or None, correction reason), and the reference functions.

    b_basis: eq. 22's product vector, "joint rates" (q1'^2, q1'q2', q1'q3', q1'q4', q2'^2, q2'q3', q3'^2)
    or "link rates" (..., w2^2, w3^2, w4^2); a_frame: eq. 23's F_G on "foot frame" (e41, e42, e43;
    tau + A F_G = ...) or "e1 frame" (e11, e12, e13; tau = ... + A F_G); h_form: h23, h24, h33, h34
    "unreadable" (mislabelled, J's and gammas mixed up) or read as printed with the gammas ("gammas").
    See ``READINGS``."""
    if b_basis not in READINGS["B"] or a_frame not in READINGS["A"] or h_form not in READINGS["H"]:
        raise ZooError(f"walking_leg readings: b_basis {b_basis!r} must be one of {READINGS['B']}, "
                       f"a_frame {a_frame!r} one of {READINGS['A']}, h_form {h_form!r} one of {READINGS['H']}")
    rows, refs = [], {}

    def add(name, printed, eq, ref_fn, unreadable="", corrected=None, reason=""):
        refs[name] = ref_fn
        reason = reason + "." if reason and not reason.endswith(".") else reason
        rows.append((name, None if printed is None else _expand(printed), eq, name, unreadable,
                     None if corrected is None else _expand(corrected), reason))

    for i in range(3):
        for j in range(3):
            add(f"A01_{i + 1}{j + 1}", _A01[i][j], "eq. 11", _ref_rotation("E", "body_e0", i, j))
    for k, text in enumerate(_OMEGA0):
        add(f"omega0_{k + 1}", text, "eq. 12", _ref_omega("root_joint", k))
    for ij, text in _A10.items():
        add(f"A10_{ij}", text, "eq. 13", _ref_rotation("body_e0", "shoulder", int(ij[0]) - 1, int(ij[1]) - 1))
    for k, text in enumerate(_A10_ROW3):
        add(f"A10_3{k + 1}", None, "eq. 13", _ref_rotation("body_e0", "shoulder", 2, k),
            unreadable="row 3 prints two entries, '-cos q1 - sin q1' and '0', for three columns",
            corrected=text, reason="row 3 is e13 = e11 x e12 of rows 1-2 (a right-handed frame)")
    for i, (joint, parent) in enumerate((("hip", "shoulder"), ("knee", "hip"), ("foot", "knee")), start=2):
        for ij, text in _AJ.items():
            add(f"A{i}{i - 1}_{ij}", text.format(q=f"q{i}"), "eq. 15",
                _ref_rotation(parent, joint, int(ij[0]) - 1, int(ij[1]) - 1))
    for name, text in _omega_chain().items():
        i, k = int(name[5]), int(name[7]) - 1
        add(name, text, "eqs. 12, 14, 16, 17", _ref_omega(LEG_JOINTS[i - 1], k))
    for name, text in _com_terms().items():
        i, k = int(name[2]), int(name[4]) - 1
        add(name, text, "eq. 9 (with eqs. 11, 13, 15)", _ref_com(LEG_JOINTS[i - 1], k))
    for ij, text in _H.items():
        i, j = int(ij[0]), int(ij[1])
        if h_form == "gammas" and ij in _H_GAMMA:
            printed, reason = _H_GAMMA[ij]
            add(f"h{ij}", printed, "eq. 21", _ref_H(i, j), corrected=_H_RECON[ij], reason=reason)
        elif text is None:
            add(f"h{ij}", None, "eq. 21", _ref_H(i, j), unreadable=_H_UNREADABLE[ij], corrected=_H_RECON[ij],
                reason="the leg's inertia about the joint axes, from eqs. 19-20 and the link geometry of eq. 9")
        else:
            add(f"h{ij}", text, "eq. 21", _ref_H(i, j))
    for ij, text in (_A_FOOT.items() if a_frame == "foot frame" else ()):
        i, j = int(ij[0]), int(ij[1]) - 1
        fix = _A_FOOT_CORR.get(ij)
        add(f"A_{ij}", text, "eq. 23", _ref_A_foot(i, j), corrected=fix and fix[0], reason=fix[1] if fix else "")
    for ij, text in (_A.items() if a_frame == "e1 frame" else ()):
        i, j = int(ij[0]), int(ij[1]) - 1
        if text is None:
            add(f"A_{ij}", None, "eq. 23", _ref_A(i, j), unreadable=_A_UNREADABLE[ij], corrected=_A_RECON[ij],
                reason="-(s_i + ... + s_4) x F_G of eqs. 5-8 along the joint axis, with eq. 19's beta")
        elif ij == "41":
            add(f"A_{ij}", text, "eq. 23", _ref_A(i, j), corrected="beta13",
                reason="printed 0, but a force along e11 has the lever L4 S234 about the ankle (eq. 5: "
                       "-s_4 x F_G), as row 3's entry a4 does about the knee")
        else:
            add(f"A_{ij}", text, "eq. 23", _ref_A(i, j))
    for ij, text in _G.items():
        i, j = int(ij[0]), int(ij[1]) - 1
        if ij == "11":
            add(f"G_{ij}", text, "eq. 24", _ref_G(i, j), corrected=f"-({_G1})",
                reason="g1 prints m2 for m3 (a5, read as alpha13, likewise; g3 and g2 show the pattern), "
                       "and row 1 needs the opposite sign of row 2's g1: the shoulder torque is "
                       "-sum m_k (s x g) . e11 = -g1 g_e13, the hip's +g1 g_e11")
        elif ij == "22":
            add(f"G_{ij}", text.replace("g1", f"({_G['11']})"), "eq. 24", _ref_G(i, j),
                corrected=f"{_G1}", reason="row 2's g1 is row 1's: m2 printed for m3 in its second term")
        elif text is None:
            add(f"G_{ij}", None, "eq. 24", _ref_G(i, j), unreadable=_G_UNREADABLE[ij], corrected=_G_RECON[ij],
                reason="-(s_i + ... + x_Ck) x m_k g of eqs. 5-8 along the joint axis, with eq. 19's alpha, beta")
        else:
            add(f"G_{ij}", text, "eq. 24", _ref_G(i, j))
    _add_eq6(add)
    if b_basis == "joint rates":
        _add_B_joint(add)
        return rows, refs
    for ij, text in _B.items():
        i, j = int(ij[0]), int(ij[1])
        for key, val in _K.items():
            text = None if text is None else text.replace(key, f"({val})")
        if text is None:
            add(f"b{ij}", None, "eq. 22", _ref_B(i, j), unreadable=_B_UNREADABLE[ij], corrected=_B_RECON[ij],
                reason="the centripetal torques of eqs. 5-8 (link rates w_k^2) with eq. 19's lengths")
        elif ij in _B_CORR:
            corr = _B_CORR[ij][0] or _B_RECON[ij]
            for key, val in _K.items():
                corr = corr.replace(key, f"({val})")
            add(f"b{ij}", text, "eq. 22", _ref_B(i, j), corrected=corr, reason=_B_CORR[ij][1])
        else:
            add(f"b{ij}", text, "eq. 22", _ref_B(i, j))
    return rows, refs


def _with_K(text):
    for key, val in _K.items():
        text = None if text is None else text.replace(key, f"({val})")
    return text


def _add_B_joint(add):
    """Eq. 22 in the joint-rate reading: columns 1-4 as in the link-rate reading, 5-7 from _B_JOINT,
    and the omitted q4' columns."""
    for ij, text in _B.items():
        i, j = int(ij[0]), int(ij[1])
        ref = _ref_B_joint(i, j)
        if ij in _B_JOINT:
            text = _B_JOINT[ij]
            if text is None:
                add(f"b{ij}", None, "eq. 22", ref, unreadable=_B_UNREADABLE[ij], corrected=_B_JOINT_RECON[ij],
                    reason="the Christoffel terms of eq. 21's H (joint rates) with the gammas of eqs. 21-23")
            elif ij in _B_JOINT_CORR:
                add(f"b{ij}", text, "eq. 22", ref, corrected=_B_JOINT_CORR[ij][0], reason=_B_JOINT_CORR[ij][1])
            else:
                add(f"b{ij}", text, "eq. 22", ref)
        elif ij in _B_CORR:
            add(f"b{ij}", _with_K(text), "eq. 22", ref, corrected=_with_K(_B_CORR[ij][0]), reason=_B_CORR[ij][1])
        else:
            add(f"b{ij}", _with_K(text), "eq. 22", ref)
    for ij, corr in _B_JOINT_OMITTED.items():
        i, j = int(ij[0]), int(ij[1:].lstrip("_"))
        add(f"b{ij}", None, "eq. 22", _ref_B_joint(i, j), corrected=corr,
            reason=f"not in the printed product vector, which has no q4' products: the coefficient of "
                   f"q{_JOINT_PRODUCTS[j][0]}'q{_JOINT_PRODUCTS[j][1]}' in row {i} (Christoffel term of eq. 21's H)")


# eq. 6 (the knee, joint 3) as printed has no ground-force term; eqs. 5, 7, 8 and eq. 23's row 3 have it
_EQ6_FG = {"1": "beta12 + beta13", "2": "-(beta22 + beta23)"}


def _add_eq6(add):
    """Eq. 6's ground-force part of tau3 per unit force along e11, e12 (tau3 = ... - (x3 + x4) x F_G)."""
    for k, corr in _EQ6_FG.items():
        add(f"eq6_FG{k}", "0", "eq. 6", _ref_A(3, int(k) - 1), corrected=corr,
            reason="eq. 6 drops -(x3 + x4) x F_G, which eq. 5 (-x4 x F_G), eq. 7, eq. 8 and eq. 23's row 3 "
                   "have: the ground force's lever about the knee")


TERM_RANGES = {"theta": (-1.3, 1.3)}   # away from the Euler angles' gimbal lock at theta = +-pi/2
GAMMA_RANGES = {**TERM_RANGES, "I1": (0.0, 1e-4)}   # reading "gammas": h34's undefined I1, any value


def build_printed_terms(b_basis: str = "joint rates", a_frame: str = "foot frame", h_form: str = "unreadable"):
    """A crosscheck.PrintedTerms of the data above (the chosen readings of eqs. 22 and 23, the others
    as ``readings``), or None when the cross-check lacks the "quantity" kind."""
    from .. import crosscheck
    if "reference" not in getattr(crosscheck.Term, "__dataclass_fields__", {}):
        return None
    rows, refs = printed_term_data(b_basis, a_frame, h_form)
    terms = tuple(crosscheck.Term(name, "quantity", printed=printed, equation=eq, reference=ref,
                                  unreadable=unreadable, group=eq)   # one scale per printed matrix
                  for name, printed, eq, ref, unreadable, _, _ in rows)
    corrections = tuple(crosscheck.Correction(name, reason, expr=corr)
                        for name, _, _, _, _, corr, reason in rows if corr is not None)
    chosen = (b_basis, a_frame, h_form) == (READINGS["B"][0], READINGS["A"][0], READINGS["H"][0])
    readings = ()
    if chosen:
        readings = (
            crosscheck.Reading("eq. 22 in link rates", "B multiplies (q1'^2, q1'q2', q1'q3', q1'q4', w2^2, w3^2, "
                               "w4^2), w2 = q2', w3 = q2' + q3', w4 = q2' + q3' + q4' (complete, but b25, b36, b37 "
                               "fail and b26, b27, b35 do not read)",
                               lambda: build_printed_terms(READINGS["B"][1], a_frame)),
            crosscheck.Reading("eq. 23 on (e11, e12, e13)", "F_G on the shoulder frame, tau = ... + A F_G (A_41 "
                               "fails; rows 2-4 do not read with any gammas)",
                               lambda: build_printed_terms(b_basis, READINGS["A"][1])),
            crosscheck.Reading("eq. 21's h23-h34 with the gammas", "the garbled h23, h24, h33, h34 read as printed "
                               "beside them, with the gammas (as many agree, more errata: J1 for J2, gamma11 for "
                               "gamma21, I1 for J1)", lambda: build_printed_terms(b_basis, a_frame, READINGS["H"][1])))
    return crosscheck.PrintedTerms(source="eqs. 6, 9, 11-17, 19-24 of the paper", terms=terms,
                                   corrections=corrections, references=refs, equations=paper_equations,
                                   ranges=GAMMA_RANGES if h_form == "gammas" else TERM_RANGES,
                                   inputs=("tau1", "tau2", "tau3"),
                                   reading=f"eq. 22 in {b_basis}, eq. 23 in the {a_frame}, h23-h34 {h_form}",
                                   readings=readings)
# ================================ end of the printed terms ====================================


SPEC = MechanismSpec(
    name="walking_leg",
    title="Four-link walking leg on a moving body (free-flyer base, sprung foot, 10 DOF)",
    paper='"Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle", '
          "Journal of the Arkansas Academy of Science 53 (1999)",
    xacro=robots_dir() / "walking_leg" / "walking_leg.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=("shoulder", "hip", "knee"),
    scenarios={"passive": passive, "stance": stance, "swing": swing},
    default_scenario="stance",
    demo_scenarios=("stance", "swing"),
    root_joint="free_flyer",
    plant_extras=plant_extras,
    ik=LegIK(),
    printed_terms=build_printed_terms(),
    citation=CITATION,
)
