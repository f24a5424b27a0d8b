"""Passenger rail vehicle: car body, two bolsters, two bogie frames, four wheelsets (37 DOF).

Paper: "Rail Vehicle Modelling and Simulation using Lagrangian Method" (journal article; authors,
venue and year not given in the transcription the model was built from).
Parameters: Manchester benchmark vehicle 1 (S. Iwnicki,
"Manchester benchmarks for rail vehicle simulation", Vehicle System Dynamics 30(3-4):295-313,
1998); bolsters chosen. Model card: robots/rail_vehicle/README.md.

Bodies (the paper's numbering): 1 car body; 2, 3 front and rear bolster; 4, 5 front and rear bogie
frame; 6, 7 the wheelsets of bogie 4, 8, 9 those of bogie 5. Each body is on its own chain of joints
from the track frame (x forward, y left, z up; it moves at the constant speed V on straight track,
so it is inertial). Coordinates (the paper's names, all absolute, in the track frame, from the
nominal unloaded position; angles z-y-x Euler, R = Rz(psi) Ry(phi) Rx(theta), T = R^T):
  car body, bogie frames: y, z, theta (roll), phi (pitch), psi (yaw);
  bolsters: y, z, theta;  wheelsets: y, z, theta, psi (no spin: the rolling speed is V / r0).
Suspension: ``lagrangian_zoo.forces.Bushing`` elements between the attachment frames the xacro
macro rv_suspension makes; wheel-rail contact: ``WheelRailContact`` (stiff linearised Hertz spring
normal to the rail, Kalker's linear creep forces tangential) at the eight nominal contact points.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Callable

import numpy as np
import pinocchio as pin

from ...coordinates import JointCoordinateMap
from ...crosscheck import Assumption, Correction, PrintedTerms, Term
from ...errors import ZooError
from ...forces import Bushing, _frame_id, _frame_jacobian
from ...paths import robots_dir
from ...spec import Citation, MechanismSpec, Parameter, Scenario

CITATION = Citation(
    title="Rail Vehicle Modelling and Simulation using Lagrangian Method", kind="journal article",
    note="authors, venue and year are not given in the transcription the model was built from; no DOI is known; "
         "parameters: S. Iwnicki, Manchester benchmarks for rail vehicle simulation, Vehicle System Dynamics "
         "30(3-4):295-313, 1998")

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


def _conicity_below_one(p):
    return 0 < p["lam"] < 1


RELATIONS = ((_conicity_below_one, "the equivalent conicity lam must lie in (0, 1)"),
             (lambda p: p["z_bf"] > p["r0"] and p["z_sb"] > p["z_b"] > p["z_sec"] > p["z_bf"],
              "heights must be ordered: r0 < z_bf < z_sec < z_b < z_sb"))


# ------------------------------------------------------------------------------------------------
# Hertz contact and Kalker's creep coefficients
# ------------------------------------------------------------------------------------------------
def hertz_ellipse(N: float, A: float, B: float, E: float, nu: float) -> dict:
    """Hertz contact of two bodies of the same steel under normal load N [N].

    A, B: relative curvatures [1/m] along x (rolling) and y, A = (1/R1x + 1/R2x)/2 etc.
    Returns the semi-axes a (along x), b (along y) [m], the approach delta [m] and the maximum
    pressure p0 [Pa]. Johnson (1985), eqs. 3.67-3.69 with E* = E / (2 (1 - nu^2)):
      B/A = ((a/b)^2 E(e) - K(e)) / (K(e) - E(e)) (a > b when A < B), e^2 = 1 - (b/a)^2,
      N = 2/3 pi p0 a b,  A = p0 b (K - E) / (E* e^2 a^2),  delta = p0 b K(e) / E*.
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipk

    if not (N > 0 and A > 0 and B > 0):
        raise ZooError(f"Hertz contact needs a load N > 0 and curvatures A, B > 0 (got {N}, {A}, {B})")
    Es = E / (2 * (1 - nu ** 2))
    swap = A > B
    A1, B1 = (B, A) if swap else (A, B)          # A1 <= B1: the semi-axis a lies along A1's direction
    ratio = B1 / A1

    def f(m):  # m = e^2
        K, Ee = ellipk(m), ellipe(m)
        return ((1 / (1 - m)) * Ee - K) / (K - Ee) - ratio

    m = 0.0 if ratio - 1 < 1e-12 else brentq(f, 1e-12, 1 - 1e-15, xtol=1e-15)
    K, Ee = ellipk(m), ellipe(m)
    km = math.pi / 4 if m == 0 else (K - Ee) / m
    a = (3 * N * km / (2 * math.pi * Es * A1)) ** (1 / 3)
    b = a * math.sqrt(1 - m)
    p0 = 3 * N / (2 * math.pi * a * b)
    delta = p0 * b * K / Es
    if swap:
        a, b = b, a
    return {"a": a, "b": b, "delta": delta, "p0": p0}


def hertz(p: dict) -> dict:
    """Contact ellipse of the nominal wheel (rolling radius r0, flat across) on the rail head
    (transverse radius R_rail) under the static wheel load N0, and the linearised vertical
    stiffness k = dN/d(delta) = 3 N0 / (2 delta0) (delta ~ N^(2/3))."""
    out = hertz_ellipse(p["N0"], 1 / (2 * p["r0"]), 1 / (2 * p["R_rail"]), p["E"], p["nu"])
    out["k"] = 1.5 * p["N0"] / out["delta"]
    return out


# Kalker (1967), table of the creep coefficients for Poisson's ratio 0.25 against a/b (a: rolling
# direction), as reproduced e.g. in V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle
# Systems, Academic Press 1984, table 5.1 (circle, a/b = 1: C11 = 4.12, C22 = 3.67).
KALKER_AB = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.11, 1.25, 1.43, 1.67, 2.0, 2.5, 3.33, 5.0, 10.0)
KALKER_C11 = (3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12, 4.22, 4.36, 4.54, 4.78, 5.10,
              5.57, 6.34, 7.78, 11.7)
KALKER_C22 = (2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67, 3.81, 3.99, 4.21, 4.50, 4.90,
              5.48, 6.40, 8.14, 12.8)


def kalker(p: dict) -> dict:
    """Kalker's linear creep coefficients f11 = G a b C11, f22 = G a b C22 [N], G = E / (2 (1 + nu)),
    C interpolated linearly in a/b in the table above."""
    h = hertz(p)
    ab = h["a"] / h["b"]
    if not KALKER_AB[0] <= ab <= KALKER_AB[-1]:
        raise ZooError(f"contact ellipse a/b = {ab:.3g} is outside Kalker's table (0.1 to 10)")
    G = p["E"] / (2 * (1 + p["nu"]))
    c11, c22 = np.interp(ab, KALKER_AB, KALKER_C11), np.interp(ab, KALKER_AB, KALKER_C22)
    gab = G * h["a"] * h["b"]
    return {"f11": gab * c11, "f22": gab * c22, "C11": float(c11), "C22": float(c22), "a_over_b": ab, **h}


