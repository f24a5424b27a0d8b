"""Passenger rail vehicle: parameters and their sources, bodies and coordinates, suspension and contact elements.

Car body, two bolsters, two bogie frames, four wheelsets (37 DOF). Parameters: Manchester benchmark
vehicle 1 (S. Iwnicki, "Manchester benchmarks for rail vehicle simulation", Vehicle System Dynamics
30(3-4):295-313, 1998); bolsters chosen. Model card: robots/rail_vehicle/README.md.

Bodies (the paper's numbering): 1 car body; 2, 3 front and rear bolster; 4, 5 front and rear bogie
frame; 6, 7 the wheelsets of bogie 4, 8, 9 those of bogie 5. Each body is on its own chain of joints
from the track frame (x forward, y left, z up; it moves at the constant speed V on straight track,
so it is inertial). Coordinates (the paper's names, all absolute, in the track frame, from the
nominal unloaded position; angles z-y-x Euler, R = Rz(psi) Ry(phi) Rx(theta), T = R^T):
  car body, bogie frames: y, z, theta (roll), phi (pitch), psi (yaw);
  bolsters: y, z, theta;  wheelsets: y, z, theta, psi (no spin: the rolling speed is V / r0).
Suspension: ``lagrangian_zoo.forces.Bushing`` elements between the attachment frames the xacro
macro rv_suspension makes; wheel-rail contact: ``contact.WheelRailContact`` (stiff linearised Hertz spring
normal to the rail, Kalker's linear creep forces tangential) at the eight nominal contact points.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ...coordinates import JointCoordinateMap
from ...forces import Bushing
from ...paths import robots_dir
from ...spec import Parameter
from .contact import RaisedCosine, WheelRailContact, hertz, kalker

XACRO = robots_dir() / "rail_vehicle" / "rail_vehicle.urdf.xacro"

# ------------------------------------------------------------------------------------------------
# Parameters
# ------------------------------------------------------------------------------------------------
MB = "Manchester benchmark vehicle 1 (Iwnicki 1998; values as reproduced in public codes citing it)"
MB_UNCERTAIN = MB + "; marked uncertain there"
CHOSEN_BOLSTER = ("chosen: the benchmark has no bolster; a steel box beam 0.4 x 2.4 x 0.3 m (x, y, z) "
                  "of 600 kg, inertia m (b^2 + c^2)/12 etc.")
HERTZ = ("derived: Hertz contact (K. L. Johnson, Contact Mechanics, CUP 1985, section 4.2) of the "
         "wheel (rolling radius r0, conical: flat across) on the rail head (transverse radius R_rail) "
         "under the static wheel load N0")
KALKER = ("derived: Kalker's linear theory f = G a b C (J. J. Kalker, On the rolling contact of two "
          "elastic bodies in the presence of dry friction, PhD thesis, TH Delft 1967; C11, C22 "
          "interpolated in his table for Poisson's ratio 0.25) on the Hertz ellipse")


def _wheel_load(p):
    """Static vertical load per wheel [N]: the vehicle's weight over eight wheels."""
    return p["g"] * (p["m_c"] + 2 * p["m_b"] + 2 * p["m_bf"] + 4 * p["m_w"]) / 8.0


