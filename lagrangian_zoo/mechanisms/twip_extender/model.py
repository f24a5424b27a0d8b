"""twip_extender's model: parameters and their sources, coordinate map, input map, force elements,
constraints, supports, equilibria.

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

import math

import numpy as np

from ...coordinates import JointCoordinateMap, as_vector
from ...errors import ZooError
from ...spec import Parameter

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
    from ...supports import WheelContact
    rw = mech.params["RW"]
    return [WheelContact("wheel_left_joint", rw), WheelContact("wheel_right_joint", rw)]


def plant_extras(mech) -> dict:
    from ...forces import EndStop
    p = mech.params
    elements = [EndStop("payload_joint", k=STOP_K, c=STOP_C, lower=p["Qmin"], upper=p["Qmax"])]
    elements += wheel_bearings(mech)
    return {"elements": elements, "constraints": rolling_constraints(mech)}


def wheel_bearings(mech) -> list:
    """The wheel bearings' friction on delta' - theta1' (variant `consistent`; none otherwise, the
    URDF's wheel joints carry it relative to the chassis). Both wheel joints and link1_joint hang
    from the chassis about the same axis, so v_wheel - v_link1 is the wheel's rate relative to link 1."""
    from ...forces import RelativeJointFriction
    if mech.variant == "paper":
        return []
    p = mech.params
    return [RelativeJointFriction(w, "link1_joint", b=p["cv"], mu=p["cc"])
            for w in ("wheel_left_joint", "wheel_right_joint")]


def rolling_constraints(mech) -> list:
    """Rolling without slipping of both wheels on flat ground (the generic constraints.RollingWheel;
    the planar root keeps the axle at the wheel radius, so no normal row)."""
    from ...constraints import RollingWheel
    rw = mech.params["RW"]
    return [RollingWheel("wheel_left_joint", rw), RollingWheel("wheel_right_joint", rw)]


def check_payload(mech, Q, what="payload start Q"):
    lo, hi = mech.params["Qmin"], mech.params["Qmax"]
    if not (isinstance(Q, (int, float, np.floating)) and not isinstance(Q, bool) and lo <= Q <= hi):
        raise ZooError(f"{what} = {Q!r} m is outside the actuator's stroke [{lo:g}, {hi:g}] m (its reach)")


# Width of the regularised Coulomb law of this mechanism's plants [rad/s or m/s]: the wheels' yaw
# mode is light (about 5e-4 kg m^2 per wheel angle), so the default 1e-3 would make the friction a
# damper of rate 2.6e4 1/s and RK4 would need 0.1 ms steps; with 0.05 the rate is 510 1/s.
SCENARIO_V_EPS = 0.05

EQUILIBRIA = {"upright": [0.0, 0.0, 0.0, 0.0, 0.1]}


def relations():
    return ((lambda p: p["Qmin"] < p["Qmax"], "the stroke needs Qmin < Qmax"),
            (lambda p: 0 < p["La"] <= 2 * p["L2l"], "the actuator must sit on the lower part: 0 < La <= 2 L2l"))