# ------------------------------------------------------------------------------------------------
# Wheel-rail contact force element
# ------------------------------------------------------------------------------------------------
@dataclass
class WheelRailContact:
    """Forces at one wheel's nominal contact point (a frame fixed to the wheelset), world axes.

    Normal (vertical) F_Z = kc (z_rail - z) [N]: a linearised Hertz spring, bilateral (the wheel
    never lifts in these scenarios; F_Z > 0 is checked by the tests), no contact damping.
    Tangential: Kalker's linear creep, F_X = -f11 xi_x, F_Y = -f22 xi_y with the creepages
    xi = (slip velocity of the wheel over the rail) / V: the contact point's velocity in the
    track frame, plus V (the rail runs backwards past the track frame at V), minus the wheel's
    rolling velocity V r / r0 along the wheelset's heading; the rolling radius r = r0 + side lam
    (y - y_nominal) (side +1 left, -1 right; equivalent conicity lam). Linearised this is Wickens'
    model: xi_x = x'/V -+ lam y / r0, xi_y = y'/V - psi. Spin creep and the gravitational
    stiffness of the wheel profile are neglected. V = 0: no creep forces (standing vehicle).

    track: None (flat, level rails: the normal spring stores energy V = kc pen^2 / 2), or a
    function z_rail(X) [m] of the distance X along the ground (X = x + V t): then the rail does
    work and the whole force counts as external (stores_energy False).
    Q = J^T F with the contact frame's Pinocchio Jacobian (virtual work).
    """
    frame: str
    side: float
    y_nominal: float
    kc: float
    f11: float
    f22: float
    speed: float
    conicity: float
    r0: float
    track: Callable | None = None

    @property
    def stores_energy(self):
        return self.track is None

    def bind(self, model):
        self._f = _frame_id(model, self.frame)
        return self

    def forces(self, model, data, v, t):
        """(F (3,) world axes [N], linear Jacobian (3 x nv)); kinematics must be current."""
        M = data.oMf[self._f]
        p = M.translation
        J = _frame_jacobian(model, data, self._f)[:3]
        z_rail = 0.0 if self.track is None else float(self.track(p[0] + self.speed * t))
        F = np.array([0.0, 0.0, self.kc * (z_rail - p[2])])
        if self.speed > 0:
            r = self.r0 + self.side * self.conicity * (p[1] - self.y_nominal)
            slip = J @ v + np.array([self.speed, 0.0, 0.0]) - self.speed * (r / self.r0) * M.rotation[:, 0]
            F[0] = -self.f11 * slip[0] / self.speed
            F[1] = -self.f22 * slip[1] / self.speed
        return F, J

    def generalized_forces(self, model, data, q, v, t):
        F, J = self.forces(model, data, v, t)
        return J.T @ F, J.T @ np.array([0.0, 0.0, F[2]])

    def generalized_force(self, model, data, q, v, t):
        return self.generalized_forces(model, data, q, v, t)[0]

    def potential_energy(self, model, data, q) -> float:
        if self.track is not None:
            return 0.0
        return 0.5 * self.kc * data.oMf[self._f].translation[2] ** 2

    def kernel_item(self, model):
        """The compiled kernel's description (lagrangian_zoo.kernel.elements): kind "rail_contact",
        ints (parent joint, rail profile), doubles (side, y_nominal, kc, f11, f22, speed, conicity,
        r0, profile h, L, X0, frame placement). Flat rails and RaisedCosine profiles only."""
        from ...kernel.elements import PROFILES, NotCompiled, frame_item
        if self.track is None:
            profile, shape = PROFILES[None], [0.0, 1.0, 0.0]
        elif isinstance(self.track, RaisedCosine):
            profile, shape = PROFILES["raised_cosine"], [self.track.h, self.track.L, self.track.X0]
        else:
            raise NotCompiled(f"a WheelRailContact on a rail profile {type(self.track).__name__} (a Python "
                              f"function; the kernel has flat rails and RaisedCosine)")
        joint, placement = frame_item(model, self._f)
        return "rail_contact", [joint, profile], [self.side, self.y_nominal, self.kc, self.f11, self.f22,
                                                  self.speed, self.conicity, self.r0, *shape, *placement]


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


@dataclass(frozen=True)
class RaisedCosine:
    """A vertical rail irregularity of height h [m] and length L [m] starting at X0 [m] along the
    ground: z = h (1 - cos(2 pi (X - X0) / L)) / 2 on [X0, X0 + L], 0 elsewhere (both rails)."""
    h: float
    L: float
    X0: float

    def __call__(self, X):
        s = (X - self.X0) / self.L
        return 0.5 * self.h * (1 - math.cos(2 * math.pi * s)) if 0.0 <= s <= 1.0 else 0.0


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


# ------------------------------------------------------------------------------------------------
# Scenarios
# ------------------------------------------------------------------------------------------------
# RK4 step of the scenarios [s]: the stiffest modes (wheelsets on the track, bolsters on the side
# bearings) are at ~50 Hz; at 0.25 ms (w dt ~ 0.08) RK4's energy error over 0.2 s is below 1e-6 of the
# motion's energy scale (measured 2e-10 .. 6e-7), at 1 ms it is ~1e-3.
DT = 2.5e-4


def _check_speed(speed):
    if speed is None:
        return None
    try:
        s = float(speed)
    except (TypeError, ValueError):
        raise ZooError(f"speed {speed!r} is not a number (m/s)") from None
    if not (math.isfinite(s) and s >= 0):
        raise ZooError(f"speed {speed!r} m/s is not allowed; it must be >= 0")
    return s


def static(mech) -> Scenario:
    """Dropped at rest from the nominal unloaded position, damping on, standing (V = 0): settles
    to the static equilibrium (the wheel loads then sum to the weight)."""
    return Scenario("static", static.__doc__, p0=np.zeros(len(_NAMES)), pd0=np.zeros(len(_NAMES)),
                    t_final=8.0, params={"V": 0.0}, dt=1e-3)  # settling only: 1 ms is stable (w dt 0.3)


def passive(mech) -> Scenario:
    """No damping, standing (V = 0, no creep): from the static equilibrium with the car body
    displaced 10 mm laterally, 5 mm down and rolled 0.01 rad; energy is conserved."""
    p0 = static_state(mech)
    p0[index("y1")] += 0.01
    p0[index("z1")] -= 0.005
    p0[index("theta1")] += 0.01
    return Scenario("passive", passive.__doc__, p0=p0, pd0=np.zeros(len(_NAMES)), t_final=2.0,
                    friction=False, params={"V": 0.0, **{c: 0.0 for c in DAMPING}}, dt=DT)