PARAMETERS = (
    Parameter("m_c", 32000.0, "kg", "positive", MB, "car body mass"),
    Parameter("Ixx_c", 56800.0, "kg m^2", "positive", MB, "car body roll inertia"),
    Parameter("Iyy_c", 1970000.0, "kg m^2", "positive", MB, "car body pitch inertia"),
    Parameter("Izz_c", 1970000.0, "kg m^2", "positive", MB, "car body yaw inertia"),
    Parameter("m_bf", 2615.0, "kg", "positive", MB, "bogie frame mass"),
    Parameter("Ixx_bf", 1722.0, "kg m^2", "positive", MB, "bogie frame roll inertia"),
    Parameter("Iyy_bf", 1476.0, "kg m^2", "positive", MB, "bogie frame pitch inertia"),
    Parameter("Izz_bf", 3067.0, "kg m^2", "positive", MB, "bogie frame yaw inertia"),
    Parameter("m_w", 1813.0, "kg", "positive", MB, "wheelset mass"),
    Parameter("Ixx_w", 1120.0, "kg m^2", "positive", MB, "wheelset roll inertia"),
    Parameter("Iyy_w", 112.0, "kg m^2", "positive", MB, "wheelset inertia about the axle (spin; unused)"),
    Parameter("Izz_w", 1120.0, "kg m^2", "positive", MB, "wheelset yaw inertia"),
    Parameter("m_b", 600.0, "kg", "positive", CHOSEN_BOLSTER, "bolster mass"),
    Parameter("Ixx_b", 292.5, "kg m^2", "positive", CHOSEN_BOLSTER, "bolster roll inertia"),
    Parameter("Iyy_b", 12.5, "kg m^2", "positive", CHOSEN_BOLSTER, "bolster pitch inertia"),
    Parameter("Izz_b", 296.0, "kg m^2", "positive", CHOSEN_BOLSTER, "bolster yaw inertia"),
    Parameter("x_bogie", 9.5, "m", "positive", MB, "bogie centre semi-spacing (the paper's x12)"),
    Parameter("a", 1.28, "m", "positive", MB, "bogie semi-wheelbase (the paper's x46)"),
    Parameter("b1", 1.0, "m", "positive", MB, "lateral semi-spacing of the primary springs (the paper's tW)"),
    Parameter("tB", 1.0, "m", "positive", MB, "lateral semi-spacing of the secondary springs (the paper's tB)"),
    Parameter("tC", 0.8, "m", "positive", "chosen: side bearings 1.6 m apart (the paper's tC)",
              "lateral semi-spacing of the car body - bolster side bearings"),
    Parameter("r0", 0.46, "m", "positive", MB, "nominal rolling radius (the paper's r)"),
    Parameter("l0", 0.75, "m", "positive", MB + " (about 0.75 m, standard gauge)",
              "half distance between the contact points of a wheelset"),
    Parameter("z_c", 1.8, "m", "positive", MB_UNCERTAIN, "car body centre of mass above rail"),
    Parameter("z_b", 0.9, "m", "positive", "chosen: bolster between bogie frame and car body floor",
              "bolster centre of mass above rail"),
    Parameter("z_bf", 0.6, "m", "positive", MB, "bogie frame centre of mass above rail"),
    Parameter("z_sb", 1.0, "m", "positive", "chosen: top of the bolster", "side bearings above rail"),
    Parameter("z_sec", 0.75, "m", "positive", "chosen: between bogie frame and bolster",
              "secondary suspension above rail"),
    # suspension (per element: primary per axlebox, secondary and side bearings per side)
    Parameter("kx_p", 31.391e6, "N/m", "nonnegative", MB, "primary longitudinal stiffness per axlebox", "plant"),
    Parameter("ky_p", 3.884e6, "N/m", "nonnegative", MB, "primary lateral stiffness per axlebox", "plant"),
    Parameter("kz_p", 1.22e6, "N/m", "nonnegative", MB + " (one copy: 1.2e6)",
              "primary vertical stiffness per axlebox", "plant"),
    Parameter("cz_p", 4.0e3, "N s/m", "nonnegative", MB, "primary vertical damping per axlebox", "plant"),
    Parameter("kx_s", 160.0e3, "N/m", "nonnegative", MB, "secondary longitudinal stiffness per side", "plant"),
    Parameter("ky_s", 160.0e3, "N/m", "nonnegative", MB, "secondary lateral stiffness per side", "plant"),
    Parameter("kz_s", 430.0e3, "N/m", "nonnegative", MB, "secondary vertical stiffness per side", "plant"),
    Parameter("cy_s", 32.0e3, "N s/m", "nonnegative", MB, "secondary lateral damping per side", "plant"),
    Parameter("cz_s", 20.0e3, "N s/m", "nonnegative", MB, "secondary vertical damping per side", "plant"),
    Parameter("k_arb", 940.0e3, "N m/rad", "nonnegative", MB_UNCERTAIN,
              "anti-roll bar roll stiffness per bogie (bolster - bogie frame)", "plant"),
    Parameter("kz_cb", 20.0e6, "N/m", "nonnegative",
              "chosen: side bearing, 47 x the secondary vertical stiffness (the benchmark's secondary "
              "acts car body - bogie; a stiff bolster - car body link keeps that)",
              "car body - bolster vertical stiffness per side (the paper's k_CB^z)", "plant"),
    Parameter("ky_cb", 10.0e6, "N/m", "nonnegative", "chosen: centre pivot, 62 x the secondary lateral stiffness",
              "car body - bolster lateral stiffness per side (the paper's k_CB^y)", "plant"),
    Parameter("cz_cb", 0.0, "N s/m", "nonnegative", "chosen: none",
              "car body - bolster vertical damping per side", "plant"),
    Parameter("cy_cb", 0.0, "N s/m", "nonnegative", "chosen: none",
              "car body - bolster lateral damping per side", "plant"),
    # wheel-rail contact
    Parameter("V", 30.0, "m/s", "nonnegative", "chosen: 108 km/h, below the linear critical speed",
              "forward speed (0: standing, no creep forces)", "plant",
              bounds=(0.0, 200.0, "the rail speed record is 160 m/s (TGV, 2007)")),
    Parameter("lam", 0.15, "1", "positive", "chosen: mid-range of the typical 0.05-0.3",
              "equivalent conicity", "plant"),
    Parameter("E", 2.1e11, "Pa", "positive", "steel (handbook value)", "Young's modulus of wheel and rail", "plant"),
    Parameter("nu", 0.25, "1", "positive", "Kalker's tabulated value (steel: 0.27-0.3)", "Poisson's ratio", "plant",
              bounds=(0.0, 0.5, "an isotropic solid's Poisson's ratio is at most 0.5 (incompressible)")),
    Parameter("R_rail", 0.3, "m", "positive", "UIC 60 / 60E1 rail head crown radius (EN 13674-1)",
              "transverse radius of the rail head", "plant"),
    Parameter("g", 9.81, "m/s^2", "positive", "standard gravity (rounded)", "gravity", target="model"),
    Parameter("N0", _wheel_load, "N", "positive", "derived: g (m_c + 2 m_b + 2 m_bf + 4 m_w) / 8",
              "static vertical load per wheel", "plant"),
    Parameter("k_hertz", lambda p: hertz(p)["k"], "N/m", "positive", HERTZ + "; linearised: 3 N0 / (2 delta0)",
              "wheel-rail Hertz contact stiffness per wheel", "plant"),
    Parameter("k_track", 1.0e8, "N/m", "positive",
              "chosen: order of magnitude of ballasted track under one wheel (rail pads and sleeper supports "
              "of 50-150 kN/mm each, the load spread over two to three sleepers)",
              "vertical track stiffness under one wheel", "plant"),
    Parameter("kc", lambda p: 1.0 / (1.0 / p["k_hertz"] + 1.0 / p["k_track"]), "N/m", "positive",
              "derived: Hertz contact and track in series, 1 / (1 / k_hertz + 1 / k_track)",
              "vertical wheel support stiffness per wheel", "plant"),
    Parameter("f11", lambda p: kalker(p)["f11"], "N", "positive", KALKER, "longitudinal creep coefficient", "plant"),
    Parameter("f22", lambda p: kalker(p)["f22"], "N", "positive", KALKER, "lateral creep coefficient", "plant"),
)
DAMPING = ("cz_p", "cy_s", "cz_s", "cz_cb", "cy_cb")

