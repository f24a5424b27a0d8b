"""twip model: parameters and their sources, variants, coordinate map, input map (the motor
arrangements), rolling constraints, supports, the motor torque limit.

Two-wheeled self-balancing robot (twip): a platform on two wheels rolling without slipping, and a
body (pendulum) pitching about the axle.

Paper: E. Lew, "Modeling the Two-Wheeled Self-Balancing Robot", lecture slides, 2019. Default
parameters: NXTway-GS (Y. Yamamoto, "NXTway-GS (Self-Balancing Two-Wheeled Robot) Controller
Design", technical report, 2008). Model card: robots/twip/README.md.

Coordinates (paper order: the slides' q = (x0, y0, theta, theta_r, theta_l), then the pitch):
  x, y      axle midpoint in the world [m] (the planar root moves base_footprint on the floor z = 0;
            the axle is r above it)
  theta     heading, from the world x axis, counter-clockwise seen from above [rad]
  theta_r   right wheel angle (wheel at y = -d/2 of the platform) about the platform's +y [rad];
            > 0 rolls forward
  theta_l   left wheel angle (at y = +d/2), same sign
  alpha     body pitch about the axle, 0 upright, > 0 tilted forward (towards the heading) [rad]
Reduced velocities nu = (v, omega, alpha_dot): forward speed of the axle midpoint [m/s] (the planar
root's body-frame x velocity), yaw rate [rad/s], pitch rate [rad/s]. Rolling (the slides' eq.):
  r theta_r' = v + d/2 omega,   r theta_l' = v - d/2 omega,   no lateral velocity,
so d is the FULL track (wheel mid-plane to mid-plane): see the model card.
Inputs u = (tau_r, tau_l) [N m], the motor torques on the wheels. Variants:
  consistent   = body_motors (the default): the motors sit in the pitching body (the real
               NXTway-GS): each torque reacts on the body, B column = e_wheel - e_pitch (power
               tau (theta_w' - alpha'))
  slides       the slides' assumption: the torques act between each wheel and the platform, which
               does not pitch: the pitch equation has no input (EOM_alpha = 0). Not realisable: the
               planar root must then supply the moment tau_r + tau_l about the axle (a sky-hook;
               lagrangian_zoo.supports)
  no_rotor     the default without the motor rotors (Jm = 0), as the slides (cross-check)
The URDF is the same for all of them; the input map and the armature differ. The motor rotors
(NXTway-GS Jm, gear ratio 1) turn with their wheels: an armature Jm on each wheel joint.
"""
from __future__ import annotations

import math

import numpy as np

from ...constraints import RollingWheel
from ...coordinates import JointCoordinateMap, PlanarBaseCoordinateMap
from ...errors import StateError
from ...spec import Parameter

NXT = "NXTway-GS (Yamamoto 2008)"
PARAMETERS = (
    Parameter("r", 0.04, "m", "positive", f"{NXT}: R", "wheel radius"),
    Parameter("d", 0.14, "m", "positive", f"{NXT}: W (body width = track)",
              "track: distance between the wheels' mid-planes (the slides' d, full track)"),
    Parameter("w", 0.02, "m", "positive", "chosen: display and the wheels' diametral inertia", "wheel width"),
    Parameter("Mw", 0.03, "kg", "positive", f"{NXT}: m", "mass of each wheel (the slides' M_w)"),
    Parameter("Iw", lambda p: p["Mw"] * p["r"] ** 2 / 2, "kg m^2", "positive", f"{NXT}: Jw = m R^2/2",
              "wheel inertia about its axle (the slides' I_w)"),
    # the motor rotor (issue 19): NXTway-GS's Jm with gear ratio n = 1 (its table of parameters). Each rotor
    # turns relative to its stator (in the body) at the wheel's rate relative to the body, so its absolute
    # rate is alpha' + n (theta_w' - alpha') = theta_w', the wheel joint's own rate (the joint's parent is
    # the platform, which does not pitch): exactly an armature Jm on each wheel joint (see ``armature``)
    Parameter("Jm", 1e-5, "kg m^2", "nonnegative", f"{NXT}: Jm (DC motor rotor inertia; gear ratio n = 1)",
              "rotor inertia of each wheel motor about the axle (0: no rotor)", target="plant"),
    Parameter("M", 0.05, "kg", "positive", "chosen: NXTway-GS has no non-pitching part; a light axle carrier",
              "platform mass (the slides' M): yaws with the robot, does not pitch, COM on the axle"),
    Parameter("Ip", lambda p: p["M"] * p["d"] ** 2 / 12, "kg m^2", "positive",
              "chosen: M d^2/12 (a rod along the axle)", "platform yaw inertia (the slides' I_p)"),
    Parameter("m", 0.6, "kg", "positive", f"{NXT}: M", "body (pendulum) mass (the slides' m)"),
    Parameter("l", 0.072, "m", "positive", f"{NXT}: L = H/2", "axle to body COM (the slides' l)"),
    Parameter("IM", lambda p: p["m"] * p["l"] ** 2 / 3, "kg m^2", "positive", f"{NXT}: J_psi = M L^2/3",
              "body pitch inertia about its COM (the slides' I_M)"),
    Parameter("Jyaw", lambda p: p["m"] * (p["d"] ** 2 + p["D"] ** 2) / 12, "kg m^2", "positive",
              f"{NXT}: J_phi = M (W^2 + D^2)/12 (0.00106 at its M, W, D; derived, so it follows m)",
              "body yaw inertia about its COM"),
    Parameter("Jroll", lambda p: p["m"] * (p["d"] ** 2 + p["H"] ** 2) / 12, "kg m^2", "positive",
              "chosen: box M (W^2 + H^2)/12 with NXTway-GS W, H", "body roll inertia about its COM"),
    Parameter("H", 0.144, "m", "positive", f"{NXT}: H", "body height (display)"),
    Parameter("D", 0.04, "m", "positive", f"{NXT}: D", "body depth (display)"),
    Parameter("g", 9.81, "m/s^2", "positive", "standard gravity (NXTway-GS uses 9.81)", "gravity", target="model"),
)
# Jroll depends on H: derived defaults are resolved after the plain ones, so the order above is fine.

