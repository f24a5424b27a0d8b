"""Two-wheeled inverted pendulum with a two-link body and a prismatic extender (5 DOF).

Paper: K. M. Goher and M. O. Tokhi, "A New Configuration of Two-Wheeled Inverted Pendulum: A
Lagrangian-Based Mathematical Approach" (conference paper; its reference [1] is the same authors'
IEEE SysCon 2010 paper). It prints no numbers; defaults come from K. M. Goher, "A two-wheeled
machine with a handling mechanism in two different directions", Robotics and Biomimetics 3:17
(2016), Table 2, where they transfer, else stated choices (model card robots/twip_extender/README.md).

Paper coordinates (p): deltaL, deltaR the wheel angles (relative to the level chassis, positive
rolling forward), theta1, theta2 the absolute pitch angles of link 1 and link 2 from the vertical
(positive tilting forward, +x), Q the payload displacement along link 2 [m]. The URDF has relative
joints; the map and its Jacobian are ``COORDINATES`` (``RollingCoordinateMap``):

    wheel_left_joint = deltaL, wheel_right_joint = deltaR, link1_joint = theta1,
    link2_joint = theta2 - theta1, payload_joint = Q;
    planar root (body-frame velocity): vx = RW (deltaL' + deltaR') / 2, vy = 0,
    yaw rate phi' = RW (deltaR' - deltaL') / H   (rolling without slipping).

so v = J p', J constant (8 x 5), and M_p = J^T M J. The base pose (x, y, phi) is not a paper
coordinate: it follows from integrating the wheel rates.
"""
from __future__ import annotations

import inspect
import math
from functools import lru_cache

import numpy as np
import pinocchio as pin

from ..coordinates import JointCoordinateMap, as_vector
from ..errors import ZooError
from ..paths import robots_dir
from ..spec import Citation, MechanismSpec, Parameter, Scenario

CITATION = Citation(
    title="A New Configuration of Two-Wheeled Inverted Pendulum: A Lagrangian-Based Mathematical Approach",
    authors=("Goher, K. M.", "Tokhi, M. O."), kind="conference paper",
    note="venue and year are not given in the transcription the model was built from (its reference [1] is the "
         "authors' 4th IEEE International Systems Conference paper, San Diego, 2010); no DOI is known")

G16 = "Goher 2016 (Robotics and Biomimetics 3:17) Table 2"   # full reference: module docstring, card


def _chosen(why):
    return "chosen: " + why


PARAMETERS = (
    # Table I of the paper (symbols as printed; L_2u(t), L_M(t) are eqs. 19-20 of these)
    Parameter("L1", 0.14, "m", "positive", G16 + ": chassis COM from the axle l", "half length of link 1"),
    Parameter("L2l", 0.1, "m", "positive", _chosen("a 0.2 m lower part, the length scale of Goher 2016's body"),
              "half length of the lower part of link 2"),
    Parameter("L2u", 0.2, "m", "positive", _chosen("0.4 m upper part: J2u = 0.0093 of Goher 2016 is a 0.43 m "
                                                   "rod of 0.6 kg"), "half length of the upper part of link 2"),
    Parameter("La", lambda p: 2 * p["L2l"], "m", "positive", "paper eq. 10: the actuator is at 2 L2l",
              "position of the linear actuator on link 2"),
    Parameter("H", 0.4, "m", "positive", _chosen("track of a wheelchair-sized vehicle (Goher 2016 gives none)"),
              "distance between the wheels"),
    Parameter("M1", 3.1, "kg", "positive", G16 + ": chassis m1", "mass of link 1"),
    Parameter("Mm", 0.3, "kg", "positive", _chosen("a small geared DC motor"), "mass of the motor driving link 2"),
    Parameter("M2l", 0.5, "kg", "positive", _chosen("aluminium tube of 0.2 m"), "mass of the lower part of link 2"),
    Parameter("Ma", 0.4, "kg", "positive", _chosen("the body of a small linear actuator"),
              "mass of the linear actuator"),
    Parameter("M2u", 0.6, "kg", "positive", G16 + ": linear actuator moving mass m2",
              "mass of the upper part of link 2"),
    Parameter("M", 0.5, "kg", "positive", _chosen("a payload of the order of the moving mass"), "payload mass"),
    # the paper's energies (eqs. 5-20) use these too
    Parameter("MW", 0.14, "kg", "positive", G16 + ": mw", "mass of each wheel"),
    Parameter("RW", 0.05, "m", "positive", G16 + ": R", "wheel radius"),
    Parameter("JW", 0.000175, "kg m^2", "positive", G16 + ": Jw = mw R^2 / 2", "wheel inertia about its axle"),
    Parameter("J1", 0.068, "kg m^2", "positive", G16 + ": chassis J1 (taken about the COM)",
              "inertia of link 1 about its COM (pitch)"),
    Parameter("Jm", 1e-4, "kg m^2", "positive", _chosen("0.3 kg cylinder, r 2 cm, 5 cm long: 9e-5"),
              "inertia of the motor about its COM (pitch)"),
    Parameter("J2l", lambda p: p["M2l"] * (2 * p["L2l"]) ** 2 / 12, "kg m^2", "positive",
              "chosen: uniform rod, M2l (2 L2l)^2 / 12", "inertia of the lower part of link 2 about its COM"),
    Parameter("Ja", 1e-4, "kg m^2", "positive", _chosen("0.4 kg block of 5 cm"),
              "inertia of the linear actuator about its COM"),
    Parameter("J2u", 0.0093, "kg m^2", "positive", G16 + ": moving-mass inertia J2",
              "inertia of the upper part of link 2 about its COM"),
    Parameter("JM", 5e-4, "kg m^2", "positive", _chosen("solid sphere of 5 cm radius, 2/5 M r^2"),
              "payload inertia about its COM"),
    Parameter("wW", 0.02, "m", "positive", _chosen("wheel width; diametral inertia MW (3 RW^2 + wW^2) / 12"),
              "wheel width"),
    Parameter("Maxle", 0.5, "kg", "positive", _chosen("axle, drive motors and gearboxes (the paper's M_c - 2 M_W; "
                                                      "M_c never enters its energy)"), "chassis (axle) mass"),
    Parameter("cv", 0.1, "N m s/rad", "nonnegative", G16 + ": chassis-wheel friction muc (the paper: the same "
              "coefficient at every joint, eqs. 30-33; N s/m at the actuator)", "viscous friction coefficient"),
    Parameter("cc", 0.02, "N m", "nonnegative", _chosen("Coulomb friction of a small gearbox (N at the actuator); "
                                                        "Goher 2016 has none"), "Coulomb friction coefficient"),
    Parameter("Qmin", 0.0, "m", "any", _chosen("stroke starts where the upper part meets the actuator (eq. 19)"),
              "lower end of the actuator's stroke"),
    Parameter("Qmax", 0.2, "m", "any", _chosen("a 0.2 m stroke"), "upper end of the actuator's stroke"),
    Parameter("r_link", 0.02, "m", "positive", _chosen("display radius; axial inertias m r^2 / 2"), "link radius"),
    Parameter("Ld", 0.3, "m", "positive", _chosen("F_d acts 0.3 m up link 2"),
              "height of the disturbance F_d on link 2"),
    Parameter("g", 9.81, "m/s^2", "positive", "standard gravity", "gravity", target="model"),
)

NAMES = ("deltaL", "deltaR", "theta1", "theta2", "Q")
JOINTS = ("wheel_left_joint", "wheel_right_joint", "link1_joint", "link2_joint", "payload_joint")
# URDF joint values theta_urdf = S p (link2_joint is the relative angle theta2 - theta1)
S_MAP = np.array([[1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, -1, 1, 0], [0, 0, 0, 0, 1]], float)


class RollingCoordinateMap(JointCoordinateMap):
    """``JointCoordinateMap`` of the joints plus the planar root's velocity from the wheel rates.

    The root's velocity (vx, vy, yaw rate) in its own frame is base_rows @ p', constant for rolling
    without slipping: vx = RW (dL' + dR') / 2, vy = 0, phi' = RW (dR' - dL') / H, with the wheel
    radius RW and track H read from the model itself (the wheel joints' placements on the chassis,
    whose frame is on the ground), so the map needs no parameters.
    """

    def __init__(self, *args, base_joint: str = "root_joint", wheels=("wheel_left_joint", "wheel_right_joint"),
                 **kwargs):
        super().__init__(*args, **kwargs)
        self.base_joint, self.wheels = base_joint, tuple(wheels)

    def base_rows(self, model) -> np.ndarray:
        """(3 x n_p): (vx, vy, phi') of the root = base_rows @ p'."""
        left, right = (model.jointPlacements[model.getJointId(w)].translation for w in self.wheels)
        rw, track = float(left[2]), float(left[1] - right[1])
        kl, kr = self.joints.index(self.wheels[0]), self.joints.index(self.wheels[1])
        rows = np.zeros((3, self.size))
        rows[0, kl] = rows[0, kr] = rw / 2
        rows[2, kl], rows[2, kr] = -rw / track, rw / track
        return rows

    def _base_iv(self, model):
        if not model.existJointName(self.base_joint):
            return None
        return model.joints[model.getJointId(self.base_joint)].idx_v

    def jacobian(self, model, p=None) -> np.ndarray:
        """J (nv x n_p), v = J p', constant."""
        J = super().jacobian(model, p)
        iv = self._base_iv(model)
        if iv is not None:
            J[iv:iv + 3, :] = self.base_rows(model)
        return J

    def to_model(self, model, p, pd=None, q_rest=None):
        """(q, v); the root's pose is q_rest's (default: at the origin, heading +x)."""
        q, v = super().to_model(model, p, pd, q_rest)
        iv = self._base_iv(model)
        if iv is not None:
            pd = np.zeros(self.size) if pd is None else as_vector(pd, self.size, "paper velocities")
            v[iv:iv + 3] = self.base_rows(model) @ pd
        return q, v


COORDINATES = RollingCoordinateMap(NAMES, JOINTS, S=S_MAP, units=("rad", "rad", "rad", "rad", "m"))


def base_pose(model, q) -> tuple:
    """(x, y, phi) of the chassis on the ground [m, m, rad] from the planar root's q."""
    j = model.joints[model.getJointId("root_joint")]
    x, y, c, s = q[j.idx_q:j.idx_q + 4]
    return float(x), float(y), float(math.atan2(s, c))


# ==============================================================================================
# Symbolic derivation (sympy), independent of Pinocchio: the physically consistent kinetic and
# potential energy of every part in paper coordinates, in three dimensions (yaw included).
# Each part's velocity is written in the chassis frame, which moves forward at s = RW (dL'+dR')/2
# and turns at phi' = RW (dR' - dL') / H: v = s e_x + phi' e_z x r + r', omega = phi' e_z + pitch'
# e_y; inertias about each part's COM, rotated by its pitch. Used by the tests (M_p against J^T M J
# from Pinocchio), by the cross-check as the corrected component energies, and by the LQR design.
# ==============================================================================================

PARTS = ("T_c", "T_axle", "T_1", "T_m", "T_2l", "T_a", "T_2u", "T_M")


