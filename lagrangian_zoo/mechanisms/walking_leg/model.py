"""walking_leg's model: parameters and their sources, the coordinate map (paper coordinates <->
Pinocchio's free flyer), the foot spring, the ground contact's constants and the prescribed motion
of the vehicle body (the moving base).

Axes (settled from the equations, model card): the paper's inertial frame E and body frame e0 have
E3 / e03 pointing DOWN, along gravity (E1 forward, E2 to the right): eq. 11 is the aerospace
yaw-pitch-roll sequence, eq. 13 puts the shoulder axis e11 on e03 with the hip/knee/foot axes
e_i3 perpendicular to it, and eq. 43's n_d3 = cos(q2+q3+q4) is the foot's cosine to e03. The
text's "E2 aligned with gravity" contradicts them and is not used. Pinocchio's world is z up:
r_world = P r_E with P = diag(1, -1, -1); the URDF body link is x forward, y left, z up, and
e0 = (x, -y, -z) of it.

Paper coordinates: R01, R02, R03 (vehicle COM in E [m]), phi, theta, psi (roll, pitch, yaw
[rad], eq. 11), q1 shoulder, q2 hip, q3 knee, q4 foot [rad] (= the URDF joint angles)."""
from __future__ import annotations

import numpy as np

from ...coordinates import FloatingBaseMap, JointCoordinateMap
from ...forces import JointSpring
from ...spec import Parameter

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


# Ground contact (stance): compliant, chosen because (1) the Plant's force-element path and both
# integrators take it as it is, with lift-off and touchdown happening by themselves (a rigid
# constraint would need a switched constraint set and impact maps), (2) its energy is a potential
# and its losses are counted, so the energy balance check covers the contact, and (3) the foot
# spring it loads is itself compliant. k: 1 mm of penetration under 20 N; c: about critical for
# the foot's effective mass (~0.05 kg); mu 0.8 (rubber foot on a hard floor, a typical value);
# v_eps 0.01 m/s: regularised Coulomb, a planted foot creeps at most ~v_eps |F_t| / (mu F_n).
CONTACT = {"k": 2.0e4, "c": 10.0, "mu": 0.8, "v_eps": 0.05}


def base_motion(mech, fn):
    """A PrescribedMotion of the free-flyer root from fn(t) -> (p, p', p'') of the paper's six base
    coordinates (R01, R02, R03 [m], phi, theta, psi [rad]) and their derivatives.

    The coordinate map runs once per distinct base state: a body that has come to rest (the stance
    after its descent) gives the same (p, p', p'') at every stage, and the map (~0.6 ms a call, 60
    calls per 1 ms control period) was most of a stance run's time. The last value is kept as one
    tuple, so that a shared scenario never pairs one state's key with another's value."""
    from ...plant import PrescribedMotion
    model = mech.model
    last = [None]   # (key: the base state's bytes, (q[:7], v[:6], a[:6]))

    def motion(t):
        p6, pd6, pdd6 = (np.asarray(x, dtype=float) for x in fn(t))
        key = np.concatenate([p6, pd6, pdd6]).tobytes()
        hit = last[0]
        if hit is None or hit[0] != key:
            p, pd, pdd = (np.concatenate([x, np.zeros(4)]) for x in (p6, pd6, pdd6))
            q, v = COORDINATES.to_model(model, p, pd)
            a = COORDINATES.acceleration_to_model(model, p, pd, pdd)
            hit = last[0] = (key, (q[:7], v[:6], a[:6]))
        return tuple(x.copy() for x in hit[1])

    return PrescribedMotion("root_joint", motion)