# the track irregularity of the scenario vertical_bump (scenarios.py sets them)
TRACK_PARAMETERS = (
    Parameter("bump_h", 0.0, "m", "nonnegative", "chosen: 0 = flat track (vertical_bump sets it)",
              "height of the vertical rail irregularity", "plant"),
    Parameter("bump_length", 2.0, "m", "positive", "chosen", "length of the irregularity", "plant"),
    Parameter("bump_x", 12.0, "m", "any", "chosen", "ground position where the irregularity starts", "plant"),
)


def _conicity_below_one(p):
    return 0 < p["lam"] < 1


RELATIONS = ((_conicity_below_one, "the equivalent conicity lam must lie in (0, 1)"),
             (lambda p: p["z_bf"] > p["r0"] and p["z_sb"] > p["z_b"] > p["z_sec"] > p["z_bf"],
              "heights must be ordered: r0 < z_bf < z_sec < z_b < z_sb"))


# where the model holds (tests sample states here): the linear wheel-rail contact and creep laws are
# valid for displacements of millimetres to centimetres and rotations of milliradians, about the
# default scenario's state; a 3 m lateral offset would put a wheel off its rail
VALID_STATES = {"p": 0.01, "pd": 0.05}

# consistent: the model as built; the others name the paper's assumptions (paper.py), whose variants
# change only the cross-check's reference quantities, not the URDF
VARIANTS = {"consistent": {}, "small_angles": {}, "com_attachments": {}, "no_anti_roll_bar": {}}