def _parts_energies(P, q, qd, base_v, wz):
    """Kinetic and potential energy of every part (sympy): the chassis frame moves with velocity
    base_v (3-vector, chassis axes) and turns at wz about z; see ``symbolic_model``."""
    import sympy as sp
    dL, dR, th1, th2, Q = q
    ddL, ddR, dth1, dth2, dQ = qd
    RW, H, r = P["RW"], P["H"], P["r_link"]
    ez = sp.Matrix([0, 0, 1])

    def Ry(a):
        return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])

    def part(m, inertia_local, pitch, pitch_rate, r_pos):
        r_dot = sp.zeros(3, 1)   # r' by the chain rule over the coordinates it depends on
        for c_, rate in zip(q, qd):
            r_dot += r_pos.diff(c_) * rate
        v = base_v + ez.cross(r_pos) * wz + r_dot
        om = sp.Matrix([0, pitch_rate, wz])
        R = Ry(pitch)
        Iw = R * inertia_local * R.T
        return sp.Rational(1, 2) * m * (v.T * v)[0] + sp.Rational(1, 2) * (om.T * Iw * om)[0], m * r_pos[2]

    axle = sp.Matrix([0, 0, RW])
    u1 = sp.Matrix([sp.sin(th1), 0, sp.cos(th1)])
    u2 = sp.Matrix([sp.sin(th2), 0, sp.cos(th2)])
    O2 = axle + 2 * P["L1"] * u1
    diag = sp.diag
    wheel_t = P["MW"] * (3 * RW ** 2 + P["wW"] ** 2) / 12
    ax_r = sp.Rational(1, 100)
    T, V = {}, {}
    tl, _ = part(P["MW"], diag(wheel_t, P["JW"], wheel_t), 0, ddL, axle + sp.Matrix([0, H / 2, 0]))
    tr, _ = part(P["MW"], diag(wheel_t, P["JW"], wheel_t), 0, ddR, axle - sp.Matrix([0, H / 2, 0]))
    T["T_c"] = tl + tr
    axle_t = P["Maxle"] * (3 * ax_r ** 2 + H ** 2) / 12
    T["T_axle"], _ = part(P["Maxle"], diag(axle_t, P["Maxle"] * ax_r ** 2 / 2, axle_t), 0, 0, axle)
    specs = {
        "1": (P["M1"], P["J1"], th1, dth1, axle + P["L1"] * u1),
        "m": (P["Mm"], P["Jm"], th1, dth1, O2),
        "2l": (P["M2l"], P["J2l"], th2, dth2, O2 + P["L2l"] * u2),
        "a": (P["Ma"], P["Ja"], th2, dth2, O2 + P["La"] * u2),
        "2u": (P["M2u"], P["J2u"], th2, dth2, O2 + (2 * P["L2l"] + P["L2u"] + Q) * u2),
        "M": (P["M"], P["JM"], th2, dth2, O2 + (2 * P["L2l"] + 2 * P["L2u"] + Q) * u2),
    }
    for key, (m, J, pitch, rate, pos) in specs.items():
        axial = P["JM"] if key == "M" else m * r ** 2 / 2
        T["T_" + key], z = part(m, diag(J, J, axial), pitch, rate, pos)
        V["V_" + key] = P["g"] * (z - m * RW)   # height above the axle: the paper's zero (eqs. 13-18)
    return T, V


@lru_cache(maxsize=None)
def symbolic_model():
    """dict of sympy objects: symbols (p, pd, params), per-part kinetic energies (PARTS), per-part
    potential energies V_1 ... V_M (gravity potential from the axle height), T, V, M (5 x 5)."""
    import sympy as sp
    P = {p.name: sp.Symbol(p.name, real=True) for p in PARAMETERS}
    q = sp.symbols("deltaL deltaR theta1 theta2 Q", real=True)
    qd = sp.symbols("ddeltaL ddeltaR dtheta1 dtheta2 dQ", real=True)
    s = P["RW"] * (qd[0] + qd[1]) / 2
    wz = P["RW"] * (qd[1] - qd[0]) / P["H"]
    T, V = _parts_energies(P, q, qd, sp.Matrix([s, 0, 0]), wz)
    Ttot = sum(T.values())
    Vtot = sum(V.values())
    Mp = sp.hessian(Ttot, qd)
    return {"P": P, "q": q, "qd": qd, "T": T, "V": V, "Ttot": Ttot, "Vtot": Vtot, "M": Mp}


@lru_cache(maxsize=None)
def exact_reduced_eom(chassis: bool = False):
    """The exact equations of motion in paper coordinates with rolling without slipping (sympy,
    no Pinocchio): Lagrange-d'Alembert. The parts' kinetic energy (``_parts_energies``; the chassis
    only if ``chassis``: the paper has none) is written with the chassis's world velocity (x', y')
    and yaw phi as free coordinates; the Euler-Lagrange expressions E_k of all eight coordinates
    are projected on the constraint's tangent space, EOM = Jw^T E with q' = Jw p' (x' = s cos phi,
    y' = s sin phi, phi' = RW (deltaR' - deltaL') / H, s = RW (deltaL' + deltaR') / 2) and
    q'' = Jw p'' + Jw' p', then phi = 0 (the equations do not depend on the heading).
    Returns the five left-hand sides over the paper's symbols (dd+name accelerations)."""
    import sympy as sp
    sm = symbolic_model()
    P, q, qd = sm["P"], sm["q"], sm["qd"]
    qdd = sp.symbols("dddeltaL dddeltaR ddtheta1 ddtheta2 ddQ", real=True)
    x, y, phi, dx, dy, dphi, ddx, ddy, ddphi = sp.symbols("x y phi dx dy dphi ddx ddy ddphi", real=True)
    u = dx * sp.cos(phi) + dy * sp.sin(phi)
    w = -dx * sp.sin(phi) + dy * sp.cos(phi)
    T, V = _parts_energies(P, q, qd, sp.Matrix([u, w, 0]), dphi)
    if not chassis:
        T.pop("T_axle")
    Tf, Vf = sum(T.values()), sum(V.values())
    Q = [x, y, phi] + list(q)
    Qd = [dx, dy, dphi] + list(qd)
    Qdd = [ddx, ddy, ddphi] + list(qdd)
    E = []
    for k in range(8):
        dT = sp.diff(Tf, Qd[k])
        e = sum(sp.diff(dT, Qd[j]) * Qdd[j] + sp.diff(dT, Q[j]) * Qd[j] for j in range(8))
        E.append(e - sp.diff(Tf, Q[k]) + sp.diff(Vf, Q[k]))
    s = P["RW"] * (qd[0] + qd[1]) / 2
    sd = P["RW"] * (qdd[0] + qdd[1]) / 2
    wz = P["RW"] * (qd[1] - qd[0]) / P["H"]
    wzd = P["RW"] * (qdd[1] - qdd[0]) / P["H"]
    rolling = {dx: s * sp.cos(phi), dy: s * sp.sin(phi), dphi: wz,
               ddx: sd * sp.cos(phi) - s * wz * sp.sin(phi), ddy: sd * sp.sin(phi) + s * wz * sp.cos(phi),
               ddphi: wzd}
    E = [e.subs(rolling).subs(phi, 0) for e in E]
    # Jw^T at phi = 0: x' = s, y' = 0, phi' = wz
    rw, h = P["RW"], P["H"]
    return [E[0] * rw / 2 - E[2] * rw / h + E[3], E[0] * rw / 2 + E[2] * rw / h + E[4], E[5], E[6], E[7]]


@lru_cache(maxsize=None)
def _lambdified(key):
    import sympy as sp
    sm = symbolic_model()
    args = list(sm["q"]) + list(sm["qd"]) + [sm["P"][p.name] for p in PARAMETERS]
    expr = {"M": sm["M"], "Ttot": sm["Ttot"], "Vtot": sm["Vtot"]}.get(key)
    if expr is None:
        expr = sm["T"].get(key, sm["V"].get(key))
    return sp.lambdify(args, expr, "numpy")


def symbolic_mass_matrix(params, p) -> np.ndarray:
    """M in paper coordinates from the sympy derivation (no Pinocchio) at p (5,), parameters params."""
    f = _lambdified("M")
    return np.array(f(*p, *np.zeros(5), *[params[x.name] for x in PARAMETERS]), dtype=float)


def symbolic_energy(params, key, p, pd) -> float:
    """A part's energy (PARTS, "V_1" ... "V_M") or "Ttot" / "Vtot" from the sympy derivation [J]."""
    f = _lambdified(key)
    return float(f(*p, *pd, *[params[x.name] for x in PARAMETERS]))


# ==============================================================================================
# Force elements and constraints the URDF cannot express
# ==============================================================================================

# End stops of the actuator stroke (forces.EndStop): k chosen so a payload at 200 N (the actuator
# limit) sits 2 mm past its stop, damping ratio ~0.7 for the moving mass M2u + M = 1.1 kg; RK4 at
# 1 ms: dt sqrt(k / m) = 0.3, well inside its stability limit 2.8.
STOP_K = 1e5       # N/m
STOP_C = 460.0     # N s/m: 2 * 0.7 * sqrt(1e5 * 1.1)


# Where the motors' stators sit (the input map B, u = (TL, TR, Tm, Fa)):
#   consistent   the wheel motors sit on link 1 (a real chassis-less two-wheeler: the motor housings
#                pitch with the body), so each wheel torque reacts on theta1: B column e_wheel - e_link1
#                (power T (delta' - theta1')); the link-2 motor acts across link2_joint (theta2 - theta1):
#                Q_theta1 = -(TL + TR + Tm), Q_theta2 = Tm
#   paper        eqs. 25-29 as printed (Q3 = 0): every stator reacts on the level chassis, which only
#                the planar root holds (a sky-hook: lagrangian_zoo.supports): wheel columns e_wheel, the
#                link-2 motor's column e_link1 + e_link2 (Q_theta1 = 0, Q_theta2 = Tm)
# The wheel bearings' friction (cv, cc) follows the same split: in `consistent` it acts on the wheel's
# rate relative to link 1 (delta' - theta1', the bearing's races: forces.RelativeJointFriction, the
# URDF's wheel joints carry none); in `paper` on the rate relative to the chassis (eqs. 30-33 on the
# URDF joints), whose reaction is again a moment only the planar root supplies.
VARIANTS = {"consistent": {"bearings": "link1"}, "paper": {"bearings": "chassis"}}
ACTUATED = ("wheel_left_joint", "wheel_right_joint", "link2_joint", "payload_joint")


def input_map(mech) -> np.ndarray:
    """B (nv x 4) for u = (TL, TR, Tm, Fa) (see VARIANTS above)."""
    model = mech.model
    B = np.zeros((model.nv, len(ACTUATED)))

    def iv(joint):
        return model.joints[model.getJointId(joint)].idx_v
    for k, joint in enumerate(ACTUATED):
        B[iv(joint), k] = 1.0
    wheels_on_link1 = mech.variant != "paper"
    for k in (0, 1):
        B[iv("link1_joint"), k] = -1.0 if wheels_on_link1 else 0.0
    if not wheels_on_link1:
        B[iv("link1_joint"), 2] = 1.0
    return B


def supports(mech) -> list:
    """The floor, at each wheel's contact point (lagrangian_zoo.supports)."""
    from ..supports import WheelContact
    rw = mech.params["RW"]
    return [WheelContact("wheel_left_joint", rw), WheelContact("wheel_right_joint", rw)]


def plant_extras(mech) -> dict:
    from ..forces import EndStop
    p = mech.params
    elements = [EndStop("payload_joint", k=STOP_K, c=STOP_C, lower=p["Qmin"], upper=p["Qmax"])]
    elements += wheel_bearings(mech)
    return {"elements": elements, "constraints": rolling_constraints(mech)}


def wheel_bearings(mech) -> list:
    """The wheel bearings' friction on delta' - theta1' (variant `consistent`; none otherwise, the
    URDF's wheel joints carry it relative to the chassis). Both wheel joints and link1_joint hang
    from the chassis about the same axis, so v_wheel - v_link1 is the wheel's rate relative to link 1."""
    from ..forces import RelativeJointFriction
    if mech.variant == "paper":
        return []
    p = mech.params
    return [RelativeJointFriction(w, "link1_joint", b=p["cv"], mu=p["cc"])
            for w in ("wheel_left_joint", "wheel_right_joint")]


def rolling_constraints(mech) -> list:
    """Rolling without slipping of both wheels on flat ground (the generic constraints.RollingWheel;
    the planar root keeps the axle at the wheel radius, so no normal row)."""
    from ..constraints import RollingWheel
    rw = mech.params["RW"]
    return [RollingWheel("wheel_left_joint", rw), RollingWheel("wheel_right_joint", rw)]