def vertical_bump(mech, speed=None, height: float = 0.005, length: float = 2.0, t_final: float = 1.0) -> Scenario:
    """Both rails rise by a raised-cosine bump of ``height`` [m] over ``length`` [m], 1 m ahead of
    the front wheelset at t = 0; the vehicle runs over it at ``speed`` [m/s] (default: the
    mechanism's V), so each wheelset meets it in turn. Starts at the static equilibrium."""
    speed = _check_speed(speed)
    V = mech.params["V"] if speed is None else speed
    if not (V > 0):
        raise ZooError("vertical_bump needs a speed > 0 (set V or the option speed)")
    if not (height > 0 and length > 0):
        raise ZooError(f"bump height {height!r} m and length {length!r} m must be > 0")
    x_front = mech.params["x_bogie"] + mech.params["a"]
    return Scenario("vertical_bump", vertical_bump.__doc__, p0=static_state(mech), pd0=np.zeros(len(_NAMES)),
                    t_final=t_final, params={"V": V, "bump_h": height, "bump_length": length,
                                             "bump_x": x_front + 1.0}, dt=DT)


# Speeds of the lateral_kick scenarios: 0.8 and 1.1 times the linear critical speed at the default
# parameters (82.30 m/s at lam = 0.15, `lagrangian-zoo critical-speed rail_vehicle`; the model card);
# tests/test_rail_vehicle.py checks that the kick decays below and grows above.
V_BELOW, V_ABOVE = 66.0, 90.8


def lateral_kick(mech, speed=None, offset: float = 0.002, t_final: float = 2.0) -> Scenario:
    """The front wheelset (6) starts ``offset`` [m] to the left of its static position, at
    ``speed`` [m/s] (default: the mechanism's V); the rest at the static equilibrium."""
    speed = _check_speed(speed)
    limit = SPEC.extras["valid_states"]["p"]
    if not (math.isfinite(float(offset)) and abs(float(offset)) <= limit):
        raise ZooError(f"offset {offset!r} m is not allowed; |offset| <= {limit:g} m (where the linear "
                       f"wheel-rail contact holds; the flange clearance is about 8 mm)")
    p0 = static_state(mech)
    p0[index("y6")] += offset
    params = {} if speed is None else {"V": speed}
    return Scenario("lateral_kick", lateral_kick.__doc__, p0=p0, pd0=np.zeros(len(_NAMES)), t_final=t_final,
                    params=params, dt=DT)


def lateral_kick_below(mech) -> Scenario:
    """lateral_kick at 0.8 x the linear critical speed (default parameters): the hunting decays."""
    sc = lateral_kick(mech, speed=V_BELOW)
    sc.name, sc.description = "lateral_kick_below", lateral_kick_below.__doc__
    return sc


def lateral_kick_above(mech) -> Scenario:
    """lateral_kick at 1.1 x the linear critical speed (default parameters): the wheelsets hunt with
    growing amplitude (no flange contact in this model: nothing bounds the growth)."""
    sc = lateral_kick(mech, speed=V_ABOVE)
    sc.name, sc.description = "lateral_kick_above", lateral_kick_above.__doc__
    return sc


def scene(mech) -> list:
    """Static scene geometry for the replay: the two rails (and sleepers moving back at V)."""
    p = mech.params
    items = [{"name": f"rail_{s}", "box": [60.0, 0.07, 0.15], "xyz": [0.0, side * p["l0"], -0.075],
              "rgba": [0.45, 0.45, 0.5, 1.0]} for s, side in (("L", 1), ("R", -1))]
    for k in range(-50, 51):
        items.append({"name": f"sleeper_{k + 50}", "box": [0.25, 2.6, 0.15], "xyz": [0.6 * k, 0.0, -0.225],
                      "rgba": [0.55, 0.42, 0.3, 1.0], "velocity": [-p["V"], 0.0, 0.0], "wrap": 60.6})
    return items


SPEC = MechanismSpec(
    name="rail_vehicle",
    title="Rail vehicle: car body, 2 bolsters, 2 bogie frames, 4 wheelsets (37 DOF)",
    paper="'Rail Vehicle Modelling and Simulation using Lagrangian Method' (journal article); parameters: "
          "S. Iwnicki, 'Manchester benchmarks for rail vehicle simulation', Vehicle System Dynamics "
          "30(3-4):295-313, 1998",
    xacro=robots_dir() / "rail_vehicle" / "rail_vehicle.urdf.xacro",
    parameters=PARAMETERS + (
        Parameter("bump_h", 0.0, "m", "nonnegative", "chosen: 0 = flat track (vertical_bump sets it)",
                  "height of the vertical rail irregularity", "plant"),
        Parameter("bump_length", 2.0, "m", "positive", "chosen", "length of the irregularity", "plant"),
        Parameter("bump_x", 12.0, "m", "any", "chosen", "ground position where the irregularity starts", "plant"),
    ),
    coordinates=COORDINATES,
    actuated=(),
    scenarios={"static": static, "passive": passive, "vertical_bump": vertical_bump,
               "lateral_kick": lateral_kick, "lateral_kick_below": lateral_kick_below,
               "lateral_kick_above": lateral_kick_above},
    default_scenario="vertical_bump",
    demo_scenarios=("vertical_bump", "lateral_kick_above"),
    plant_extras=plant_extras,
    scene=scene,
    relations=RELATIONS,
    citation=CITATION,
    status="model, simulation, replay, modes, critical speed, cross-check (tests)",
    # where the model holds (tests sample states here): the linear wheel-rail contact and creep laws are
    # valid for displacements of millimetres to centimetres and rotations of milliradians, about the
    # default scenario's state; a 3 m lateral offset would put a wheel off its rail
    extras={"valid_states": {"p": 0.01, "pd": 0.05},
            "directions": DIRECTIONS, "critical_speed": {"speed": "V", "conicity": "lam", "range": (5.0, 150.0)}},
)


# ================================================================================================
# The paper's printed quantities, for the cross-check (kind "quantity": rotation-matrix entries,
# sweeping matrix, angular velocities, potentials, suspension energies, generalised forces).
#
# Transcribed from sections 3-7 of the paper as printed, in sympy syntax: psi1, phi1, theta1 ...
# the paper's coordinates, d<name> their rates; x12 = x_bogie, z12 = z_c - z_b, tC, tB as the
# parameters; F_Y1..F_Y4, F_Z1..F_Z4 contact forces. Reference values come from Pinocchio on this
# model (T1, S1, [psi], [phi], [theta]) or on the paper's own relative tree (``paper_tree``: the
# bolster's roll relative to the car body for eqs. 17-22, the chain of eqs. 37-40 for eqs. 41-48).
# Corrections are the typos the paper's own equations reveal; tests/test_rail_vehicle_crosscheck.py
# checks every entry (until the generic "quantity" kind of the cross-check is on main).
# ================================================================================================
_T1_PRINTED = {  # eq. 8
    "T1_11": "cos(psi1)*cos(phi1)", "T1_12": "sin(psi1)*cos(phi1)", "T1_13": "-sin(phi1)",
    "T1_21": "-sin(psi1)*cos(theta1) + cos(psi1)*sin(phi1)*sin(theta1)",
    "T1_22": "cos(psi1)*cos(theta1)",
    "T1_23": "cos(phi1)*sin(theta1)",
    "T1_31": "sin(psi1)*sin(theta1) + cos(psi1)*sin(phi1)*cos(theta1)",
    "T1_32": "-cos(psi1)*sin(theta1)",
    "T1_33": "cos(phi1)*cos(theta1) + sin(psi1)*sin(phi1)*cos(theta1)",
}
_EULER_PRINTED = {  # eqs. 4, 5, 6: [psi1], [phi1], [theta1]
    "psi": ("cos(psi1)", "sin(psi1)", "0", "-sin(psi1)", "cos(psi1)", "0", "0", "0", "1"),
    "phi": ("cos(phi1)", "0", "-sin(phi1)", "0", "1", "0", "sin(phi1)", "0", "cos(phi1)"),
    "theta": ("1", "0", "0", "0", "cos(theta1)", "sin(theta1)", "0", "-sin(theta1)", "cos(theta1)"),
}
_S1_PRINTED = ("1", "0", "-sin(phi1)", "0", "cos(theta1)", "cos(phi1)*sin(theta1)",
               "0", "-sin(theta1)", "cos(phi1)*cos(theta1)")            # eq. 16, Omega1 = (theta1', phi1', psi1')