# ------------------------------------------------------------------------------------------------
# Force elements: suspension (Bushing) and wheel-rail contact (contact.WheelRailContact)
# ------------------------------------------------------------------------------------------------
BOLSTERS = {2: 4, 3: 5}           # bolster -> bogie below it
BOGIES = {4: (6, 7), 5: (8, 9)}   # bogie -> its wheelsets (front, rear)
WHEELSETS = (6, 7, 8, 9)


def suspension_elements(p: dict) -> list:
    """The vehicle's suspension as Bushing elements between the xacro's attachment frames."""
    out = []
    for ws in WHEELSETS:
        for s in "LR":
            out.append(Bushing(f"primary{ws}_{s}_a", f"primary{ws}_{s}_b", k=(p["kx_p"], p["ky_p"], p["kz_p"]),
                               c=(0.0, 0.0, p["cz_p"])))
    for n in BOLSTERS:
        for s in "LR":
            out.append(Bushing(f"cb{n}_{s}_a", f"cb{n}_{s}_b", k=(0.0, p["ky_cb"], p["kz_cb"]),
                               c=(0.0, p["cy_cb"], p["cz_cb"])))
            out.append(Bushing(f"sec{n}_{s}_a", f"sec{n}_{s}_b", k=(p["kx_s"], p["ky_s"], p["kz_s"]),
                               c=(0.0, p["cy_s"], p["cz_s"]), k_rot=(p["k_arb"] / 2, 0.0, 0.0)))
    return out


def contact_elements(p: dict, track=None) -> list:
    """The eight wheel-rail contacts (wheelsets 6-9, left and right) on the rail profile ``track``
    (None: flat, level rails; else z_rail(X) [m], e.g. a ``contact.RaisedCosine``)."""
    out = []
    for ws in WHEELSETS:
        for s, side in (("L", 1.0), ("R", -1.0)):
            out.append(WheelRailContact(f"wheelset{ws}_contact_{s}", side, side * p["l0"], p["kc"], p["f11"],
                                        p["f22"], p["V"], p["lam"], p["r0"], track))
    return out


def _track(p):
    """The rail height profile of parameters bump_* (None: flat)."""
    h = p.get("bump_h", 0.0)
    if not h:
        return None
    return RaisedCosine(h, p["bump_length"], p["bump_x"])


def plant_extras(mech) -> dict:
    p = mech.params
    return {"elements": suspension_elements(p) + contact_elements(p, _track(p))}


# ------------------------------------------------------------------------------------------------
# Coordinates: the paper's names, absolute (track frame), from the nominal unloaded position
# ------------------------------------------------------------------------------------------------
BODY_DOFS = {1: ("car_body", ("y", "z", "theta", "phi", "psi")),
             2: ("bolster2", ("y", "z", "theta")), 3: ("bolster3", ("y", "z", "theta")),
             4: ("bogie4", ("y", "z", "theta", "phi", "psi")), 5: ("bogie5", ("y", "z", "theta", "phi", "psi")),
             6: ("wheelset6", ("y", "z", "theta", "psi")), 7: ("wheelset7", ("y", "z", "theta", "psi")),
             8: ("wheelset8", ("y", "z", "theta", "psi")), 9: ("wheelset9", ("y", "z", "theta", "psi"))}
JOINT_OF = {"y": "y", "z": "z", "theta": "roll", "phi": "pitch", "psi": "yaw"}
_NAMES = [f"{d}{i}" for i, (_, dofs) in BODY_DOFS.items() for d in dofs]
_JOINTS = [f"{body}_{JOINT_OF[d]}" for i, (body, dofs) in BODY_DOFS.items() for d in dofs]
COORDINATES = JointCoordinateMap(names=_NAMES, joints=_JOINTS,
                                 units=["m" if n[0] in "yz" else "rad" for n in _NAMES])
DIRECTIONS = {"translation y": "lateral", "translation z": "vertical", "rotation x": "roll",
              "rotation y": "pitch", "rotation z": "yaw"}


def index(name: str) -> int:
    """Position of paper coordinate ``name`` (e.g. "y6") in the coordinate vector."""
    return _NAMES.index(name)


def static_state(mech) -> np.ndarray:
    """Paper coordinates of the static equilibrium under gravity (lagrangian_zoo.modes)."""
    from ...modes import static_equilibrium
    q = static_equilibrium(mech.plant(), pin.neutral(mech.model))
    return mech.from_model(q)[0]