# ==============================================================================================
# Scenarios
# ==============================================================================================

def _check_payload(mech, Q, what="payload start Q"):
    lo, hi = mech.params["Qmin"], mech.params["Qmax"]
    if not (isinstance(Q, (int, float, np.floating)) and not isinstance(Q, bool) and lo <= Q <= hi):
        raise ZooError(f"{what} = {Q!r} m is outside the actuator's stroke [{lo:g}, {hi:g}] m (its reach)")


def passive(mech) -> Scenario:
    """No input, no friction, 0.25 s: the body released slightly tilted (theta1 = 0.05, theta2 =
    -0.03 rad), the payload thrown up the stroke at 1 m/s from mid-stroke so that it stays inside the
    stroke (the end stops, which dissipate, are not touched); energy is conserved."""
    lo, hi = mech.params["Qmin"], mech.params["Qmax"]
    Q0 = 0.5 * (lo + hi)
    return Scenario("passive", passive.__doc__, p0=[0.0, 0.0, 0.05, -0.03, Q0], pd0=[0, 0, 0, 0, 1.0],
                    t_final=0.25, inputs=None, friction=False)


# Width of the regularised Coulomb law of this mechanism's plants [rad/s or m/s]: the wheels' yaw
# mode is light (about 5e-4 kg m^2 per wheel angle), so the default 1e-3 would make the friction a
# damper of rate 2.6e4 1/s and RK4 would need 0.1 ms steps; with 0.05 the rate is 510 1/s.
SCENARIO_V_EPS = 0.05

EQUILIBRIA = {"upright": [0.0, 0.0, 0.0, 0.0, 0.1]}


def _relations():
    return ((lambda p: p["Qmin"] < p["Qmax"], "the stroke needs Qmin < Qmax"),
            (lambda p: 0 < p["La"] <= 2 * p["L2l"], "the actuator must sit on the lower part: 0 < La <= 2 L2l"))


SPEC = MechanismSpec(
    name="twip_extender",
    title="Two-wheeled inverted pendulum with a two-link body and a prismatic extender",
    paper="K. M. Goher and M. O. Tokhi, 'A New Configuration of Two-Wheeled Inverted Pendulum: A "
          "Lagrangian-Based Mathematical Approach' (conference paper)",
    xacro=robots_dir() / "twip_extender" / "twip_extender.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=ACTUATED,
    input_map=input_map,
    supports=supports,
    variants=VARIANTS,
    scenarios={"passive": passive},
    default_scenario="passive",
    demo_scenarios=("passive",),
    root_joint="planar",
    plant_extras=plant_extras,
    # the joints' velocities are independent under rolling (the root's follow from the wheels'); the
    # link-2 one is relative: theta2' - theta1'
    reduced_velocities=(("wheel_left_joint", 0, "ddeltaL"), ("wheel_right_joint", 0, "ddeltaR"),
                        ("link1_joint", 0, "dtheta1"), ("link2_joint", 0, "dtheta21"), ("payload_joint", 0, "dQ")),
    equilibria=EQUILIBRIA,
    relations=_relations(),
    citation=CITATION,
    plant_options={"v_eps": SCENARIO_V_EPS},
    status="model, simulation, replay, cross-check (31 terms), exact stick-slip, end stops, five-loop PID and LQR, "
           "damping study",
)


# ==============================================================================================
# Printed terms of the paper (Goher and Tokhi), for the cross-check, in the shape of the generic
# "quantity" kind (see lagrangian_zoo.crosscheck): Term(name, "quantity", printed=..., equation=...),
# a reference function fn(mech, values) -> float per term computed from Pinocchio, and ranges of
# every free symbol. Transcribed as printed in sympy syntax, with these readings (not errata):
#   the paper's L_21 (eq. 10) is L_2l; "cos_2" (eqs. 15-18) is cos(theta2); J_2L is J_2l;
#   L_2u(t), L_M(t) are written out by eqs. 19-20; the yaw rate phi' "follows from the wheels":
#   dphi = RW (ddeltaR - ddeltaL) / H; J_IB (eq. 6), which the paper never defines, is JIB, taken
#   as the intermediate body's inertia about the vertical through the axle at upright.
# Symbols: coordinates deltaL deltaR theta1 theta2 Q, rates d+name, accelerations dd+name, inputs
# TL TR Tm Fa Fd, parameters by their names (PARAMETERS), JIB, and the constants C3 ... C22.
# ==============================================================================================

L2UT = "(2*L2l + L2u + Q)"      # eq. 19
LMT = "(2*L2l + 2*L2u + Q)"     # eq. 20
S_CART = "RW/2*(ddeltaL + ddeltaR)"
DPHI = "(RW*(ddeltaR - ddeltaL)/H)"


def _planar_ke(m, a1, b2, J, rate, q_dot=False):
    """The paper's planar kinetic energy of a point mass m at a1 along link 1 and b2 along link 2."""
    x = f"{S_CART} + {a1}*dtheta1*cos(theta1)" + (f" + {b2}*dtheta2*cos(theta2)" if b2 else "")
    z = f"{a1}*dtheta1*sin(theta1)" + (f" + {b2}*dtheta2*sin(theta2)" if b2 else "")
    qd = "dQ**2 + " if q_dot else ""
    return f"1/2*{m}*({qd}({x})**2 + ({z})**2) + 1/2*{J}*{rate}**2"


ENERGY_PRINTED = {
    "T_c": ("eq. 5", "(MW*RW**2 + JW)*(ddeltaL**2 + ddeltaR**2)"),
    "T_vphi": ("eq. 6", "1/2*(2*JW + JIB)*dphi**2"),
    "T_1": ("eq. 7", _planar_ke("M1", "L1", None, "J1", "dtheta1")),
    "T_m": ("eq. 8", _planar_ke("Mm", "2*L1", None, "Jm", "dtheta1")),
    # eq. 9's transcription opens a bracket before M_2l's velocity terms and never closes it; read
    # with 1/2 J_2L theta2'^2 outside it, as eqs. 10-12 print their J terms (the other reading, J
    # inside, is T_2L_INSIDE below and in the model card)
    "T_2l": ("eq. 9", _planar_ke("M2l", "2*L1", "L2l", "J2l", "dtheta2")),
    "T_a": ("eq. 10", _planar_ke("Ma", "2*L1", "2*L2l", "Ja", "dtheta2")),
    "T_2u": ("eq. 11", _planar_ke("M2u", "2*L1", L2UT, "J2u", "dtheta2", q_dot=True)),
    "T_M": ("eq. 12", _planar_ke("M", "2*L1", LMT, "JM", "dtheta2", q_dot=True)),
    "V_1": ("eq. 13", "M1*g*L1*cos(theta1)"),
    "V_m": ("eq. 14", "Mm*g*(2*L1)*cos(theta1)"),
    "V_2l": ("eq. 15", "M2l*g*(2*L1*cos(theta1) + L2l*cos(theta2))"),
    "V_a": ("eq. 16", "Ma*g*(2*L1*cos(theta1) + 2*L2l*cos(theta2))"),
    "V_2u": ("eq. 17", f"M2u*g*(2*L1*cos(theta1) + 2*{L2UT}*cos(theta2))"),
    "V_M": ("eq. 18", f"M*g*(2*L1*cos(theta1) + 2*{LMT}*cos(theta2))"),
}
# The other reading of eq. 9's unclosed bracket: 1/2 J_2L theta2'^2 inside M_2l's bracket (then
# multiplied by M_2l: not an energy). It makes T_2l a typo and C20 demand M_2l J_2l / 2 (see
# ``reading_counts``).
T_2L_INSIDE = (f"1/2*M2l*(({S_CART} + 2*L1*dtheta1*cos(theta1) + L2l*dtheta2*cos(theta2))**2"
               f" + (2*L1*dtheta1*sin(theta1) + L2l*dtheta2*sin(theta2))**2 + 1/2*J2l*dtheta2**2)")
KINETIC_PARTS = ("T_c", "T_vphi", "T_1", "T_m", "T_2l", "T_a", "T_2u", "T_M")   # eq. 3
POTENTIAL_PARTS = ("V_1", "V_m", "V_2l", "V_a", "V_2u", "V_M")                  # eq. 4

# eqs. 21-22 (and 39 = 21 - 22) with the constants as symbols; the printed "1/2 C16 phi'_2" is read
# as 1/2 C16 phi'^2 (the only reading with the units of an energy)
T_PRINTED = ("C21*(ddeltaL**2 + ddeltaR**2) + C22*ddeltaL*ddeltaR + 1/2*C8*dQ**2 + 1/2*C16*dphi**2"
             " + C18*dtheta1**2 + 1/2*(C20 + C12*Q + C8*Q**2)*dtheta2**2"
             " + C9*RW/2*L1*dtheta1*(ddeltaL + ddeltaR)*cos(theta1)"
             " + RW/2*(C10 + C8*Q)*dtheta2*(ddeltaL + ddeltaR)*cos(theta2)"
             " + 2*L1*(C10 + C8*Q)*dtheta1*dtheta2*cos(theta1 - theta2)")
V_PRINTED = "C3*g*cos(theta1) + (C15 + C8*Q)*g*cos(theta2)"
CONSTANTS = ("C3", "C8", "C9", "C10", "C12", "C13", "C14", "C15", "C16", "C18", "C20", "C21", "C22")
UNUSED_CONSTANTS = ("C11", "C17", "C19")   # in the paper's range C8 ... C22 but used by no equation

ENERGY_CORRECTIONS = {
    "T_c": ("1/2*(MW*RW**2 + JW)*(ddeltaL**2 + ddeltaR**2)",
            "Missing 1/2: each wheel's energy is 1/2 M_W (R_W delta')^2 + 1/2 J_W delta'^2."),
    "T_2u": (f"1/2*M2u*(({S_CART} + 2*L1*dtheta1*cos(theta1) + {L2UT}*dtheta2*cos(theta2) + dQ*sin(theta2))**2"
             f" + (2*L1*dtheta1*sin(theta1) + {L2UT}*dtheta2*sin(theta2) - dQ*cos(theta2))**2)"
             " + 1/2*J2u*dtheta2**2",
             "Q' is along link 2, not orthogonal to the other velocities: the upper part's velocity is "
             "(x', z') + Q' (sin theta2, cos theta2); eq. 11 adds Q'^2 and drops the cross terms "
             "2 Q' (s sin theta2 + 2 L1 theta1' sin(theta2 - theta1))."),
    "T_M": (f"1/2*M*(({S_CART} + 2*L1*dtheta1*cos(theta1) + {LMT}*dtheta2*cos(theta2) + dQ*sin(theta2))**2"
            f" + (2*L1*dtheta1*sin(theta1) + {LMT}*dtheta2*sin(theta2) - dQ*cos(theta2))**2)"
            " + 1/2*JM*dtheta2**2",
            "As eq. 11: the payload's Q' is along link 2 (cross terms dropped in eq. 12)."),
    "V_2u": (f"M2u*g*(2*L1*cos(theta1) + {L2UT}*cos(theta2))",
             "Factor 2 on L_2u(t): eq. 19 already gives the COM's distance from O2 (and eq. 45 uses "
             "M_2u L_2u(t) without it)."),
    "V_M": (f"M*g*(2*L1*cos(theta1) + {LMT}*cos(theta2))",
            "Factor 2 on L_M(t), as in eq. 17 (eq. 20 is the payload's distance from O2)."),
}


def _sympy_namespace(extra=()):
    import sympy as sp
    names = [p.name for p in PARAMETERS] + list(NAMES) + ["d" + n for n in NAMES] + ["dd" + n for n in NAMES]
    names += ["TL", "TR", "Tm", "Fa", "Fd", "JIB", "dphi"] + list(CONSTANTS) + list(UNUSED_CONSTANTS) + list(extra)
    return {n: sp.Symbol(n, real=True) for n in names}