_OMEGA2_PRINTED = {  # eq. 20 multiplied out, its vector printed (theta1' + theta2', phi1', phi1')
    "omega2_1": "(dtheta1 + dtheta2) - sin(phi1)*dphi1",
    "omega2_2": "cos(theta1 + theta2)*dphi1 + cos(phi1)*sin(theta1 + theta2)*dphi1",
    "omega2_3": "-sin(theta1 + theta2)*dphi1 + cos(phi1)*cos(theta1 + theta2)*dphi1",
}
_PSI_FOR_PHI = "the third entry of eq. 20's vector is psi1', not phi1' (eq. 17: (theta1', phi1', psi1'))."

PRINTED_QUANTITIES = (
    [{"name": k, "printed": v, "equation": "eq. 8", "reference": "T1"} for k, v in _T1_PRINTED.items()]
    + [{"name": f"{m}_{i // 3 + 1}{i % 3 + 1}", "printed": e, "equation": f"eq. {4 + j}", "reference": m}
       for j, (m, entries) in enumerate(_EULER_PRINTED.items()) for i, e in enumerate(entries)]
    + [{"name": f"S1_{i // 3 + 1}{i % 3 + 1}", "printed": e, "equation": "eq. 16", "reference": "S1"}
       for i, e in enumerate(_S1_PRINTED)]
    + [{"name": k, "printed": v, "equation": "eqs. 17-20", "reference": "omega2"} for k, v in _OMEGA2_PRINTED.items()]
    + [{"name": "V1", "printed": "m_c*g*(z1 - zST1)", "equation": "eq. 29", "reference": "V1"},
       {"name": "V1_eq28", "printed": "m_c*(g*z1 + g*zST1)", "equation": "eq. 28", "reference": "V1"},
       {"name": "V2", "printed": "m_b*g*(z1 - sin(phi1)*x12 + cos(phi1)*sin(theta1)*y2"
                                 " + cos(phi1)*cos(theta1)*(z2 - z12) - zST2)", "equation": "eq. 34",
        "reference": "V2"},
       {"name": "Qy1", "printed": "F_Y1 + F_Y2 + F_Y3 + F_Y4", "equation": "eq. 47 (front bogie's four points)",
        "reference": "Q_y1"},
       {"name": "Qy2", "printed": "(F_Y1 + F_Y2 + F_Y3 + F_Y4) + (F_Z1 + F_Z2 + F_Z3 + F_Z4)*(theta1 + theta2)",
        "equation": "eq. 48", "reference": "Q_y2"}]
)

# eq. 35 (car body - bolster 2) and eq. 36 (bolster 2 - bogie 4), as printed
E12_PRINTED = ("1/2*kz_CB*(z1 - tC*theta1 + tC*theta2 - z2 - x12*phi1)**2"
               " + 1/2*k*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2"
               " + 1/2*(2*ky_CB)*(y1 - y2 + x12*psi1)**2")
D12_PRINTED = ("1/2*cz_CB*(z1 - tC*dtheta1 + tC*dtheta2 - z2 - x12*dphi1)**2"
               " + 1/2*cz_CB*(z1 + tC*dtheta1 - tC*dtheta2 - z2 - x12*dphi1)**2"
               " + 1/2*(2*cy_CB)*(y1 - y2 + x12*psi1)**2")
E24_PRINTED = ("1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2 + 1/2*ky_BBF*(y2 - y4)**2"
               " + 1/2*kpsi_BBF*psi4**2")
D24_PRINTED = ("1/2*cz_BBF*(dz2 + tB*dtheta2 - z4 - tB*dtheta4)**2"
               " + 1/2*cz_BBF*(z2 - tB*dtheta2 - z4 + tB*dtheta4)**2 + 1/2*cy_BBF*(dy2 - dy4)**2")

CORRECTIONS = {
    "T1_22": ("cos(psi1)*cos(theta1) + sin(psi1)*sin(phi1)*sin(theta1)",
              "eq. 8 drops sin(psi1) sin(phi1) sin(theta1): [theta][phi][psi] (eq. 7) multiplied out."),
    "T1_32": ("-cos(psi1)*sin(theta1) + sin(psi1)*sin(phi1)*cos(theta1)",
              "eq. 8 moves sin(psi1) sin(phi1) cos(theta1) from T1_32 to T1_33."),
    "T1_33": ("cos(phi1)*cos(theta1)", "as T1_32; eq. 34 itself uses cos(phi1) cos(theta1)."),
    "omega2_1": ("(dtheta1 + dtheta2) - sin(phi1)*dpsi1", _PSI_FOR_PHI),
    "omega2_2": ("cos(theta1 + theta2)*dphi1 + cos(phi1)*sin(theta1 + theta2)*dpsi1", _PSI_FOR_PHI),
    "omega2_3": ("-sin(theta1 + theta2)*dphi1 + cos(phi1)*cos(theta1 + theta2)*dpsi1", _PSI_FOR_PHI),
    "V1_eq28": ("m_c*(g*z1 - g*zST1)", "eq. 28 adds d^T h_ST1 where eq. 27 subtracts it (eq. 29 subtracts)."),
    # energies: stray factor, rates for displacements, the missing side, and (assumption) roll terms
    "E12": ("1/2*kz_CB*(z1 - tC*theta1 + tC*theta2 - z2 - x12*phi1)**2"
            " + 1/2*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2"
            " + 1/2*(2*ky_CB)*(y1 - y2 + x12*psi1 - hC*theta1 + hB*theta2)**2",
            "'k k_CB^z' for k_CB^z; assumption made explicit: the side bearings are hC = z_sb - z_c "
            "below the car body's and hB = z_sb - z_b above the bolster's centre of mass, so roll moves "
            "them sideways (the paper's lateral term holds for attachments at the centres of mass)"),
    "D12": ("1/2*cz_CB*(dz1 - tC*dtheta1 + tC*dtheta2 - dz2 - x12*dphi1)**2"
            " + 1/2*cz_CB*(dz1 + tC*dtheta1 - tC*dtheta2 - dz2 - x12*dphi1)**2"
            " + 1/2*(2*cy_CB)*(dy1 - dy2 + x12*dpsi1 - hC*dtheta1 + hB*dtheta2)**2",
            "Rayleigh's function is quadratic in rates: z1, z2, y1, y2, psi1 printed for their rates"),
    "E24": ("1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2"
            " + 1/2*(2*kz_BBF)*(z2 - tB*theta2 - z4 + tB*theta4)**2"
            " + 1/2*ky_BBF*(y2 - y4 - h2*theta2 + h4*theta4)**2 + 1/2*kpsi_BBF*psi4**2"
            " + 1/2*(2*kx_BBF)*(h4*phi4)**2",
            "the second side's vertical springs are missing (the damper term has both sides); roll terms "
            "of the lateral deflection as in E12 (h2 = z_sec - z_b, h4 = z_sec - z_bf); the longitudinal "
            "springs that give k_psi = 2 kx tB^2 also resist the bogie's pitch, their attachment being h4 "
            "above its centre of mass (assumption made explicit)"),
    "D24": ("1/2*cz_BBF*(dz2 + tB*dtheta2 - dz4 - tB*dtheta4)**2"
            " + 1/2*cz_BBF*(dz2 - tB*dtheta2 - dz4 + tB*dtheta4)**2"
            " + 1/2*cy_BBF*(dy2 - dy4 - h2*dtheta2 + h4*dtheta4)**2",
            "z4 and z2 printed for their rates; roll terms as in E24"),
}