COORDINATES = PlanarBaseCoordinateMap(
    JointCoordinateMap(names=("theta_r", "theta_l", "alpha"),
                       joints=("wheel_right_joint", "wheel_left_joint", "pitch")))
REDUCED_VELOCITIES = (("root_joint", 0, "v"), ("root_joint", 2, "omega"), ("pitch", 0, "alpha_dot"))
ACTUATED = ("wheel_right_joint", "wheel_left_joint")
VARIANTS = {"consistent": {"variant": "consistent"}, "body_motors": {"variant": "consistent"},
            "slides": {"variant": "consistent"},
            # cross-check variants (see the model card): the slides' energies (no yaw inertia of the body,
            # no diametral inertia of the wheels), with the motors of `slides`; slides_planar also forms
            # its reference quantities as the slides do (planar decoupling: see references.PLANAR)
            "slides_yaw": {"variant": "slides_yaw"}, "slides_planar": {"variant": "slides_yaw"},
            # the slides have no motor rotor: the default model with Jm = 0 (slides_yaw, slides_planar have none
            # either, see ``rotor_inertia``)
            "no_rotor": {"variant": "consistent"}}
VARIANT_ALLOW = {v: frozenset({"wheel_left", "wheel_right", "body"}) for v in ("slides_yaw", "slides_planar")}
MOTORS_IN_BODY = {"consistent": True, "body_motors": True, "slides": False, "slides_yaw": False,
                  "slides_planar": False, "no_rotor": True}
# variants that reproduce the slides' energies, which have no motor rotor
WITHOUT_ROTOR = frozenset({"no_rotor", "slides_yaw", "slides_planar"})


def rotor_inertia(mech) -> float:
    """Jm [kg m^2] of each wheel motor's rotor in this variant: 0 in the slides' variants."""
    return 0.0 if mech.variant in WITHOUT_ROTOR else mech.params["Jm"]


def armature(mech) -> dict:
    """The rotors as joint armature (SPEC.armature): Jm on each wheel joint. Exact for n = 1: the rotor's
    kinetic energy 1/2 Jm (alpha' + n (theta_w' - alpha'))^2 is then 1/2 Jm theta_w'^2 (model card)."""
    Jm = rotor_inertia(mech)
    return {"wheel_right_joint": Jm, "wheel_left_joint": Jm}


def input_map(mech) -> np.ndarray:
    """B (nv x 2) for u = (tau_r, tau_l): e_wheel (slides) or e_wheel - e_pitch (motors in the body)."""
    model = mech.model
    B = np.zeros((model.nv, 2))
    pitch = model.joints[model.getJointId("pitch")].idx_v
    for k, joint in enumerate(ACTUATED):
        B[model.joints[model.getJointId(joint)].idx_v, k] = 1.0
        if MOTORS_IN_BODY[mech.variant]:
            B[pitch, k] = -1.0
    return B


def supports(mech) -> list:
    """What holds the robot in the world: the floor, at each wheel's contact point (lagrangian_zoo.supports)."""
    from ...supports import WheelContact
    r = mech.params["r"]
    return [WheelContact("wheel_right_joint", r), WheelContact("wheel_left_joint", r)]


def plant_extras(mech) -> dict:
    """The two rolling contacts (flat floor, normal +z), one line each."""
    r = mech.params["r"]
    return {"constraints": [RollingWheel("wheel_right_joint", r), RollingWheel("wheel_left_joint", r)]}


def paper_state(mech, x=0.0, y=0.0, theta=0.0, alpha=0.0, v=0.0, omega=0.0, alpha_dot=0.0, theta_r=0.0,
                theta_l=0.0):
    """(p, pd) in paper coordinates for a pose and reduced velocities (v, omega, alpha_dot): the wheel
    rates follow from rolling, r theta_r' = v + d/2 omega, r theta_l' = v - d/2 omega."""
    r, d = mech.params["r"], mech.params["d"]
    p = [x, y, theta, theta_r, theta_l, alpha]
    pd = [v * math.cos(theta), v * math.sin(theta), omega, (v + d / 2 * omega) / r, (v - d / 2 * omega) / r,
          alpha_dot]
    return p, pd


def check_rolling(mech, p, pd):
    """StateError unless the paper velocities pd roll without slipping at p (|A v| <= 1e-9)."""
    q, v = mech.to_model(p, pd)
    A = mech.plant().constraint_matrix(q)
    res = A @ v
    if np.abs(res).max() > 1e-9 * max(1.0, np.abs(v).max()):
        raise StateError(f"initial velocity pd = {np.round(pd, 6).tolist()} violates rolling without slipping "
                         f"(contact-point velocity rows {np.round(res, 6).tolist()} m/s); build it with "
                         f"twip.model.paper_state(mech, v=..., omega=..., alpha_dot=...)")
    return p, pd



# Motor torque limit, chosen: the NXT motor's stall torque Kt V / Rm at V = 8 V with NXTway-GS's
# Kt = 0.317 N m/A and Rm = 6.69 ohm (0.379 N m)
TAU_MAX = 0.317 * 8.0 / 6.69