def _parse(text, ns):
    from ..symbolic import parse
    return parse(text, ns)


@lru_cache(maxsize=None)
def infer_constants(corrected: bool = False) -> dict:
    """Infer C3, C8 ... C22 by matching eqs. 21-22 to the sum of the component energies (eqs. 5-20,
    as printed, or with ``corrected`` energies), coefficient by coefficient of the monomials in the
    rates, Q and the sines and cosines of theta1, theta2 (sympy, exact).

    The yaw rate is kept as its own symbol dphi, as the paper writes it (eqs. 6, 21).
    Returns {"values": {C: sympy expression} for the constants the match determines consistently,
    "conflicts": {C: [the different values demanded by different coefficients]},
    "unmatched": [residual monomials no choice of constants can absorb (missing terms in eq. 21)],
    "undetermined": constants that appear in no matched equation}.
    C13 and C14 (eqs. 47-48) come from eq. 45 (the COM moment) the same way.
    """
    import sympy as sp
    ns = _sympy_namespace()
    table = dict(ENERGY_PRINTED)
    if corrected:
        table.update({k: (table[k][0], v[0]) for k, v in ENERGY_CORRECTIONS.items()})
    T = sum(_parse(table[k][1], ns) for k in KINETIC_PARTS)
    V = sum(_parse(table[k][1], ns) for k in POTENTIAL_PARTS)
    c1, s1, c2, s2 = sp.symbols("c1 s1 c2 s2")
    trig = {sp.cos(ns["theta1"]): c1, sp.sin(ns["theta1"]): s1, sp.cos(ns["theta2"]): c2, sp.sin(ns["theta2"]): s2}
    gens = [ns["d" + n] for n in NAMES] + [ns["dphi"], ns["Q"], c1, s1, c2, s2, ns["g"]]
    consts = [ns[c] for c in CONSTANTS]
    # eq. 45 (and 46 by cos): the IB's moment about the axle as printed, against C13, C14 of eq. 47
    moment = _parse(f"(M1*L1 + Mm*(2*L1) + 2*L1*(M2l + Ma + M2u + M))*sin(theta1)"
                    f" + (L2l*M2l + 2*L2l*Ma + M2u*{L2UT} + M*{LMT})*sin(theta2)", ns)
    moment_c = _parse("C13*sin(theta1) + (C14 + C8*Q)*sin(theta2)", ns)
    eqs = []
    for lhs, rhs in ((T, _parse(T_PRINTED, ns)), (V, _parse(V_PRINTED, ns)), (moment, moment_c)):
        diff = sp.expand(sp.expand(sp.expand_trig(lhs - rhs)).subs(trig).subs({s1**2: 1 - c1**2, s2**2: 1 - c2**2}))
        poly = sp.Poly(diff, *gens)
        eqs += [(mon, sp.expand(coef)) for mon, coef in poly.terms()]
    values, conflicts, unmatched = {}, {}, []
    pending = [(m, e, e) for m, e in eqs if e != 0]
    # solve one-unknown equations first, substitute, repeat (the system is triangular in practice)
    for _ in range(len(consts) + 1):
        progress = False
        rest = []
        for mon, e0, e in pending:
            e = sp.expand(e.subs(values))
            if e == 0:
                continue
            unknowns = [c for c in consts if e.has(c)]
            if len(unknowns) == 1 and unknowns[0] not in values:
                sol = sp.solve(e, unknowns[0])
                if len(sol) == 1:
                    values[unknowns[0]] = sp.factor(sol[0])
                    progress = True
                    continue
            rest.append((mon, e0, e))
        pending = rest
        if not progress:
            break
    for mon, e0, _ in pending:
        involved = [c for c in consts if e0.has(c)]
        if not involved:   # a term of the energies that eqs. 21-22 have no place for
            unmatched.append(sp.Mul(*[g ** k for g, k in zip(gens, mon)]))
            continue
        for c in involved:  # the value this coefficient demands, the others as determined
            sol = sp.solve(e0.subs({k: v for k, v in values.items() if k != c}), c)
            conflicts.setdefault(str(c), [values.get(c)]).extend(sp.factor(x) for x in sol)
    for name in conflicts:
        values.pop(ns[name], None)
    used = {str(c) for c in values} | set(conflicts)
    return {"values": {str(k): v for k, v in values.items()}, "conflicts": conflicts,
            "unmatched": unmatched, "undetermined": [c for c in CONSTANTS if c not in used]}


def jib_definition() -> str:
    """J_IB (eq. 6), undefined in the paper: the intermediate body's inertia about the vertical
    through the axle with both links upright (the parts' axial inertias; the payload's JM)."""
    return "(r_link**2/2*(M1 + Mm + M2l + Ma + M2u) + JM)"


def _yaw_inertia_text() -> str:
    """The exact yaw inertia of the wheels' rotation and of the tilted body about the vertical
    through the axle: sum of m x^2 + (J sin^2 + I_axial cos^2) of the parts' pitch."""
    parts = [("M1", "J1", "M1*r_link**2/2", "L1*sin(theta1)", "theta1"),
             ("Mm", "Jm", "Mm*r_link**2/2", "2*L1*sin(theta1)", "theta1"),
             ("M2l", "J2l", "M2l*r_link**2/2", "2*L1*sin(theta1) + L2l*sin(theta2)", "theta2"),
             ("Ma", "Ja", "Ma*r_link**2/2", "2*L1*sin(theta1) + La*sin(theta2)", "theta2"),
             ("M2u", "J2u", "M2u*r_link**2/2", f"2*L1*sin(theta1) + {L2UT}*sin(theta2)", "theta2"),
             ("M", "JM", "JM", f"2*L1*sin(theta1) + {LMT}*sin(theta2)", "theta2")]
    body = " + ".join(f"{m}*({x})**2 + {J}*sin({th})**2 + {ia}*cos({th})**2" for m, J, ia, x, th in parts)
    return f"(2*MW*(3*RW**2 + wW**2)/12 + {body})"


YAW_CORRECTION = (f"1/2*{_yaw_inertia_text()}*dphi**2",
                  "Modelling assumption: eq. 6 lumps all yaw energy into a constant (2 J_W + J_IB); the tilted "
                  "body's yaw inertia depends on theta1, theta2 and Q (sum of m x^2 + J sin^2 + I_axial cos^2 of "
                  "its parts) and a wheel turns about its diameter with M_W (3 R_W^2 + w_W^2)/12, not J_W. "
                  "Equal at upright only with the wheels' diametral inertia.")

# Eqs. 40-44 (left-hand sides). Eqs. 40 and 44 are readable and transcribed as printed; eqs. 42-43
# are garbled beyond a faithful transcription ("(sin theta1 + sin theta2 + cos theta1 + cos theta2)",
# "(cos - sin theta1)", products of accelerations): unreadable, reconstructed below from eq. 39.
EOM_PRINTED = {
    "EOM1": ("eq. 40", "2*C21*dddeltaL + C22*dddeltaR - C9*RW/2*L1*dtheta1**2*sin(theta1)"
                       " + C9*RW/2*ddtheta1*cos(theta1) - RW/2*C10*dtheta2**2*sin(theta2)"
                       " + RW/2*C10*ddtheta2*cos(theta2) + RW/2*C8*dQ*dtheta2 + Q*ddtheta2 + dQ*cos(theta2)"
                       " - Q*dtheta2**2*sin(theta2) + ddtheta2*cos(theta2) - dtheta2**2*sin(theta2)"),
    "EOM2": ("eq. 41", "2*C21*dddeltaR + C22*dddeltaL - C9*RW/2*L1*dtheta1**2*sin(theta1)"
                       " + C9*RW/2*ddtheta1*cos(theta1) - RW/2*C10*dtheta2**2*sin(theta2)"
                       " + RW/2*C10*ddtheta2*cos(theta2) + RW/2*C8*dQ*dtheta2 + Q*ddtheta2 + dQ*cos(theta2)"
                       " - Q*dtheta2**2*sin(theta2) + ddtheta2*cos(theta2) - dtheta2**2*sin(theta2)"),
    "EOM3": ("eq. 42", None),
    "EOM4": ("eq. 43", None),
    "EOM5": ("eq. 44", "C8*ddQ - 1/2*(C12 + 2*C8*Q)*dtheta2**2 - RW/2*C8*dtheta2*(ddeltaL + ddeltaR)*cos(theta2)"
                       " - 2*L1*C8*dtheta1*dtheta2*cos(theta1 - theta2) + C8*g*cos(theta2)"),
}
EOM_UNREADABLE = {
    "EOM3": "2 C18 theta1'' + C22 delta_L'' + C9 (R_W/2) L1 (delta_L'' + delta_R'') cos theta1 - ... - C3 g sin theta1 "
            "= 0; the middle terms multiply accelerations and rates by (sin theta1 + sin theta2 + cos theta1 + "
            "cos theta2)",
    "EOM4": "((C20 + C12 Q + C8 Q^2) + 2 L1 (C8 + C10)(sin theta1 + sin theta2 + cos theta1 + cos theta2)) "
            "theta2'' + ... = T_m - T_fm - L_d F_d",
}
# The paper's generalised forces, eqs. 25-29 (T_L, T_R, 0, T_M, F_a; friction eqs. 30-33 apart)
Q_PRINTED = {"Q1": "TL", "Q2": "TR", "Q3": "0", "Q4": "Tm", "Q5": "Fa"}

# The centre of mass of the intermediate body (links, motor, actuator, upper part, payload) about
# the axle, eqs. 45-48; Meq = M1 + Mm + M2l + Ma + M2u + M
MEQ = "(M1 + Mm + M2l + Ma + M2u + M)"
COM_PRINTED = {
    "LgMeq_sin": ("eq. 45", f"(M1*L1 + Mm*(2*L1) + 2*L1*(M2l + Ma + M2u + M))*sin(theta1)"
                            f" + (L2l*M2l + 2*L2l*Ma + M2u*{L2UT} + M*{LMT})*sin(theta2)"),
    "LgMeq_cos": ("eq. 46", f"(M1*L1 + Mm*(2*L1) + 2*L1*(M2l + Ma + M2u + M))*cos(theta1)"
                            f" + (L2l*M2l + 2*L2l*Ma + M2u*{L2UT} + M*{LMT})*cos(theta2)"),
    "Lg": ("eq. 47", f"(C13*sin(theta1) + (C14 + C8*Q)*sin(theta2))/({MEQ}*sin({{alpha}}))"),
    "alpha": ("eq. 48", "atan((C13*sin(theta1) + (C14 + C8*Q)*sin(theta2))"
                        "/(C13*cos(theta1) + (C14 + C8*Q)*cos(theta2)))"),
}
COM_PRINTED["Lg"] = (COM_PRINTED["Lg"][0], COM_PRINTED["Lg"][1].replace("{alpha}", COM_PRINTED["alpha"][1]))

# Corrections of the totals: eq. 21 with the constants of the corrected energies lacks the Q' cross
# terms of eqs. 11-12 (corrected) and has the constant yaw inertia of eq. 6
_T_CROSS = "C8*dQ*(RW/2*(ddeltaL + ddeltaR)*sin(theta2) + 2*L1*dtheta1*sin(theta2 - theta1))"
T_CORRECTED = (T_PRINTED.replace(" + 1/2*C16*dphi**2", "") + " + " + _T_CROSS + " + " + YAW_CORRECTION[0])
L_PRINTED = T_PRINTED + " - (" + V_PRINTED + ")"
L_CORRECTED = T_CORRECTED + " - (" + V_PRINTED + ")"