def paper_symbols(p: dict) -> dict:
    """The paper's geometric symbols in this model's parameters (model card, coordinates)."""
    return {"x12": p["x_bogie"], "z12": p["z_c"] - p["z_b"], "z24": p["z_b"] - p["z_bf"],
            "x46": p["a"], "z46": p["z_bf"] - p["r0"], "a_L": p["l0"], "r": p["r0"], "tC": p["tC"],
            "tB": p["tB"], "hC": p["z_sb"] - p["z_c"], "hB": p["z_sb"] - p["z_b"], "h2": p["z_sec"] - p["z_b"],
            "h4": p["z_sec"] - p["z_bf"], "kz_CB": p["kz_cb"], "ky_CB": p["ky_cb"], "cz_CB": p["cz_cb"],
            "cy_CB": p["cy_cb"], "kz_BBF": p["kz_s"] / 2, "ky_BBF": 2 * p["ky_s"],
            "kpsi_BBF": 2 * p["kx_s"] * p["tB"] ** 2, "kx_BBF": p["kx_s"],
            "cz_BBF": p["cz_s"], "cy_BBF": 2 * p["cy_s"], "k": 1.0}


def paper_tree(mech, bolster: str = "eq. 39") -> pin.Model:
    """Pinocchio model of the paper's own relative chain, car body -> front bolster -> front bogie ->
    its wheelsets 6, 7, with the contact frames L1, R1 (wheelset 6) and L2, R2 (wheelset 7).

    Each body's coordinates are relative to the body above, as eqs. 17-22 and 37-40 use them:
      car body: y1, z1 (track frame), then psi1, phi1, theta1;
      bolster at (x12, 0, -z12) in car-body axes: bolster="eq. 31": y2, z2 along the car body's axes,
        then theta2 (eq. 31: T1^T [x12, y2, z2 - z12]); bolster="eq. 39": theta2 first, then y2, z2
        along the bolster's own axes ([0, y2, z2 + z24][i2 j2 k2]); eq. 17: the bolster has only roll
        relative to the car body and so shares its yaw and pitch;
      bogie at (0, 0, -z24) in bolster axes (eq. 39 prints +z24), psi4, phi4, theta4, then y4, z4 in
        its own axes; wheelsets at (+-x46, 0, -z46) in bogie axes, psi6, theta6, then y6, z6 in their
        axes; contact points at (0, +-a_L, -r) in wheelset axes.
    Inertias are the model's (they do not enter the kinematic checks).
    """
    if bolster not in ("eq. 31", "eq. 39"):
        raise ZooError(f"paper_tree: bolster must be 'eq. 31' or 'eq. 39', not {bolster!r}")
    p = mech.params
    s = paper_symbols(p)
    model = pin.Model()
    I3 = np.eye(3)

    def chain(parent, placement, kinds, prefix, inertia):
        j = parent
        for k, (kind, name) in enumerate(kinds):
            jm = {"PY": pin.JointModelPY, "PZ": pin.JointModelPZ, "RX": pin.JointModelRX,
                  "RY": pin.JointModelRY, "RZ": pin.JointModelRZ}[kind]()
            j = model.addJoint(j, jm, placement if k == 0 else pin.SE3.Identity(), name)
        model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
        model.addFrame(pin.Frame(prefix, j, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
        return j

    def inertia(m, ixx, iyy, izz):
        return pin.Inertia(m, np.zeros(3), np.diag([ixx, iyy, izz]))

    jc = chain(0, pin.SE3(I3, np.array([0.0, 0.0, p["z_c"]])),
               [("PY", "y1"), ("PZ", "z1"), ("RZ", "psi1"), ("RY", "phi1"), ("RX", "theta1")], "car_body",
               inertia(p["m_c"], p["Ixx_c"], p["Iyy_c"], p["Izz_c"]))
    bolster_dofs = ([("PY", "y2"), ("PZ", "z2"), ("RX", "theta2")] if bolster == "eq. 31"
                    else [("RX", "theta2"), ("PY", "y2"), ("PZ", "z2")])
    jb = chain(jc, pin.SE3(I3, np.array([s["x12"], 0.0, -s["z12"]])), bolster_dofs, "bolster2",
               inertia(p["m_b"], p["Ixx_b"], p["Iyy_b"], p["Izz_b"]))
    jf = chain(jb, pin.SE3(I3, np.array([0.0, 0.0, -s["z24"]])),
               [("RZ", "psi4"), ("RY", "phi4"), ("RX", "theta4"), ("PY", "y4"), ("PZ", "z4")], "bogie4",
               inertia(p["m_bf"], p["Ixx_bf"], p["Iyy_bf"], p["Izz_bf"]))
    for ws, x, pts in ((6, s["x46"], ("1", "2")), (7, -s["x46"], ("3", "4"))):
        jw = chain(jf, pin.SE3(I3, np.array([x, 0.0, -s["z46"]])),
                   [("RZ", f"psi{ws}"), ("RX", f"theta{ws}"), ("PY", f"y{ws}"), ("PZ", f"z{ws}")], f"wheelset{ws}",
                   inertia(p["m_w"], p["Ixx_w"], p["Iyy_w"], p["Izz_w"]))
        for point, side in zip(pts, (1.0, -1.0)):
            model.addFrame(pin.Frame(f"contact{point}", jw, pin.SE3(I3, np.array([0.0, side * s["a_L"], -s["r"]])),
                                     pin.FrameType.OP_FRAME))
    return model


def paper_tree_state(model, values: dict):
    """(q, v) of a paper-tree model from the paper's coordinates and rates by name (missing: 0)."""
    q, v = np.zeros(model.nq), np.zeros(model.nv)
    for name, iq, iv in _tree_slots(model):
        q[iq] = values.get(name, 0.0)
        v[iv] = values.get("d" + name, 0.0)
    return q, v


_SLOTS: dict = {}   # id(model) -> (model, slots, data): the model is kept, so its id is not reused


def _tree_entry(model):
    """(model, [(joint name, idx_q, idx_v)], data) of a paper-tree model, made once per model object:
    the cross-check calls the references ~10^4 times, and each model.joints[j] access copies the
    joint (most of a reference value's time), as does createData."""
    entry = _SLOTS.get(id(model))
    if entry is None or entry[0] is not model:
        if len(_SLOTS) > 16:
            _SLOTS.clear()
        slots = [(model.names[j], model.joints[j].idx_q, model.joints[j].idx_v) for j in range(1, model.njoints)]
        entry = _SLOTS[id(model)] = (model, slots, model.createData())
    return entry


def _tree_slots(model):
    return _tree_entry(model)[1]


def _tree_data(model):
    """One pin.Data per paper-tree model, reused: every reference refreshes what it reads."""
    return _tree_entry(model)[2]


# ---- registration with the generic cross-check (kind "quantity") ---------------------------------
_KIN = {}


def _kinematics(model):
    """(data, q index of each car-body joint, frame ids) of a model, made once per model object (the
    cross-check calls the references ~10^4 times; createData of this 37-joint model costs ~1 ms)."""
    key = id(model)
    if key not in _KIN or _KIN[key][0] is not model:
        if len(_KIN) > 8:
            _KIN.clear()
        idx = {k: model.joints[model.getJointId(f"car_body_{JOINT_OF[k[:-1]]}")].idx_q
               for k in ("y1", "z1", "theta1", "phi1", "psi1")}
        frames = {n: model.getFrameId(n) for n in ("car_body_yaw_link", "car_body_pitch_link", "car_body")}
        _KIN[key] = (model, model.createData(), idx, frames)
    return _KIN[key][1:]


def _set_car_body(mech, values):
    data, idx, _ = _kinematics(mech.model)
    q = pin.neutral(mech.model)
    for k, i in idx.items():
        q[i] = values.get(k, 0.0)
    return q


def _unit_entry(x) -> float:
    """An entry of a rotation matrix or of S1 (dimensionless, |x| <= 1) to 1e-15 absolute: products
    of sines leave ~1e-16 of round-off where an entry is identically zero (e.g. [phi]_12), which the
    cross-check's per-quantity scale would otherwise read as a relative error of 1."""
    return float(np.round(x, 15))


@lru_cache(maxsize=8)
def _cached_tree(bolster, items):
    from types import SimpleNamespace
    return paper_tree(SimpleNamespace(params=dict(items)), bolster)


def _tree(mech, bolster):
    return _cached_tree(bolster, tuple(sorted(mech.params.items())))


def _rotation_entry(matrix, i, j):
    def ref(mech, values):
        model = mech.model
        data, _, frames = _kinematics(model)
        pin.framesForwardKinematics(model, data, _set_car_body(mech, values))
        R = {n: data.oMf[f].rotation for n, f in frames.items()}
        T = {"T1": R["car_body"].T, "psi": R["car_body_yaw_link"].T,
             "phi": (R["car_body_yaw_link"].T @ R["car_body_pitch_link"]).T,
             "theta": (R["car_body_pitch_link"].T @ R["car_body"]).T}[matrix]
        return _unit_entry(T[i, j])
    return ref


def _s1_entry(i, j):
    def ref(mech, values):
        model = mech.model
        data = _kinematics(model)[0]
        q = _set_car_body(mech, values)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        col = model.joints[model.getJointId(f"car_body_{('roll', 'pitch', 'yaw')[j]}")].idx_v
        J = pin.getFrameJacobian(model, data, model.getFrameId("car_body"), pin.ReferenceFrame.LOCAL)
        return _unit_entry(J[3 + i, col])
    return ref


def _omega2(i):
    def ref(mech, values):
        tree = _tree(mech, "eq. 31")
        data = _tree_data(tree)
        q, v = paper_tree_state(tree, values)
        pin.forwardKinematics(tree, data, q, v)
        pin.updateFramePlacements(tree, data)
        return float(pin.getFrameVelocity(tree, data, tree.getFrameId("bolster2"), pin.ReferenceFrame.LOCAL).angular[i])
    return ref


def _v1(mech, values):
    model = mech.model
    data = _kinematics(model)[0]
    pin.framesForwardKinematics(model, data, _set_car_body(mech, values))
    z = data.oMf[model.getFrameId("car_body")].translation[2]
    return float(mech.params["m_c"] * mech.params["g"] * (z - mech.params["z_c"] - values["zST1"]))


def _v2(mech, values):
    tree = _tree(mech, "eq. 31")
    data = _tree_data(tree)
    pin.framesForwardKinematics(tree, data, paper_tree_state(tree, values)[0])
    z = data.oMf[tree.getFrameId("bolster2")].translation[2] - mech.params["z_c"]
    return float(mech.params["m_b"] * mech.params["g"] * (z - values["zST2"]))


def _contact_q(mech, values, coordinate):
    """Q_coordinate = sum_j J_j^T F_j over the front bogie's four contact points on the paper's tree
    (eq. 39), F_j = (0, F_Yj, F_Zj). Variant ``small_angles`` (the paper's linearisation): the
    first-order Taylor polynomial in the angles, by central differences of step 1e-6 (error ~1e-12)."""
    tree = _tree(mech, "eq. 39")
    data = _tree_data(tree)
    F = {j: np.array([0.0, values[f"F_Y{j}"], values[f"F_Z{j}"]]) for j in range(1, 5)}
    col = tree.joints[tree.getJointId(coordinate)].idx_v

    def Q(vals):
        q, _ = paper_tree_state(tree, vals)
        pin.computeJointJacobians(tree, data, q)
        pin.updateFramePlacements(tree, data)
        return float(sum(pin.getFrameJacobian(tree, data, tree.getFrameId(f"contact{j}"),
                                               pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, col] @ F[j] for j in F))
    if mech.variant != "small_angles":
        return Q(values)
    angles = [n for n in tree.names[1:] if n[0] in "pt"]
    zero = {**values, **{a: 0.0 for a in angles}}
    h = 1e-6
    return Q(zero) + sum(values.get(a, 0.0) * (Q({**zero, a: h}) - Q({**zero, a: -h})) / (2 * h) for a in angles)


def _paper_text(text):
    """The paper's geometric symbols in this model's parameter names (see ``paper_symbols``)."""
    return text.replace("x12", "x_bogie").replace("z12", "(z_c - z_b)")


_REF = {}
for _d in PRINTED_QUANTITIES:
    _n, _r = _d["name"], _d["reference"]
    if _r in ("T1", "psi", "phi", "theta"):
        _ij = _n.split("_")[1]
        _REF[_n] = _rotation_entry(_r, int(_ij[0]) - 1, int(_ij[1]) - 1)
    elif _r == "S1":
        _ij = _n.split("_")[1]
        _REF[_n] = _s1_entry(int(_ij[0]) - 1, int(_ij[1]) - 1)
    elif _r == "omega2":
        _REF[_n] = _omega2(int(_n[-1]) - 1)
_REF.update({"V1": _v1, "V1_eq28": _v1, "V2": _v2,
             "Qy1": lambda mech, values: _contact_q(mech, values, "y1"),
             "Qy2": lambda mech, values: _contact_q(mech, values, "y2")})

SMALL_ANGLES = Assumption(
    name="small angles in the generalised forces", variant="small_angles",
    description="Eqs. 41-48 keep the virtual displacements of the contact points to first order in the "
                "angles: Q_y2 = sum F_Y + (theta1 + theta2) sum F_Z (cos ~ 1, sin ~ angle; the -psi1 sum F_X "
                "term of eq. 43 vanishes for Fig. 8's forces); the variant's reference is the first-order "
                "Taylor polynomial of J^T F in the angles.")

def _no_paper_equations(mech):
    """crosscheck.paper_equations: the paper prints no equations of motion (its Lagrangian method
    stops at the position vectors, energies and suspension and contact forces, eqs. 4-48), so there
    is none to integrate: a ZooError saying so."""
    raise ZooError(f"{mech.name}: the paper prints no equations of motion (only rotations, velocities, energies "
                   "and suspension and contact forces, eqs. 4-48); its printed terms are checked one by one "
                   "(crosscheck.run_check), the model's equations are Pinocchio's")


PRINTED_TERMS = PrintedTerms(
    source=f"{CITATION.short()}, sections 3-7, eqs. 4-8, 16-20, 27-34, 47-48",
    terms=tuple(Term(d["name"], "quantity", (), _paper_text(d["printed"]), d["equation"], reference=d["name"])
                for d in PRINTED_QUANTITIES),
    corrections=tuple(Correction(name, reason, expr=_paper_text(expr)) for name, (expr, reason) in CORRECTIONS.items()
                      if name in {d["name"] for d in PRINTED_QUANTITIES}),
    assumptions=(SMALL_ANGLES,),
    ranges={"zST1": (-0.3, 0.0), "zST2": (-0.3, 0.0),
            **{f"F_Y{j}": (-2e4, 2e4) for j in range(1, 5)}, **{f"F_Z{j}": (4e4, 7e4) for j in range(1, 5)}},
    references=_REF,
    equations=lambda mech: _no_paper_equations(mech),
)
SPEC.printed_terms = PRINTED_TERMS
SPEC.variants = {"consistent": {}, "small_angles": {}}


# ---- eq. 26 and eqs. 35-36 as terms of the cross-check (issue 19) --------------------------------
# The paper's suspension symbols in this model's parameter names (``paper_symbols``)
_SUSP_SYMBOLS = {"kz_CB": "kz_cb", "ky_CB": "ky_cb", "cz_CB": "cz_cb", "cy_CB": "cy_cb", "kz_BBF": "(kz_s/2)",
                 "ky_BBF": "(2*ky_s)", "kpsi_BBF": "(2*kx_s*tB**2)", "kx_BBF": "kx_s", "cz_BBF": "cz_s",
                 "cy_BBF": "(2*cy_s)", "hC": "(z_sb - z_c)", "hB": "(z_sb - z_b)", "h2": "(z_sec - z_b)",
                 "h4": "(z_sec - z_bf)"}


def _susp_text(text):
    import re
    for k, v in _SUSP_SYMBOLS.items():
        text = re.sub(rf"\b{k}\b", v, text)
    return _paper_text(text)


# (name, printed, equation, reference: (elements, component, "V" or "D" or "D/c"), correction, reason).
# Eq. 35's dampers are compared per unit damping coefficient ("D/c": the default vehicle has no
# side-bearing dampers, cz_cb = cy_cb = 0, so the Rayleigh function itself would be 0 on both sides).
_DOTS = "Rayleigh's function is quadratic in rates: the displacements printed here stand where their rates belong"
SUSPENSION_TERMS = (
    ("E12_z1", "1/2*kz_CB*(z1 - tC*theta1 + tC*theta2 - z2 - x12*phi1)**2", "eq. 35", (("cb2_R",), 2, "V"), None, ""),
    ("E12_z2", "1/2*k*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2", "eq. 35", (("cb2_L",), 2, "V"),
     "1/2*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2",
     "'k k_CB^z': a stray k (defined nowhere; the other side bearing's spring is k_CB^z)"),
    ("E12_y", "1/2*(2*ky_CB)*(y1 - y2 + x12*psi1)**2", "eq. 35", (("cb2_L", "cb2_R"), 1, "V"), None, ""),
    ("D12_z1", "1/2*(z1 - tC*dtheta1 + tC*dtheta2 - z2 - x12*dphi1)**2", "eq. 35 (per unit c_CB^z)",
     (("cb2_R",), 2, "D/c"), "1/2*(dz1 - tC*dtheta1 + tC*dtheta2 - dz2 - x12*dphi1)**2", _DOTS + " (z1, z2)"),
    ("D12_z2", "1/2*(z1 + tC*dtheta1 - tC*dtheta2 - z2 - x12*dphi1)**2", "eq. 35 (per unit c_CB^z)",
     (("cb2_L",), 2, "D/c"), "1/2*(dz1 + tC*dtheta1 - tC*dtheta2 - dz2 - x12*dphi1)**2", _DOTS + " (z1, z2)"),
    ("D12_y", "1/2*2*(y1 - y2 + x12*psi1)**2", "eq. 35 (per unit c_CB^y)", (("cb2_L", "cb2_R"), 1, "D/c"),
     "1/2*2*(dy1 - dy2 + x12*dpsi1)**2", _DOTS + " (y1, y2, psi1)"),
    ("E24_z", "1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2", "eq. 36", (("sec2_L", "sec2_R"), 2, "V"),
     "1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2 + 1/2*(2*kz_BBF)*(z2 - tB*theta2 - z4 + tB*theta4)**2",
     "the -t_B side's vertical springs are missing (the damper terms have both sides; with one side the "
     "energy has a spurious z-theta cross term)"),
    ("E24_y", "1/2*ky_BBF*(y2 - y4)**2", "eq. 36", (("sec2_L", "sec2_R"), 1, "V"), None, ""),
    ("E24_psi", "1/2*kpsi_BBF*psi4**2", "eq. 36", (("sec2_L", "sec2_R"), 0, "V"), None, ""),
    ("E24_roll", None, "eq. 36", (("sec2_L", "sec2_R"), 3, "V"), None, ""),
    ("D24_z1", "1/2*cz_BBF*(dz2 + tB*dtheta2 - z4 - tB*dtheta4)**2", "eq. 36", (("sec2_L",), 2, "D"),
     "1/2*cz_BBF*(dz2 + tB*dtheta2 - dz4 - tB*dtheta4)**2", _DOTS + " (z4)"),
    ("D24_z2", "1/2*cz_BBF*(z2 - tB*dtheta2 - z4 + tB*dtheta4)**2", "eq. 36", (("sec2_R",), 2, "D"),
     "1/2*cz_BBF*(dz2 - tB*dtheta2 - dz4 + tB*dtheta4)**2", _DOTS + " (z2, z4)"),
    ("D24_y", "1/2*cy_BBF*(dy2 - dy4)**2", "eq. 36", (("sec2_L", "sec2_R"), 1, "D"), None, ""),
)

COM_ATTACHMENTS = Assumption(
    name="suspension attached at the centres of mass", variant="com_attachments",
    description="Eqs. 35-36 write the lateral and longitudinal spring deflections as if the springs were "
                "attached at the bodies' centres of mass: the roll terms -hC theta1 + hB theta2 (eq. 35), "
                "-h2 theta2 + h4 theta4 (eq. 36) and the bogie pitch h4 phi4 of the longitudinal springs are "
                "left out (hC = z_sb - z_c, hB = z_sb - z_b, h2 = z_sec - z_b, h4 = z_sec - z_bf). The variant's "
                "reference moves each attachment point to its body's centre-of-mass height.")
NO_ANTI_ROLL_BAR = Assumption(
    name="no anti-roll bar", variant="no_anti_roll_bar",
    description="Eq. 36 has no anti-roll bar; the Manchester benchmark's (k_arb, a torsional spring on the "
                "bolster-bogie roll) is in the model. The variant's reference leaves it out.")


def _susp_element(mech, name):
    els = [e for e in suspension_elements(mech.params) if e.frame_a == f"{name}_a"]
    return els[0].bind(mech.model)


@lru_cache(maxsize=64)
def _susp_map(key, name, com):
    """(G, k, c, k_rot) of one suspension element: its deflection to first order about the unloaded
    position p = 0, Delta = G p (rows: frame_a's x, y, z, then the relative rotation vector about x),
    from Pinocchio's frame Jacobians there; com: the attachment points moved to their bodies'
    centre-of-mass heights (variant com_attachments)."""
    mech = _SUSP_MECH[key]
    model, data = mech.model, mech.model.createData()
    e = _susp_element(mech, name)
    q, _ = mech.to_model(np.zeros(mech.coordinates.size))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Jp = mech.coordinates.jacobian(model)
    rows = []
    for fid in (e._a, e._b):
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        jid = model.frames[fid].parentJoint
        s = np.zeros(3)
        if com:
            s[2] = data.oMi[jid].act(model.inertias[jid].lever)[2] - data.oMf[fid].translation[2]
        rows.append((J[:3] - pin.skew(s) @ J[3:], J[3:]))
    Ra = data.oMf[e._a].rotation
    G = np.vstack([Ra.T @ (rows[1][0] - rows[0][0]), (Ra.T @ (rows[1][1] - rows[0][1]))[:1]]) @ Jp
    return G, np.asarray(e.k, float), np.asarray(e.c, float), float(e.k_rot[0])


_SUSP_MECH = {}


def _suspension_ref(names, component, what):
    """½ k Delta_c^2 (what "V"), ½ c Delta_c'^2 ("D") or ½ Delta_c'^2 ("D/c") summed over the
    elements ``names``, component 0-2 (x, y, z of frame_a) or 3 (the rotational spring about x: the
    anti-roll bar), Delta = G p to first order (``_susp_map``)."""
    def ref(mech, values):
        key = (id(mech.model), mech.variant, tuple(sorted(mech.params.items())))
        _SUSP_MECH[key] = mech
        names_ = mech.coordinates.names
        x = np.array([values.get(("d" if what != "V" else "") + n, 0.0) for n in names_])
        total = 0.0
        for name in names:
            G, k, c, k_rot = _susp_map(key, name, mech.variant == "com_attachments")
            d = float(G[component] @ x)
            if component == 3:
                coef = 0.0 if mech.variant == "no_anti_roll_bar" else k_rot
            else:
                coef = {"V": k[component], "D": c[component], "D/c": 1.0}[what]
            total += 0.5 * coef * d * d
        return total
    return ref


def _car_body_translational_ke(mech, values):
    """½ m_c |v_C|^2 of the car body's centre of mass from Pinocchio (eq. 26's reference)."""
    model = mech.model
    data = _kinematics(model)[0]
    names = mech.coordinates.names
    q, v = mech.to_model(np.array([values.get(n, 0.0) for n in names]),
                         np.array([values.get("d" + n, 0.0) for n in names]))
    pin.forwardKinematics(model, data, q, v)
    jid = model.frames[model.getFrameId("car_body")].parentJoint
    vc = data.oMi[jid].rotation @ (data.v[jid].linear + np.cross(data.v[jid].angular, model.inertias[jid].lever))
    return float(0.5 * model.inertias[jid].mass * vc @ vc)


EQ26 = ("K1_trans", "1/2*m_c*(y1*dy1 + z1*dz1)", "eq. 26", "1/2*m_c*(dy1**2 + dz1**2)",
        "eq. 26 prints rho^T M rho' (a position times a velocity: not an energy); the kinetic energy of "
        "the translation is 1/2 rho'^T M rho' with rho' of eq. 25")

_EXTRA_TERMS = [Term(EQ26[0], "quantity", (), EQ26[1], EQ26[2], reference=EQ26[0])] + [
    Term(n, "quantity", (), None if pr is None else _susp_text(pr), eq, reference=n, group=n[:3])
    for n, pr, eq, _, _, _ in SUSPENSION_TERMS]
_EXTRA_CORR = [Correction(EQ26[0], EQ26[4], expr=EQ26[3])] + [
    Correction(n, reason, expr=_susp_text(corr)) for n, _, _, _, corr, reason in SUSPENSION_TERMS if corr]
_REF[EQ26[0]] = _car_body_translational_ke
_REF.update({n: _suspension_ref(*r) for n, _, _, r, _, _ in SUSPENSION_TERMS})
PRINTED_TERMS = replace(PRINTED_TERMS, source=PRINTED_TERMS.source.replace("eqs. 4-8, 16-20, 27-34, 47-48",
                                                                          "eqs. 4-8, 16-20, 26-36, 47-48"),
                        terms=PRINTED_TERMS.terms + tuple(_EXTRA_TERMS),
                        corrections=PRINTED_TERMS.corrections + tuple(_EXTRA_CORR),
                        assumptions=PRINTED_TERMS.assumptions + (COM_ATTACHMENTS, NO_ANTI_ROLL_BAR),
                        ranges={**PRINTED_TERMS.ranges, "k": (0.0, 2.0)}, references=_REF)
SPEC.printed_terms = PRINTED_TERMS
SPEC.variants = {"consistent": {}, "small_angles": {}, "com_attachments": {}, "no_anti_roll_bar": {}}