def printed_terms() -> list[dict]:
    """Every printed quantity, as the generic "quantity" kind wants it: name (the paper's symbol),
    equation, printed (sympy text; None: unreadable), corrected (text or None), reason, status if
    the correction agrees ("paper typo" or "modelling assumption"), and the sampling ("all" states,
    or "straight": delta_L' = delta_R', delta_L'' = delta_R'', where the yaw terms vanish)."""
    import sympy as sp
    rows = []
    for name, (eq, text) in ENERGY_PRINTED.items():
        corr, reason = ENERGY_CORRECTIONS.get(name, (None, ""))
        kind = "modelling assumption" if name in Q_CROSS_OMITTED else "paper typo"
        if name == "T_vphi":
            corr, reason, kind = YAW_CORRECTION[0], YAW_CORRECTION[1], "modelling assumption"
        rows.append(dict(name=name, equation=eq, printed=text, corrected=corr, reason=reason, status=kind))
    rows.append(dict(name="T", equation="eq. 21", printed=T_PRINTED, corrected=T_CORRECTED, status="paper typo",
                     reason="With the constants of the corrected energies (C21 with 1/2 J_W, C15 = C10) eq. 21 still "
                            "lacks the payload's Q' cross terms " + _T_CROSS +
                            " (no constants can supply them) and has eq. 6's constant yaw inertia."))
    rows.append(dict(name="V", equation="eq. 22", printed=V_PRINTED, corrected=V_PRINTED, status="paper typo",
                     reason="Form right; with the constants of the printed energies C15 carries the doubled "
                            "L_2u(t), L_M(t) of eqs. 17-18 and C8 is demanded twice as large as eq. 21's."))
    rows.append(dict(name="L", equation="eq. 39", printed=L_PRINTED, corrected=L_CORRECTED, status="paper typo",
                     reason="T - V of eqs. 21-22, corrected as those."))
    el = exact_reduced_eom()
    for k, (name, (eq, text)) in enumerate(EOM_PRINTED.items()):
        rows.append(dict(name=name, equation=eq, printed=text, corrected=str(el[k]),
                         status="modelling assumption" if name in Q_CROSS_OMITTED else "paper typo",
                         unreadable=EOM_UNREADABLE.get(name),
                         reason=("Reconstructed by Lagrange-d'Alembert from the corrected energies (eqs. 5-20 "
                                 "corrected, the exact yaw inertia) with the rolling constraint: "
                                 "exact_reduced_eom()." + {
                                     "EOM1": " As printed: the C9 theta1'' term lacks L1, the (R_W/2) C8 (Q' theta2' "
                                             "+ Q theta2'') cos theta2 - Q theta2'^2 sin theta2 group is garbled "
                                             "(terms without C8, R_W), the yaw (C16) terms are dropped. "
                                             + NONHOLONOMIC_NOTE,
                                     "EOM2": " As eq. 40. " + NONHOLONOMIC_NOTE,
                                     "EOM5": " As printed it is eq. 39's Euler-Lagrange equation exactly, so it "
                                             "inherits eq. 11-12's missing Q' cross terms: C8 (s' sin theta2 + 2 L1 "
                                             "(theta1'' sin(theta2 - theta1) - theta1'^2 cos(theta2 - theta1))). "
                                             + Q_CROSS_NOTE}
                                 .get(name, ""))))
    for name, text in Q_PRINTED.items():
        corr, reason = None, ""
        kind = "paper typo"
        if name == "Q3":
            corr, reason, kind = "-(TL + TR + Tm)", Q3_NOTE, "modelling assumption"
        rows.append(dict(name=name, equation="eq. 25", printed=text, corrected=corr, reason=reason,
                         status=kind))
    for name, (eq, text) in COM_PRINTED.items():
        rows.append(dict(name=name, equation=eq, printed=text, corrected=None, reason="", status="agrees"))
    for r in rows:
        r.setdefault("unreadable", None)
        r["sampling"] = "all"
    del sp
    return rows


# Eqs. 11-12 give the upper part and the payload the velocity Q' as if it were orthogonal to the
# rest (Q'^2 added, cross terms dropped), and eqs. 21 and 44 carry that through: one consistent
# omission of the paper's model, so every term that shows only it is labelled the same way.
Q_CROSS_OMITTED = ("T_2u", "T_M", "EOM5")
Q_CROSS_NOTE = ("Modelling assumption (an omission of the paper's model, consistent over eqs. 11, 12, 21 and 44, "
                "not a slip): Q' is treated as orthogonal to the other velocities of the upper part and the payload.")
PAPER_MOTORS = ("every motor stator reacts on the level chassis (eq. 25: Q3 = 0: the root joint must supply the "
                "moment TL + TR + Tm about the axle)")
Q3_NOTE = ("Modelling assumption: eq. 25's Q3 = 0 puts no motor reaction on link 1, i.e. every motor stator reacts "
           "on the level chassis, which only the planar root holds: the root must then supply the moment "
           "TL + TR + Tm about the axle from outside (a sky-hook; lagrangian_zoo.supports; variant `paper`). "
           "In the default model the wheel motors and the motor driving link 2 sit on link 1 (Table I, "
           "section II): each wheel torque reacts on theta1 (power T (delta' - theta1')) and T_m acts on "
           "theta2 - theta1, so Q3 = -(TL + TR + Tm).")
NONHOLONOMIC_NOTE = ("Eqs. 40-41 apply Euler-Lagrange to the wheel angles, which are not coordinates of a "
                     "yawing vehicle (its position is not a function of delta_L, delta_R: the rolling "
                     "constraint is nonholonomic): even corrected, eq. 39's Euler-Lagrange equations of the "
                     "wheels miss terms proportional to the yaw rate (about 1 % of the row's scale at the "
                     "random states), which Lagrange-d'Alembert supplies.")


def reading_counts(n_states: int = 20) -> dict:
    """The rule for an ambiguous transcription: {reading: {status: count}} of ``check_terms`` for each
    reading of eq. 9's unclosed bracket ("J outside" = the transcription used, "J inside" =
    ``T_2L_INSIDE`` with its correction), so that the model card can list both."""
    outside = ENERGY_PRINTED["T_2l"]
    out = {}
    try:
        for label, text, corr in (("J outside", outside[1], None),
                                  ("J inside", T_2L_INSIDE, (outside[1], "1/2 J_2l theta2'^2 inside M_2l's bracket "
                                                                         "(it would be multiplied by the mass)."))):
            ENERGY_PRINTED["T_2l"] = (outside[0], text)
            if corr is None:
                ENERGY_CORRECTIONS.pop("T_2l", None)
            else:
                ENERGY_CORRECTIONS["T_2l"] = corr
            infer_constants.cache_clear()
            _numeric.cache_clear()
            counts: dict = {}
            for r in check_terms(n_states=n_states):
                counts[r["status"]] = counts.get(r["status"], 0) + 1
            out[label] = counts
    finally:
        ENERGY_PRINTED["T_2l"] = outside
        ENERGY_CORRECTIONS.pop("T_2l", None)
        infer_constants.cache_clear()
        _numeric.cache_clear()
    return out


def _inertias(mech) -> dict:
    """pin.Inertia of every URDF link with mass, read from the URDF text by yourdfpy (not from the
    parameters): Pinocchio merges fixed links, so per-part energies need them."""
    import io
    import yourdfpy
    robot = yourdfpy.URDF.load(io.StringIO(mech.urdf), build_scene_graph=False, load_meshes=False)
    out = {}
    for link in robot.robot.links:
        if link.inertial is None or link.inertial.mass is None:
            continue
        T = link.inertial.origin if link.inertial.origin is not None else np.eye(4)
        R = T[:3, :3]
        out[link.name] = pin.Inertia(float(link.inertial.mass), T[:3, 3].copy(), R @ link.inertial.inertia @ R.T)
    return out


PART_LINKS = {"T_1": "link1", "T_m": "motor", "T_2l": "link2_lower", "T_a": "actuator", "T_2u": "link2_upper",
              "T_M": "payload"}
POTENTIAL_LINKS = {"V_1": "link1", "V_m": "motor", "V_2l": "link2_lower", "V_a": "actuator", "V_2u": "link2_upper",
                   "V_M": "payload"}


def reference_quantities(mech, values: dict, inertias=None) -> dict:
    """Every printed quantity computed from Pinocchio on ``mech`` at one state ``values`` (paper
    coordinates, d+ rates, dd+ accelerations, inputs TL TR Tm Fa): the parts' energies from frame
    velocities and the URDF's link inertias, centerOfMass of the link-1 subtree (the intermediate
    body), J^T (M J p'' + h) and J^T B u in paper coordinates (J = the coordinate map's Jacobian).

    Planar parts (T_1 ... T_M) are the parts' kinetic energies with the chassis's yaw rate set to
    zero (the paper writes them for planar motion; a link's yaw energy has no cross term with its
    planar motion); T_c is the wheels' energy less their rotation about the vertical; T_vphi is all
    that remains (the yaw energy). The chassis (axle), which the paper's energy omits, is left out
    of every quantity (see the model card)."""
    model = pin.Model(mech.model)
    # the paper's energy has no chassis (M_c is defined but never used): it is massless here
    model.inertias[model.getJointId("root_joint")] = pin.Inertia.Zero()
    data = model.createData()
    inertias = inertias or _inertias(mech)
    p = np.array([values[n] for n in NAMES])
    pd = np.array([values["d" + n] for n in NAMES])
    pdd = np.array([values.get("dd" + n, 0.0) for n in NAMES])
    q, v = mech.to_model(p, pd)
    J = mech.coordinates.jacobian(model)
    iv_yaw = model.joints[model.getJointId("root_joint")].idx_v + 2

    def ke(link, vv):
        pin.forwardKinematics(model, data, q, vv)
        pin.updateFramePlacements(model, data)
        fid = model.getFrameId(link)
        return 0.5 * float(inertias[link].vtiv(pin.getFrameVelocity(model, data, fid, pin.LOCAL)))

    v_planar = v.copy()
    v_planar[iv_yaw] = 0.0
    out = {}
    for name, link in PART_LINKS.items():
        out[name] = ke(link, v_planar)
    total = sum(ke(link, v) for link in inertias if link != "chassis")
    tc = 0.0
    for w in ("wheel_left", "wheel_right"):
        Iw = inertias[w].inertia   # about the COM, wheel frame: its z axis stays vertical
        tc += ke(w, v) - 0.5 * v[iv_yaw] ** 2 * Iw[2, 2]
    out["T_c"] = tc
    out["T_vphi"] = total - sum(out[k] for k in PART_LINKS) - tc
    out["T"] = total
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    g, rw = mech.params["g"], mech.params["RW"]
    for name, link in POTENTIAL_LINKS.items():
        fid = model.getFrameId(link)
        z = (data.oMf[fid].act(inertias[link].lever))[2]
        out[name] = inertias[link].mass * g * (z - rw)
    out["V"] = sum(out[k] for k in POTENTIAL_LINKS)
    out["L"] = out["T"] - out["V"]
    # centre of mass of the intermediate body, about the axle, in the chassis's heading frame
    pin.centerOfMass(model, data, q, True)
    jid = model.getJointId("link1_joint")
    # data.com[i] (i > 0) is the subtree's COM in joint i's frame; link1_joint's frame is at the axle
    # and pitched by theta1: rotate back to the (level) chassis frame
    rel = model.jointPlacements[jid].rotation @ (data.liMi[jid].rotation @ data.com[jid])
    meq = data.mass[jid]
    out["LgMeq_sin"], out["LgMeq_cos"] = meq * rel[0], meq * rel[2]
    out["Lg"] = float(np.hypot(rel[0], rel[2]))
    out["alpha"] = float(np.arctan2(rel[0], rel[2]))
    Mq = pin.crba(model, data, q)
    Mq = np.triu(Mq) + np.triu(Mq, 1).T
    h = pin.nonLinearEffects(model, data, q, v)
    eom = J.T @ (Mq @ (J @ pdd) + h)
    for i in range(5):
        out[f"EOM{i + 1}"] = float(eom[i])
    u = np.array([values.get(k, 0.0) for k in ("TL", "TR", "Tm", "Fa")])
    Qf = J.T @ (mech.input_matrix() @ u)
    for i in range(5):
        out[f"Q{i + 1}"] = float(Qf[i])
    return out


TERM_TOLERANCE = 1e-9   # relative to the term's largest reference magnitude over the states


@lru_cache(maxsize=None)
def _numeric(text, which: str):
    """A numpy function f(values dict) of a printed or corrected text: the constants are those
    inferred from the printed energies (``which`` = "printed"; C8 takes eq. 21's value, the first of
    its conflict) or from the corrected ones ("corrected"); J_IB and dphi as in the transcription."""
    import sympy as sp
    ns = _sympy_namespace()
    inf = infer_constants(corrected=(which == "corrected"))
    consts = {ns[k]: v for k, v in inf["values"].items()}
    consts.update({ns[k]: v[0] for k, v in inf["conflicts"].items()})
    expr = _parse(text, ns).subs(consts).subs({ns["JIB"]: _parse(jib_definition(), ns),
                                               ns["dphi"]: _parse(DPHI, ns)})
    syms = sorted(expr.free_symbols, key=str)
    f = sp.lambdify(syms, expr, "numpy")
    names = [str(s) for s in syms]
    return lambda values: float(f(*[values[n] for n in names])) if names else float(expr)


def sample_values(mech, n: int, seed: int = 0) -> list[dict]:
    """Random states: angles within +-0.8 rad, Q within the stroke, rates within +-2 /s,
    accelerations within +-5 /s^2, inputs within +-5 N m or N (seeded)."""
    rng = np.random.default_rng(seed)
    lo, hi = mech.params["Qmin"], mech.params["Qmax"]
    out = []
    for _ in range(n):
        v = dict(mech.params)
        for name in NAMES:
            v[name] = rng.uniform(lo, hi) if name == "Q" else rng.uniform(-0.8, 0.8)
            v["d" + name] = rng.uniform(-2, 2)
            v["dd" + name] = rng.uniform(-5, 5)
        for u in ("TL", "TR", "Tm", "Fa", "Fd"):
            v[u] = rng.uniform(-5, 5)
        out.append(v)
    return out


def check_terms(mech=None, n_states: int = 40, seed: int = 0) -> list[dict]:
    """Every printed quantity against Pinocchio (``reference_quantities``) at random states.

    Each row: name, equation, status ("agrees" | "paper typo" | "modelling assumption" |
    "unexplained"), err_printed, err_corrected (max relative error over the states; None when
    unreadable / no correction), and the texts. Classification as for the other cross-checks:
    agrees if the printed term agrees; else the correction's kind if the corrected term agrees;
    else unexplained.
    """
    from ..mechanism import load
    mech = mech or load("twip_extender")
    inertias = _inertias(mech)
    samples = {}
    for kind in ("all", "straight"):
        states = sample_values(mech, n_states, seed)
        if kind == "straight":
            for st in states:
                st["ddeltaR"] = st["ddeltaL"]
        samples[kind] = (states, [reference_quantities(mech, st, inertias) for st in states])
    rows = []
    for t in printed_terms():
        states, refs = samples[t["sampling"]]
        ref = np.array([r[t["name"]] for r in refs])
        scale = max(np.abs(ref).max(), 1e-300)

        def err(text, which):
            if text is None:
                return None
            f = _numeric(text, which)
            return float(np.abs(np.array([f(s) for s in states]) - ref).max() / scale)

        ep, ec = err(t["printed"], "printed"), err(t["corrected"], "corrected")
        if ep is not None and ep < TERM_TOLERANCE:
            status = "agrees"
        elif ec is not None and ec < TERM_TOLERANCE:
            status = t["status"] if t["status"] != "agrees" else "paper typo"
            if t["unreadable"]:
                status = "unreadable"
        else:
            status = "unexplained"
        rows.append({**t, "status": status, "err_printed": ep, "err_corrected": ec})
    return rows



# ----------------------------------------------------------------------------------------------
# Registration with the generic cross-check (kind "quantity"). The texts with the inferred
# constants written out (and the reconstructed equations) take seconds of sympy to build, too
# slow for every import of the registry: they are generated once into robots/twip_extender/
# printed_terms.json (``write_printed_terms``; a test fails when that file is stale).
# ----------------------------------------------------------------------------------------------

TERMS_FILE = robots_dir() / "twip_extender" / "printed_terms.json"


def generate_printed_terms() -> dict:
    """{"terms": [...]} with every text in plain symbols: the paper's constants replaced by their
    values inferred from the printed energies (printed texts) or the corrected ones (corrections),
    J_IB and dphi by their definitions."""
    import sympy as sp
    ns = _sympy_namespace()
    inf = {w: infer_constants(corrected=(w == "corrected")) for w in ("printed", "corrected")}

    def plain(text, which):
        if text is None:
            return None
        c = {ns[k]: v for k, v in inf[which]["values"].items()}
        c.update({ns[k]: v[0] for k, v in inf[which]["conflicts"].items()})
        e = _parse(text, ns).subs(c).subs({ns["JIB"]: _parse(jib_definition(), ns), ns["dphi"]: _parse(DPHI, ns)})
        return sp.sstr(e)

    out = []
    for r in printed_terms():
        out.append({"name": r["name"], "equation": r["equation"], "printed": plain(r["printed"], "printed"),
                    "corrected": plain(r["corrected"], "corrected"), "reason": r["reason"], "status": r["status"],
                    "unreadable": r["unreadable"] or "", "transcribed": r["printed"]})
    return {"source": "K. M. Goher and M. O. Tokhi, eqs. 5-22, 25-29, 39-48; constants inferred by "
                      "twip_extender.infer_constants", "terms": out}


def write_printed_terms(path=None) -> bool:
    """Write the generated terms file; True if it changed."""
    import json
    path = path or TERMS_FILE
    text = json.dumps(generate_printed_terms(), indent=1, sort_keys=True) + "\n"
    old = path.read_text() if path.exists() else None
    if old != text:
        from ..atomic import write_text
        write_text(path, text)
    return old != text


_REF_CACHE: dict = {}


def _reference(name):
    """fn(mech, values) for the cross-check: one Pinocchio evaluation per state serves every term."""
    def fn(mech, values):
        key = (id(mech), mech.variant, tuple(sorted((k, float(v)) for k, v in values.items())))
        if key not in _REF_CACHE:
            if len(_REF_CACHE) > 5000:
                _REF_CACHE.clear()
            _REF_CACHE[key] = reference_quantities(mech, {**mech.params, **values})
        return _REF_CACHE[key][name]
    fn.__name__ = f"reference_{name}"
    return fn


def _build_printed_terms():
    import json
    from ..crosscheck import Assumption, Correction, PrintedTerms, Term
    if not TERMS_FILE.exists():
        return None
    data = json.loads(TERMS_FILE.read_text())
    terms, corrections = [], []
    for r in data["terms"]:
        terms.append(Term(r["name"], "quantity", printed=r["printed"], equation=r["equation"], reference=r["name"],
                          unreadable=r["unreadable"]))
        if r["corrected"] is not None:
            kind = "modelling assumption" if r.get("status") == "modelling assumption" else "paper typo"
            corrections.append(Correction(r["name"], r["reason"], expr=r["corrected"], kind=kind))
    return PrintedTerms(
        source=data["source"], terms=tuple(terms), corrections=tuple(corrections), inputs=("TL", "TR", "Tm", "Fa"),
        assumptions=(Assumption(name=PAPER_MOTORS, variant="paper", description=Q3_NOTE),),
        # the paper's equations (crosscheck.paper_equations): eqs. 40-44 corrected = eq. 25's forces
        # as printed (Q3 = 0: the variant `paper`), friction (eqs. 30-33) left out
        equations={"lhs": ("EOM1", "EOM2", "EOM3", "EOM4", "EOM5"), "rhs": ("Q1", "Q2", "Q3", "Q4", "Q5"),
                   "as_printed": ("Q3",)},
        # near upright, where the paper's arctan (eq. 48) is the COM's angle; Q within the stroke
        ranges={"theta1": (-0.8, 0.8), "theta2": (-0.8, 0.8), "Q": (0.0, 0.2), "deltaL": (-3.0, 3.0),
                "deltaR": (-3.0, 3.0)},
        # eq. 47 is 0/0 at upright: the reference state (energies' zero) is tilted
        reference=(0.0, 0.0, 0.1, -0.05, 0.1),
        references={r["name"]: _reference(r["name"]) for r in data["terms"]})


SPEC.printed_terms = _build_printed_terms()


# ==============================================================================================
# Control in paper coordinates: linearisation, LQR and the paper's five PID loops (section V)
# ==============================================================================================

# Actuator limits (the paper gives none; chosen, stated in the model card): wheel motors 5 N m each
# (a geared hub motor of a small wheelchair-type vehicle), link-2 motor 5 N m, linear actuator 50 N
# (4.6 times the weight of the moving mass M2u + M).
INPUT_LIMITS = (5.0, 5.0, 5.0, 50.0)
CONTROL_RATE = 200.0   # Hz, zero-order hold


def control_model(mech, friction: str = "viscous"):
    """A Plant for control design: the mechanism's constraints and end stops, joint friction
    viscous only ("viscous": the Coulomb part is set-valued at rest and has no linearisation),
    all ("all") or none ("none")."""
    from ..plant import Plant
    model = pin.Model(mech.model)
    if friction in ("viscous", "none"):
        model.friction[:] = 0.0
    if friction == "none":
        model.damping[:] = 0.0
    extras = plant_extras(mech)
    elements = [e for e in extras["elements"] if not getattr(e, "is_friction", False)]
    if friction != "none":   # the bearings' friction as the joints': viscous only unless "all"
        import dataclasses
        elements += [e if friction == "all" else dataclasses.replace(e, mu=0.0) for e in wheel_bearings(mech)]
    return Plant(model, B=mech.input_matrix(), elements=elements, constraints=extras["constraints"])


def holding_input(mech, Q: float, theta2: float = 0.0) -> np.ndarray:
    """u_eq = (0, 0, 0, (M2u + M) g cos theta2): at upright only the actuator holds a load."""
    p = mech.params
    return np.array([0.0, 0.0, 0.0, (p["M2u"] + p["M"]) * p["g"] * math.cos(theta2)])


def paper_acceleration(mech, plant, p, pd, u) -> np.ndarray:
    """p'' from the plant (KKT with the rolling constraint): a = J p'' exactly (J constant)."""
    q, v = mech.to_model(p, pd)
    a = plant.acceleration(q, v, u)
    J = mech.coordinates.jacobian(mech.model)
    return np.linalg.lstsq(J, a, rcond=None)[0]


def linearize_paper(mech, Q: float = 0.1, plant=None, h: float = 1e-6):
    """(A, B) of x' = A x + B (u - u_eq) in paper coordinates x = (p - p_eq, p') about upright at
    rest with the payload at Q, by central differences of ``paper_acceleration`` (step h)."""
    from ..control import Linearization
    plant = plant or control_model(mech)
    p0 = np.array([0.0, 0.0, 0.0, 0.0, Q])
    u0 = holding_input(mech, Q)
    a0 = paper_acceleration(mech, plant, p0, np.zeros(5), u0)
    if np.abs(a0).max() > 1e-8:
        raise ZooError(f"upright with Q = {Q} m and u = {u0.tolist()} is not an equilibrium (p'' = {a0.tolist()})")
    A = np.zeros((10, 10))
    B = np.zeros((10, 4))
    A[:5, 5:] = np.eye(5)
    for k in range(5):
        e = np.zeros(5)
        e[k] = h
        A[5:, k] = (paper_acceleration(mech, plant, p0 + e, np.zeros(5), u0)
                    - paper_acceleration(mech, plant, p0 - e, np.zeros(5), u0)) / (2 * h)
        A[5:, 5 + k] = (paper_acceleration(mech, plant, p0, e, u0)
                        - paper_acceleration(mech, plant, p0, -e, u0)) / (2 * h)
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        B[5:, k] = (paper_acceleration(mech, plant, p0, np.zeros(5), u0 + e)
                    - paper_acceleration(mech, plant, p0, np.zeros(5), u0 - e)) / (2 * h)
    q_eq, _ = mech.to_model(p0)
    return Linearization(A=A, B=B, q_eq=q_eq, u_eq=u0, name="upright")


def min_jerk(t, t0, t1, x0, x1):
    """(x, x') of a minimum-jerk move from x0 at t0 to x1 at t1 (10 s^3 - 15 s^4 + 6 s^5)."""
    if t <= t0:
        return x0, 0.0
    if t >= t1:
        return x1, 0.0
    T = t1 - t0
    s = (t - t0) / T
    return (x0 + (x1 - x0) * (10 * s**3 - 15 * s**4 + 6 * s**5),
            (x1 - x0) * (30 * s**2 - 60 * s**3 + 30 * s**4) / T)


class LiftAndHoldReference:
    """The lift_and_hold references in paper coordinates: drive ``distance`` [m] forward (both wheels
    by distance / RW, minimum jerk over [t_drive, t_drive + T_drive]), then raise the payload from
    Q_start to Q_target [m] (minimum jerk over [t_lift, t_lift + T_lift]); links upright throughout.
    ``__call__(t)`` -> (p_ref (5,), pd_ref (5,))."""

    def __init__(self, mech, distance=1.0, Q_start=0.02, Q_target=0.18, t_drive=0.0, T_drive=4.0, t_lift=4.0,
                 T_lift=1.5):
        for name, Q in (("commanded payload height Q_target", Q_target), ("payload start Q_start", Q_start)):
            _check_payload(mech, Q, name)
        self.rw = mech.params["RW"]
        self.distance, self.Q_start, self.Q_target = float(distance), float(Q_start), float(Q_target)
        self.t_drive, self.T_drive, self.t_lift, self.T_lift = t_drive, T_drive, t_lift, T_lift

    def __call__(self, t):
        d, dd = min_jerk(t, self.t_drive, self.t_drive + self.T_drive, 0.0, self.distance / self.rw)
        Q, dQ = min_jerk(t, self.t_lift, self.t_lift + self.T_lift, self.Q_start, self.Q_target)
        return np.array([d, d, 0.0, 0.0, Q]), np.array([dd, dd, 0.0, 0.0, dQ])


class PaperState:
    """(p, p') of a controller's samples with the wheel angles unwrapped: the wheels are continuous
    joints, whose angle the coordinate map reads in (-pi, pi]; a controller tracking a drive of many
    turns needs the accumulated angle. Each call advances the unwrapped angles by the wrapped
    difference from the previous sample (velocity-aided: the predicted turn v dt is not wrapped), so
    call it once per control sample (under ZeroOrderHold) and ``reset`` before a rerun."""

    def __init__(self, mech):
        self.mech = mech
        self.reset()

    def reset(self):
        self._last = None

    def __call__(self, t, q, v):
        p, pd = self.mech.from_model(q, v)
        if self._last is not None:
            t0, p0, pd0 = self._last
            pred = p0[:2] + 0.5 * (pd0[:2] + pd[:2]) * (t - t0)
            p[:2] = pred + (p[:2] - pred + np.pi) % (2 * np.pi) - np.pi
        self._last = (t, p.copy(), pd.copy())
        return p, pd


class PaperLQR:
    """u = sat(u_eq(Q_ref) - K (x - x_ref(t))), x = (p, p') in paper coordinates (read from (q, v)
    by the coordinate map, wheel angles unwrapped: ``PaperState``), K a sampled-data LQR of
    ``linearize_paper``. Run it under ZeroOrderHold (one call per sample)."""

    def __init__(self, mech, K, reference, limits=INPUT_LIMITS):
        self.mech, self.K, self.ref = mech, np.asarray(K), reference
        self.limits = np.asarray(limits, dtype=float)
        self.state = PaperState(mech)

    def reset(self):
        self.state.reset()

    def __call__(self, t, q, v):
        p, pd = self.state(t, q, v)
        pr, pdr = self.ref(t)
        x = np.concatenate([p - pr, pd - pdr])
        u = holding_input(self.mech, pr[4]) - self.K @ x
        return np.clip(u, -self.limits, self.limits)


# Bryson's rule: allowed deviations (wheels 0.5 rad = 2.5 cm, links 0.05 rad, payload 1 cm; rates
# 5 rad/s, 0.5 rad/s, 0.1 m/s) and inputs at their limits
# Bryson scales of x = (p - p_eq, p'): links 0.03 and 0.015 rad (with the wheel motors on link 1 the
# body must lean to accelerate; 0.05 rad let link 2 swing 0.06 rad in lift_and_hold)
LQR_SCALES = (0.5, 0.5, 0.03, 0.015, 0.01, 5.0, 5.0, 0.5, 0.5, 0.1)


# control data for the generic tools (`lagrangian-zoo linearize`): the reduced state (paper
# coordinates, joint rates), Bryson scales as LQR_SCALES, limits INPUT_LIMITS
SPEC.extras["control"] = {"target": "upright", "input_limits": INPUT_LIMITS,
                          "reduced": {"coordinates": None, "scales": dict(zip(
                              NAMES + ("ddeltaL", "ddeltaR", "dtheta1", "dtheta21", "dQ"), LQR_SCALES))}}


def lqr_gain(mech, rate=CONTROL_RATE, scales=LQR_SCALES, limits=INPUT_LIMITS, lin=None):
    from ..control import lqr
    lin = lin or linearize_paper(mech)
    Qw = np.diag(1.0 / np.asarray(scales, dtype=float) ** 2)
    Rw = np.diag(1.0 / np.asarray(limits, dtype=float) ** 2)
    return lqr(lin, Qw, Rw, period=1.0 / rate)


class FiveLoopPID:
    """The paper's control strategy (section V): five PID loops on the control core's ``PID``
    (back-calculation anti-windup, outputs clipped at the actuators' limits):

      wheel L, wheel R: e = delta_ref - delta (each wheel's angle)          -> T_L, T_R
      link 1:           e = theta1 - theta1_ref, theta1_ref = -kc (mean wheel error) - kcv (its rate)
                                                                           -> added to T_L and T_R
      link 2:           e = -theta2 (absolute, upright)                      -> T_m
      payload:          e = Q_ref - Q, plus the feed-forward (M2u + M) g    -> F_a

    Link 1 is balanced through the wheels; its setpoint comes from the wheels' mean position error
    (a cascade): a wheeled inverted pendulum needs that positive position feedback in the common
    mode, which the wheels' own loops (negative feedback, needed for the yaw) cannot give. The link-1
    loop's error is theta1 - ref (not ref - theta1) because a forward tilt needs a forward torque.
    Derivatives use the measured rates. Gains: ``PID_GAINS`` (tuned on ``linearize_paper``).
    """

    def __init__(self, mech, reference, gains=None, limits=INPUT_LIMITS, rate=CONTROL_RATE):
        from ..control import PID
        g = dict(PID_GAINS if gains is None else gains)
        self.mech, self.ref, self.g = mech, reference, g
        self.limits = np.asarray(limits, dtype=float)
        self.pid = PID(kp=[g["kpw"], g["kpw"], g["kp1"], g["kp2"], g["kpQ"]],
                       ki=[g["kiw"], g["kiw"], g["ki1"], g["ki2"], g["kiQ"]],
                       kd=[g["kdw"], g["kdw"], g["kd1"], g["kd2"], g["kdQ"]],
                       limits=[limits[0], limits[1], limits[0], limits[2], limits[3]])
        self.ff = (mech.params["M2u"] + mech.params["M"]) * mech.params["g"]
        self.state = PaperState(mech)

    def reset(self):
        self.pid.reset()
        self.state.reset()

    def errors(self, t, q, v):
        p, pd = self.state(t, q, v)
        pr, pdr = self.ref(t)
        g = self.g
        mean_e = 0.5 * ((p[0] - pr[0]) + (p[1] - pr[1]))
        mean_r = 0.5 * ((pd[0] - pdr[0]) + (pd[1] - pdr[1]))
        th1_ref = -g["kc"] * mean_e - g["kcv"] * mean_r
        e = np.array([pr[0] - p[0], pr[1] - p[1], p[2] - th1_ref, -p[3], pr[4] - p[4]])
        rate = np.array([pdr[0] - pd[0], pdr[1] - pd[1], pd[2] + g["kc"] * mean_r, -pd[3], pdr[4] - pd[4]])
        return e, rate

    def __call__(self, t, q, v):
        e, rate = self.errors(t, q, v)
        y = self.pid.step(t, e, rate)
        u = np.array([y[0] + y[2], y[1] + y[2], y[3], y[4] + self.ff])
        return np.clip(u, -self.limits, self.limits)


def pid_feedback_matrix(g) -> np.ndarray:
    """The PD part of ``FiveLoopPID`` as u = -F x (x = (p, p'), paper coordinates, at rest
    references): for the linear design and the damping study."""
    F = np.zeros((4, 10))
    for w in (0, 1):
        F[w, w] += g["kpw"]
        F[w, 5 + w] += g["kdw"]
        # link-1 loop output kp1 (theta1 + kc mean + kcv mean') + kd1 (theta1' + kc mean'), to both wheels
        F[w, 2] -= g["kp1"]
        F[w, 7] -= g["kd1"]
        for k in (0, 1):
            F[w, k] -= g["kp1"] * g["kc"] / 2
            F[w, 5 + k] -= (g["kp1"] * g["kcv"] + g["kd1"] * g["kc"]) / 2
    F[2, 3], F[2, 8] = g["kp2"], g["kd2"]
    F[3, 4], F[3, 9] = g["kpQ"], g["kdQ"]
    return F


# PD gains of the five loops, tuned by minimising the spectral abscissa of the linearised closed
# loop (``pid_feedback_matrix``, Nelder-Mead from several starts; -2.43 1/s for the plant whose wheel
# motors reacted on the level chassis), then kc raised 1.5 times for the realisable plant (wheel
# motors on link 1): -1.54 1/s (the tuned kc gives -0.47 1/s there, and the spectral-abscissa
# optimum on this plant, -3.58 1/s, leans link 1 by 0.30 rad while driving lift_and_hold);
# integral action only on the payload loop (Ti = 1 s): on the wheel and link loops it would add
# slow unstable modes to a position loop of the wrong sign (see FiveLoopPID)
PID_GAINS = {"kpw": 0.4901, "kdw": 0.1036, "kiw": 0.0, "kp1": 11.994, "kd1": 2.6652, "ki1": 0.0,
             "kc": 0.0831, "kcv": 0.0228, "kp2": 166.66, "kd2": 1.9444, "ki2": 0.0,
             "kpQ": 49.503, "kdQ": 7.7813, "kiQ": 49.503}


def lift_and_hold(mech, controller: str = "pid", distance: float = 1.0, Q_target: float = 0.18,
                  Q_start: float = 0.02, push_force: float = 10.0, push_time: float = 6.5,
                  push_duration: float = 0.1, limits=INPUT_LIMITS, rate: float = CONTROL_RATE,
                  t_final: float = 9.0, dt: float = 1.25e-3, coulomb: str = "regularised") -> Scenario:
    """Balance upright, drive `distance` m forward (0-4 s), raise the payload from Q_start to
    Q_target m (4-5.5 s) and hold it, with a push F_d = push_force N backwards (-x) at L_d on
    link 2 for push_duration s at push_time s; controller "pid" (the paper's five loops) or "lqr"
    (sampled LQR on the linearised model in paper coordinates); limits (T_L, T_R, T_m [N m], F_a
    [N]); rate: control rate [Hz] (zero-order hold); coulomb: "regularised" or "exact" (stick-slip,
    adaptive integrator only). Starts at rest, upright, Q = Q_start."""
    from ..control import FramePush
    from ..control.saturation import check_limits
    from ..inputs import ZeroOrderHold
    if controller not in ("pid", "lqr"):
        from ..errors import unknown
        raise unknown("controller of lift_and_hold", controller, ("pid", "lqr"))
    if not (math.isfinite(rate) and rate > 0):
        raise ZooError(f"control rate {rate!r} Hz is not allowed; it must be > 0")
    limits = check_limits(limits, 4)
    ref = LiftAndHoldReference(mech, distance=distance, Q_start=Q_start, Q_target=Q_target)
    if controller == "pid":
        law = FiveLoopPID(mech, ref, limits=limits, rate=rate)
    else:
        law = PaperLQR(mech, lqr_gain(mech, rate=rate, limits=limits).K, ref, limits=limits)
    push = (FramePush("disturbance_point", [-push_force, 0.0, 0.0], push_time, push_duration),) if push_force else ()
    return Scenario(f"lift_and_hold{'_lqr' if controller == 'lqr' else ''}", lift_and_hold.__doc__,
                    p0=[0.0, 0.0, 0.0, 0.0, Q_start], pd0=[0.0] * 5, t_final=t_final,
                    inputs=ZeroOrderHold(law, 1.0 / rate), dt=dt, elements=push,
                    plant_options=_coulomb_option(coulomb))


def lift_and_hold_lqr(mech, **options) -> Scenario:
    """lift_and_hold with the LQR (options as lift_and_hold's)."""
    return lift_and_hold(mech, controller="lqr", **options)


# the options it takes are lift_and_hold's but the controller (what spec.scenario checks against)
_sig = inspect.signature(lift_and_hold)
lift_and_hold_lqr.__signature__ = _sig.replace(parameters=[p for n, p in _sig.parameters.items() if n != "controller"])


SPEC.scenarios.update({"lift_and_hold": lift_and_hold, "lift_and_hold_lqr": lift_and_hold_lqr})
SPEC.demo_scenarios = ("passive", "lift_and_hold")


def balance_recovery(mech, controller: str = "pid", tilt: float = 0.05, Q: float = 0.1, t_final: float = 4.0,
                     limits=INPUT_LIMITS, rate: float = CONTROL_RATE, dt: float = 5e-4,
                     coulomb: str = "regularised") -> Scenario:
    """Hold upright in place with the payload at Q [m] from a link-1 tilt of `tilt` rad at rest
    (the damping study's run): controller "pid" or "lqr"; coulomb "regularised" or "exact"
    (stick-slip, adaptive integrator only; measured: 11 stick-slip events in 2 s, balance 3e-14 J)."""
    from ..control.saturation import check_limits
    from ..inputs import ZeroOrderHold
    _check_payload(mech, Q, "payload height Q")
    limits = check_limits(limits, 4)
    ref = LiftAndHoldReference(mech, distance=0.0, Q_start=Q, Q_target=Q)
    if controller == "pid":
        law = FiveLoopPID(mech, ref, limits=limits, rate=rate)
    elif controller == "lqr":
        law = PaperLQR(mech, lqr_gain(mech, rate=rate, limits=limits).K, ref, limits=limits)
    else:
        from ..errors import unknown
        raise unknown("controller of balance_recovery", controller, ("pid", "lqr"))
    return Scenario("balance_recovery", balance_recovery.__doc__, p0=[0.0, 0.0, float(tilt), 0.0, Q], pd0=[0.0] * 5,
                    t_final=t_final, inputs=ZeroOrderHold(law, 1.0 / rate), dt=dt,
                    plant_options=_coulomb_option(coulomb))


def _coulomb_option(coulomb: str) -> dict:
    from ..plant import COULOMB_MODELS
    if coulomb not in COULOMB_MODELS:
        from ..errors import unknown
        raise unknown("Coulomb friction model", coulomb, COULOMB_MODELS)
    return {"coulomb": coulomb}


SPEC.scenarios["balance_recovery"] = balance_recovery


# ==============================================================================================
# The damping study the abstract promises: stability of the upright equilibrium against the joint
# damping c_v (linearisation: dominant eigenvalue, open loop and under the five PID loops) and
# against c_v and the Coulomb friction c_c by simulation (settling time of balance_recovery).
# ==============================================================================================

STRUCTURAL_ZERO = 1e-7   # |lambda| below this: the free wheel angles (cyclic coordinates), not a mode


def dominant_eigenvalue(A) -> complex:
    """The eigenvalue of largest real part, the structural zeros (the wheels' angles do not enter
    the dynamics; the payload at rest under a constant force neither) left out."""
    ev = np.linalg.eigvals(A)
    ev = ev[np.abs(ev) > STRUCTURAL_ZERO]
    return complex(ev[np.argmax(ev.real)])


def pid_closed_loop(lin, gains=None) -> np.ndarray:
    """Closed-loop matrix of the linearised plant under the five loops: the PD part u = -F x plus
    the integrators of the loops with ki > 0 (state z' = e)."""
    g = dict(PID_GAINS if gains is None else gains)
    F = pid_feedback_matrix(g)
    ki = {"Q": g["kiQ"]}
    A = lin.A - lin.B @ F
    if ki["Q"] > 0:   # payload loop integral: F_a += kiQ z, z' = Q_ref - Q
        n = A.shape[0]
        Acl = np.zeros((n + 1, n + 1))
        Acl[:n, :n] = A
        Acl[:n, n] = lin.B[:, 3] * ki["Q"]
        Acl[n, 4] = -1.0
        return Acl
    return A


def damping_study_item(item: dict) -> dict:
    """One point of the study (module level, so ``sweep.run_many`` can send it to a process):
    item = {"cv": .., "cc": .., "simulate": bool}. Returns the open-loop and PID closed-loop
    dominant eigenvalues at upright (Q = 0.1 m) and, if simulated, the PID settling time of
    balance_recovery (|theta1|, |theta2| < 5 mrad to the end, from a 0.05 rad tilt) [s]."""
    from ..control.metrics import settle_time
    from ..mechanism import load
    from ..run import run_scenario
    mech = load("twip_extender", cv=item["cv"], cc=item.get("cc", 0.0))
    lin = linearize_paper(mech, Q=0.1)
    out = {"cv": item["cv"], "cc": item.get("cc", 0.0),
           "open_loop": dominant_eigenvalue(lin.A), "pid": dominant_eigenvalue(pid_closed_loop(lin))}
    if item.get("simulate"):
        # RK4 step within its stability bound for this friction (rate ~ c_v + c_c / v_eps over the
        # lightest constrained inertia, the wheels' yaw mode), at most 2.5 ms
        import scipy.linalg
        plant = mech.plant()
        q0, _ = mech.to_model([0, 0, 0, 0, 0.1])
        rate = dynamics_friction_rate(plant, q0)
        dt = min(2.5e-3, 2.0 / rate) if rate > 0 else 2.5e-3
        del scipy
        try:
            tr = run_scenario(mech, "balance_recovery", options={"t_final": item.get("t_final", 6.0), "dt": dt})
            err = np.maximum(np.abs(tr.p[:, 2]), np.abs(tr.p[:, 3]))
            out["settle"] = settle_time(tr.t, err, 5e-3)
            out["max_tilt"] = float(np.abs(tr.p[:, 2]).max())
            out["fell"] = bool(np.abs(tr.p[:, 2]).max() > 1.0)
        except ZooError as exc:   # a diverging run is a result of the study, not a failure
            out["settle"], out["max_tilt"], out["fell"], out["error"] = None, None, True, str(exc)
        out["dt"] = dt
    return out


def dynamics_friction_rate(plant, q) -> float:
    """The joint friction's fastest rate [1/s] for the plant's constrained motion (as simulate's
    RK4 check computes it)."""
    import scipy.linalg
    from .. import dynamics
    basis = scipy.linalg.null_space(plant.constraint_matrix(q)) if plant.constraints else None
    return dynamics.friction_stiffness(plant.model, plant.data, q, plant.v_eps, basis, D=plant.rest_damping())


def damping_study(cv_values=(0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0), cc_values=(0.0, 0.02, 0.05, 0.1, 0.2),
                  simulate: bool = True, workers: int = 1, executor=None) -> dict:
    """The sweep over c_v (linearisation, and simulation with the default c_c) and over c_c
    (simulation, default c_v), with ``sweep.run_many``. Returns {"cv": [rows], "cc": [rows]}."""
    from ..sweep import run_many
    cv_default = next(p.default for p in PARAMETERS if p.name == "cv")
    cc_default = next(p.default for p in PARAMETERS if p.name == "cc")
    items = [{"cv": float(c), "cc": cc_default, "simulate": simulate} for c in cv_values]
    items += [{"cv": cv_default, "cc": float(c), "simulate": True} for c in cc_values] if simulate else []
    rows = run_many(damping_study_item, items, workers=workers, executor=executor)
    return {"cv": rows[:len(cv_values)], "cc": rows[len(cv_values):]}


def damping_table(study: dict) -> str:
    """Markdown tables of a ``damping_study`` result."""
    def fmt(r):
        if r.get("settle") is not None:
            return f"{r['settle']:.2f}"
        return "falls" if r.get("fell") else "not settled (limit cycle)"
    lines = ["| c_v [N m s/rad] | open loop: dominant Re(lambda) [1/s] | PID: dominant Re(lambda) [1/s] "
             "| PID settling time [s] |", "|---|---|---|---|"]
    for r in study["cv"]:
        lines.append(f"| {r['cv']:g} | {r['open_loop'].real:.3f} | {r['pid'].real:.3f} | "
                     f"{fmt(r) if 'settle' in r else '-'} |")
    if study.get("cc"):
        lines += ["", "| c_c [N m] (c_v default) | PID settling time [s] | max abs(theta1) [rad] |", "|---|---|---|"]
        for r in study["cc"]:
            mt = "-" if r.get("max_tilt") is None else f"{r['max_tilt']:.3f}"
            lines.append(f"| {r['cc']:g} | {fmt(r)} | {mt} |")
    return "\n".join(lines) + "\n"


def plot_damping_study(study: dict, path=None):
    """Two panels: dominant Re(lambda) against c_v (open loop and PID), and the PID settling time
    against c_v and c_c. Saved to ``path`` (PNG) if given; returns the figure."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    cv = [r["cv"] for r in study["cv"]]
    a.plot(cv, [r["open_loop"].real for r in study["cv"]], "o-", label="open loop")
    a.plot(cv, [r["pid"].real for r in study["cv"]], "s-", label="five-loop PID")
    a.axhline(0.0, color="k", lw=0.8)
    a.set_xlabel("joint viscous damping c_v [N m s/rad]")
    a.set_ylabel("dominant Re(lambda) [1/s]")
    a.set_title("upright equilibrium (linearised, Q = 0.1 m)")
    a.legend()
    if any("settle" in r for r in study["cv"]):
        b.plot(cv, [np.nan if r.get("settle") is None else r["settle"] for r in study["cv"]], "o-",
               label="vs c_v (c_c = 0.02)")
    if study.get("cc"):
        b.plot([r["cc"] for r in study["cc"]], [np.nan if r.get("settle") is None else r["settle"]
                                                for r in study["cc"]], "s-", label="vs c_c [N m] (c_v = 0.1)")
    b.set_xlabel("friction coefficient")
    b.set_ylabel("PID settling time to 5 mrad [s]")
    b.set_title("balance recovery from a 0.05 rad tilt")
    b.legend()
    if path is not None:
        from pathlib import Path

        from ..atomic import atomic_output
        with atomic_output(path) as f:  # whole or not at all
            fig.savefig(f, format=Path(path).suffix[1:] or "png", dpi=110)
    return fig
