"""Two-wheeled self-balancing robot (twip): a platform on two wheels rolling without slipping, and a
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
The URDF is the same for all three; only the input map differs.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..constraints import RollingWheel
from ..coordinates import JointCoordinateMap, PlanarBaseCoordinateMap
from ..errors import StateError
from ..paths import robots_dir
from ..spec import Citation, MechanismSpec, Parameter, Scenario

CITATION = Citation(
    title="Modeling the Two-Wheeled Self-Balancing Robot", authors=("Lew, E.",), kind="lecture slides", year=2019,
    note="slides dated 1/25/19; no venue, DOI or URL is known")

NXT = "NXTway-GS (Yamamoto 2008)"
PARAMETERS = (
    Parameter("r", 0.04, "m", "positive", f"{NXT}: R", "wheel radius"),
    Parameter("d", 0.14, "m", "positive", f"{NXT}: W (body width = track)",
              "track: distance between the wheels' mid-planes (the slides' d, full track)"),
    Parameter("w", 0.02, "m", "positive", "chosen: display and the wheels' diametral inertia", "wheel width"),
    Parameter("Mw", 0.03, "kg", "positive", f"{NXT}: m", "mass of each wheel (the slides' M_w)"),
    Parameter("Iw", lambda p: p["Mw"] * p["r"] ** 2 / 2, "kg m^2", "positive", f"{NXT}: Jw = m R^2/2",
              "wheel inertia about its axle (the slides' I_w)"),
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
            # its reference quantities as the slides do (planar decoupling: see PLANAR)
            "slides_yaw": {"variant": "slides_yaw"}, "slides_planar": {"variant": "slides_yaw"}}
VARIANT_ALLOW = {v: frozenset({"wheel_left", "wheel_right", "body"}) for v in ("slides_yaw", "slides_planar")}
MOTORS_IN_BODY = {"consistent": True, "body_motors": True, "slides": False, "slides_yaw": False,
                  "slides_planar": False}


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
    from ..supports import WheelContact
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
                         f"twip.paper_state(mech, v=..., omega=..., alpha_dot=...)")
    return p, pd


def passive(mech, p0=None, pd0=None, t_final: float = 2.0) -> Scenario:
    """No input, no friction: rolling at v = 0.3 m/s and turning at 0.5 rad/s with the body released
    at 0.1 rad from upright; it falls (the body passes through the floor: no body-floor contact is
    modelled). Energy is conserved (rolling contacts do no work). p0, pd0: paper coordinates."""
    p, pd = paper_state(mech, alpha=0.1, v=0.3, omega=0.5)
    p = list(p0) if p0 is not None else p
    pd = list(pd0) if pd0 is not None else pd
    check_rolling(mech, p, pd)
    return Scenario("passive", passive.__doc__, p0=p, pd0=pd, t_final=t_final, inputs=None, friction=False)


# ====================================== control ===============================================
# Motor torque limit, chosen: the NXT motor's stall torque Kt V / Rm at V = 8 V with NXTway-GS's
# Kt = 0.317 N m/A and Rm = 6.69 ohm (0.379 N m); the balance task runs every 4 ms as in NXTway-GS.
TAU_MAX = 0.317 * 8.0 / 6.69
CONTROL_PERIOD = 0.004
# the balance scenario recovers from every tilt up to this [rad] (scripts/twip_balance_pass_rate.py)
BALANCE_LIMIT = 0.5


def lqr_coordinates(mech) -> dict:
    """The balance controller's coordinates: the distance rolled s = r (theta_r + theta_l)/2 [m]
    (the mean wheel angle of NXTway-GS times r), the heading theta and the pitch alpha. x, y and
    theta - r (theta_r - theta_l)/d are left out: they do not feed back (and the linearisation cannot
    steer them: see ``lagrangian-zoo controllability twip``)."""
    r = mech.params["r"]
    return {"s": {"theta_r": r / 2, "theta_l": r / 2}, "theta": {"theta": 1.0}, "alpha": {"alpha": 1.0}}


CONTROL = {
    "target": "upright",
    "accessibility": lambda mech: accessibility_model(mech),
    "input_limits": (TAU_MAX, TAU_MAX),
    # Bryson's rule, chosen: pitch within 0.05 rad, 0.02 m of travel, 0.2 rad of heading; rates
    # 0.5 m/s, 1 rad/s, 1 rad/s; torques within TAU_MAX
    "reduced": {"coordinates": lqr_coordinates,
                "scales": {"s": 0.02, "theta": 0.2, "alpha": 0.05, "v": 0.5, "omega": 1.0, "alpha_dot": 1.0}},
}


def _controller(mech, reference=None, torque_limits=None):
    from ..control.reduced_linearization import reduced_balance_controller
    return reduced_balance_controller(mech, input_limits=torque_limits, period=CONTROL_PERIOD, reference=reference)


def balance(mech, alpha0: float = 0.15, t_final: float = 4.0, torque_limits=(TAU_MAX, TAU_MAX)) -> Scenario:
    """LQR balance at upright (sampled design, 4 ms zero-order hold, torques saturated at
    torque_limits [N m]) from rest tilted by alpha0 [rad]; it rolls to recover and returns to its
    start (s, theta regulated to 0)."""
    from ..inputs import ZeroOrderHold
    controller, _, _ = _controller(mech, torque_limits=torque_limits)
    p, pd = paper_state(mech, alpha=alpha0)
    return Scenario("balance", balance.__doc__, p0=p, pd0=pd, t_final=t_final,
                    inputs=ZeroOrderHold(controller, CONTROL_PERIOD), dt=CONTROL_PERIOD / 2)


class FigureEight:
    """Reference path: the lemniscate of Gerono x = a sin(phi), y = a sin(phi) cos(phi), phi = 2 pi t / T
    (one eight per period T [s]; speed a phi' sqrt(cos^2 phi + cos^2 2 phi) > 0 everywhere, so the
    heading is defined along it). Calling it at t gives (p_ref, nu_ref, u_ref) for
    ``control.reduced_linearization.ReducedStateFeedback``: the pose and wheel angles of a robot rolling exactly
    along the path upright, its (v, omega, 0) and the feed-forward torques of that motion."""

    def __init__(self, mech, a: float = 0.5, period: float = 20.0, t_final: float | None = None, grid: float = 1e-3):
        from ..control.reduced_linearization import mechanism_basis
        from ..errors import ZooError
        if not (a > 0 and period > 0):
            raise ZooError(f"figure eight: size a = {a!r} m and period = {period!r} s must be > 0")
        self.mech, self.a, self.T = mech, float(a), float(period)
        self.plant = mech.plant()
        self.basis = mechanism_basis(mech)
        t_end = (t_final if t_final is not None else period) + 1.0
        self.t = np.arange(0.0, t_end + grid, grid)
        x, y, xd, yd, xdd, ydd = self._path(self.t)
        self.speed = np.hypot(xd, yd)
        self.heading = np.unwrap(np.arctan2(yd, xd))
        self.omega = (xd * ydd - yd * xdd) / self.speed ** 2
        self.accel = (xd * xdd + yd * ydd) / self.speed
        self.omega_dot = np.gradient(self.omega, self.t)
        # distance along the path: trapezoid on the grid (error ~ grid^2 * |v''| / 12 * t ~ 1e-8 m)
        self.s = np.concatenate([[0.0], np.cumsum(0.5 * (self.speed[1:] + self.speed[:-1]) * grid)])
        self.x, self.y = x, y

    def _path(self, t):
        w = 2 * np.pi / self.T
        ph = w * t
        a = self.a
        return (a * np.sin(ph), a * np.sin(ph) * np.cos(ph), a * w * np.cos(ph), a * w * np.cos(2 * ph),
                -a * w ** 2 * np.sin(ph), -2 * a * w ** 2 * np.sin(2 * ph))

    def start(self):
        """(p0, pd0): on the path at t = 0, upright, at the reference speed and yaw rate."""
        return paper_state(self.mech, theta=self.heading[0], v=self.speed[0], omega=self.omega[0])

    def pose(self, t):
        """(x, y, theta) of the reference at t [s]."""
        return (np.interp(t, self.t, self.x), np.interp(t, self.t, self.y), np.interp(t, self.t, self.heading))

    def __call__(self, t):
        r, d = self.mech.params["r"], self.mech.params["d"]
        x, y, th = self.pose(t)
        s = np.interp(t, self.t, self.s)
        dth = th - self.heading[0]
        p_ref = np.array([x, y, th, (s + d / 2 * dth) / r, (s - d / 2 * dth) / r, 0.0])
        nu_ref = np.array([np.interp(t, self.t, self.speed), np.interp(t, self.t, self.omega), 0.0])
        nu_dot = np.array([np.interp(t, self.t, self.accel), np.interp(t, self.t, self.omega_dot), 0.0])
        from ..control.reduced_linearization import reduced_feedforward
        q_ref, _ = self.mech.to_model(p_ref)
        u_ref = reduced_feedforward(self.plant, self.basis, q_ref, nu_ref, nu_dot)
        return p_ref, nu_ref, u_ref


def drive(mech, size: float = 0.5, period: float = 20.0, t_final: float | None = None,
          torque_limits=(TAU_MAX, TAU_MAX)) -> Scenario:
    """Balance while following a figure eight (lemniscate of Gerono, half-width `size` [m], one eight
    per `period` [s]; peak speed 0.22 m/s, peak yaw rate 1.1 rad/s with the defaults): the LQR of
    ``balance`` tracks the reference's distance rolled, heading and rates, with feed-forward torques
    from the reduced dynamics. Starts on the path at the reference speed."""
    from ..inputs import ZeroOrderHold
    t_final = period if t_final is None else t_final
    ref = FigureEight(mech, size, period, t_final)
    controller, _, _ = _controller(mech, reference=ref, torque_limits=torque_limits)
    p, pd = ref.start()
    sc = Scenario("drive", drive.__doc__, p0=p, pd0=pd, t_final=t_final,
                  inputs=ZeroOrderHold(controller, CONTROL_PERIOD), dt=CONTROL_PERIOD / 2)
    sc.reference = ref
    return sc


# ================================ hand-derived model (sympy) ==================================
# An independent derivation of the reduced dynamics, used (1) by the tests, to check Pinocchio's
# null-space dynamics term by term, and (2) for fast, accurate Lie brackets (controllability).
# Bodies: platform (mass M at the axle, yaw inertia Ip), two wheels (Mw; Iw about the axle, Id =
# Mw (3 r^2 + w^2)/12 about a diameter) at +-d/2, body (m at l above the axle, inertias Jroll, IM,
# Jyaw about its COM along its roll, pitch and yaw axes). T is written in q = (x, y, theta, theta_r,
# theta_l, alpha), restricted by q' = S(q) nu, and projected: M_r = S^T M S,
# b_r = S^T (M S' nu + M' q' - dT/dq + dV/dq), f_r = S^T B u.

@lru_cache(maxsize=None)
def symbolic_reduced_model(variant: str = "consistent"):
    """(M_r, b_r, B_r, symbols) as sympy matrices over theta, alpha, v, omega, alpha_dot and the
    parameter symbols (r d M Ip Mw Iw Id m l IM Jyaw Jroll g); B_r = S^T B (3 x 2) for u = (tau_r, tau_l).
    Cached per variant (the derivation takes seconds); sympy matrices are immutable in use here."""
    import sympy as sp
    x, y, th, thr, thl, al = sp.symbols("x y theta theta_r theta_l alpha")
    qd = sp.symbols("dx dy dtheta dtheta_r dtheta_l dalpha")
    dx, dy, dth, dthr, dthl, dal = qd
    r, d, M, Ip, Mw, Iw, Id, m, l, IM, Jyaw, Jroll, g = sp.symbols("r d M Ip Mw Iw Id m l IM Jyaw Jroll g")
    q, qd = sp.Matrix([x, y, th, thr, thl, al]), sp.Matrix(qd)
    c, s = sp.cos(th), sp.sin(th)
    T = M * (dx ** 2 + dy ** 2) / 2 + Ip * dth ** 2 / 2
    for side, rate in ((1, dthl), (-1, dthr)):        # left wheel at +d/2, right at -d/2
        cx, cy = dx - side * d / 2 * c * dth, dy - side * d / 2 * s * dth
        T += Mw * (cx ** 2 + cy ** 2) / 2 + (Iw * rate ** 2 + Id * dth ** 2) / 2
    com = (x + l * sp.sin(al) * c, y + l * sp.sin(al) * s, l * sp.cos(al))
    vel = [sum(sp.diff(e, qq) * dq for qq, dq in zip(q, qd)) for e in com]
    # body angular velocity in its own axes: yaw rate theta' about world z, pitch rate about its y
    T += m * sum(vv ** 2 for vv in vel) / 2 + (Jroll * (dth * sp.sin(al)) ** 2 + IM * dal ** 2
                                               + Jyaw * (dth * sp.cos(al)) ** 2) / 2
    V = m * g * l * sp.cos(al)
    Mq = sp.hessian(T, qd)
    Mdot = sum((sp.diff(Mq, qq) * dq for qq, dq in zip(q, qd)), sp.zeros(6))
    h = Mdot * qd - sp.Matrix([sp.diff(T, qq) for qq in q]) + sp.Matrix([sp.diff(V, qq) for qq in q])
    v, w, ad = sp.symbols("v omega alpha_dot")
    S = sp.Matrix([[c, 0, 0], [s, 0, 0], [0, 1, 0], [1 / r, d / (2 * r), 0], [1 / r, -d / (2 * r), 0], [0, 0, 1]])
    nu = sp.Matrix([v, w, ad])
    on = {dx: v * c, dy: v * s, dth: w, dthr: (v + d / 2 * w) / r, dthl: (v - d / 2 * w) / r, dal: ad}
    Sdot = sum((sp.diff(S, qq) * dq for qq, dq in zip(q, qd)), sp.zeros(6, 3)).subs(on)
    Mon = Mq.subs(on)
    Mr = sp.simplify(S.T * Mon * S)
    br = sp.simplify(S.T * (Mon * Sdot * nu + h.subs(on)))
    B = sp.zeros(6, 2)
    B[3, 0] = B[4, 1] = 1
    if MOTORS_IN_BODY[variant]:
        B[5, 0] = B[5, 1] = -1
    return Mr, br, S.T * B, {"theta": th, "alpha": al, "v": v, "omega": w, "alpha_dot": ad}


def symbolic_parameters(mech) -> dict:
    """Values of the symbols of ``symbolic_reduced_model`` for a loaded mechanism."""
    p = mech.params
    return {"r": p["r"], "d": p["d"], "M": p["M"], "Ip": p["Ip"], "Mw": p["Mw"], "Iw": p["Iw"],
            "Id": p["Mw"] * (3 * p["r"] ** 2 + p["w"] ** 2) / 12, "m": p["m"], "l": p["l"], "IM": p["IM"],
            "Jyaw": p["Jyaw"], "Jroll": p["Jroll"], "g": p["g"]}


_SYMBOLIC = {}


def accessibility_model(mech) -> dict:
    """The controllability CLI's fast model: the hand-derived flow (checked against Pinocchio in
    tests/test_twip.py) in the state (x, y, theta, s, alpha, v, omega, alpha_dot), s = r (theta_r +
    theta_l)/2 the distance rolled. theta - r (theta_r - theta_l)/d is conserved by every motion (an
    integral of the rolling constraints), so it is not a state. Scales (for the central
    differences): lengths l, time 1/sqrt(g/l), inputs the torque limit."""
    import sympy as sp
    key = (mech.variant, tuple(sorted(mech.params.items())))
    if key not in _SYMBOLIC:
        Mr, br, Br, sy = symbolic_reduced_model(mech.variant)
        vals = {sp.Symbol(k): v for k, v in symbolic_parameters(mech).items()}
        Minv = Mr.subs(vals).inv()
        drift = -(Minv * br.subs(vals))
        inp = Minv * Br.subs(vals)
        args = [sy["theta"], sy["alpha"], sy["v"], sy["omega"], sy["alpha_dot"]]
        _SYMBOLIC[key] = (sp.lambdify(args, drift, "numpy"), sp.lambdify(args, inp, "numpy"))
    fdrift, finp = _SYMBOLIC[key]

    def drift(x):
        th, al, v, w, ad = x[2], x[4], x[5], x[6], x[7]
        return np.concatenate([[v * np.cos(th), v * np.sin(th), w, v, ad],
                               np.asarray(fdrift(th, al, v, w, ad), dtype=float).ravel()])

    def input_field(k):
        def gk(x):
            col = np.asarray(finp(x[2], x[4], x[5], x[6], x[7]), dtype=float)[:, k]
            return np.concatenate([np.zeros(5), col])
        return gk
    p = mech.params
    tscale = math.sqrt(p["l"] / p["g"])
    L = p["l"]
    r = p["r"]

    def to_state(pp, nu):
        return np.array([pp[0], pp[1], pp[2], r * (pp[3] + pp[4]) / 2, pp[5], *nu], dtype=float)
    return {"fields": {"f": drift, "g1": input_field(0), "g2": input_field(1)},
            "names": ("x", "y", "theta", "s", "alpha", "v", "omega", "alpha_dot"), "to_state": to_state,
            "scales": np.array([L, L, 1.0, L, 1.0, L / tscale, 1 / tscale, 1 / tscale]), "time_scale": tscale,
            "input_scales": np.array([TAU_MAX, TAU_MAX]),
            "source": "hand-derived flow (sympy), checked against Pinocchio's reduced dynamics"}


# ==============================================================================================
# Printed terms of the slides, for the cross-check (lagrangian_zoo.crosscheck, kind "quantity")
#
# Transcribed from E. Lew's slides as printed (ASCII names as in the issue), in sympy syntax over the
# paper coordinates (x, y, theta, theta_r, theta_l, alpha), their rates d<name> and accelerations
# dd<name>, the inputs tau_r, tau_l and these extra symbols (declared in ``ranges``):
#   v, dv       forward speed of the axle midpoint and its rate (the slides' v, v'; their "x" is the
#               distance rolled, whose rate is v: it is not the world x of the paper coordinates)
#   d_l, d_r    the slides' "external forces on the wheels": taken as forces along the heading on the
#               wheel axles [N] (a force at the contact point does no work on a rolling wheel)
#   y1 .. y6    the slides' first-order state (alpha, alpha', theta, omega, x, v)
# The slides' omega is theta' (dtheta here) and omega' is ddtheta. Symbols: I_M -> IM (pitch inertia),
# I_p -> Ip (yaw inertia), M_w -> Mw, I_w -> Iw (the slides' labels "about y" / "about z" of I_p and
# I_M are swapped relative to where the equations use them; the equations are followed).
# Every reference comes from Pinocchio on the model (``_reference``), through the null-space
# dynamics of the rolling constraints: M_r nu' + b_r = S^T (B u + J^T F) with nu = (v, omega, alpha').
# ==============================================================================================

from ..crosscheck import Assumption, Correction, PrintedTerms, Term  # noqa: E402

# Variants whose reference quantities are formed as the slides form them: Lagrange's equations
# applied directly to L(alpha, v, omega, alpha') with (x, theta) treated as coordinates, on the slides'
# planar split of the motion: every quantity of the sagittal motion is evaluated at omega = 0 and every
# quantity of the yaw motion at alpha = 0 (see the model card: this drops the Hamel terms).
PLANAR = frozenset({"slides_planar"})

_SL = "slides 'Approach'"
_EN = "slides 'Energy Expressions'"
_LM = "slides 'Lagrangian Method'"
_DE = "slides 'DE System Conversion for TWIP'"

_DEN = "((l**2*m + IM)*(M + 2*Mw + m + 2*Iw/r**2) - cos(y1)**2*l**2*m**2)"
_TERMS = (
    # the constraint equations A(q) q' = 0, each row's left-hand side (printed = 0)
    Term("C_lateral", "quantity", printed="dy*cos(theta) - dx*sin(theta)", equation=_SL, reference="C_lateral",
         note="no lateral velocity of the axle midpoint (body-frame y velocity)"),
    Term("C_right", "quantity", printed="dx*cos(theta) + dy*sin(theta) + d/2*dtheta - r*dtheta_r", equation=_SL,
         reference="C_right", note="forward slip velocity of the right wheel's contact point"),
    Term("C_left", "quantity", printed="dx*cos(theta) + dy*sin(theta) - d/2*dtheta - r*dtheta_l", equation=_SL,
         reference="C_left", note="forward slip velocity of the left wheel's contact point"),
    # the null-space basis S (q' = S (theta_r', theta_l')), entry by entry
    Term("S11", "quantity", printed="r/2*cos(theta)", equation=_SL, reference="S11"),
    Term("S12", "quantity", printed="r/2*cos(theta)", equation=_SL, reference="S12"),
    Term("S21", "quantity", printed="r/2*sin(theta)", equation=_SL, reference="S21"),
    Term("S22", "quantity", printed="r/2*sin(theta)", equation=_SL, reference="S22"),
    Term("S31", "quantity", printed="r/d", equation=_SL, reference="S31"),
    Term("S32", "quantity", printed="-r/d", equation=_SL, reference="S32"),
    Term("S41", "quantity", printed=None, equation=_SL, reference="S41",
         unreadable="row 4 reads '\\frac{1}{0} & 0': a fraction 1/0 where the entry should be"),
    Term("S42", "quantity", printed="0", equation=_SL, reference="S42"),
    Term("S51", "quantity", printed=None, equation=_SL, reference="S51",
         unreadable="row 5 reads '1' alone: one entry is missing"),
    Term("S52", "quantity", printed="1", equation=_SL, reference="S52"),
    # energies
    Term("K_w", "quantity", printed="Mw*v**2 + Iw*(v/r)**2 + 2*(Mw + Iw/r**2)*d**2*dtheta**2", equation=_EN,
         reference="K_w", note="both wheels"),
    Term("K_p", "quantity", printed="1/2*M*v**2 + 1/2*IM*dalpha**2 + 1/2*Ip*dtheta**2", equation=_EN,
         reference="K_p", note="platform; the slides book the pitching body's rotation 1/2 IM alpha'^2 here"),
    Term("K_l", "quantity", printed="1/2*m*(v + l*cos(alpha)*dalpha)**2 + 1/2*m*(-sin(alpha)*dalpha)**2",
         equation=_EN, reference="K_l", note="pendulum (body) translation"),
    Term("U", "quantity", printed="m*g*l*(1 - cos(alpha))", equation=_EN, reference="U",
         note="compared with V(alpha) - V(0)"),
    # generalised forces (right-hand sides of the Lagrange equations)
    Term("Q_v", "quantity", printed="tau_l/r + tau_r/r + d_l + d_r", equation=_LM, reference="Q_v"),
    Term("Q_omega", "quantity", printed="2*d*(tau_l/r - tau_r/r + d_l - d_r)", equation=_LM, reference="Q_omega"),
    Term("Q_alpha", "quantity", printed="0", equation=_LM, reference="Q_alpha"),
    # the reduced equations of motion, as residuals left-hand side - right-hand side
    Term("EOM_v", "quantity", printed="(M + 2*Mw + m + 2*Iw/r**2)*dv + m*l*ddalpha*cos(alpha)"
         " - m*l*dalpha**2*sin(alpha) - (tau_l/r + tau_r/r + d_l + d_r)", equation=_LM, reference="EOM_v"),
    Term("EOM_omega", "quantity", printed="(Ip + 2*(Mw + Iw/r**2)*d**2)*ddtheta - 2*d*(tau_l/r - tau_r/r + d_l - d_r)",
         equation=_LM, reference="EOM_omega"),
    Term("EOM_alpha", "quantity", printed="m*l*dv*cos(alpha) + (m*l**2 + IM)*ddalpha - m*g*l*sin(alpha)",
         equation=_LM, reference="EOM_alpha"),
    # first-order form
    Term("y1dot", "quantity", printed="y2", equation=_DE, reference="y1dot"),
    Term("y2dot", "quantity", printed="(cos(y1)*IM*(-m*l*y2**2*sin(y1) - tau_l/r - tau_l/r - d_l - d_r)"
         " + m*g*l*sin(y1)*(M + 2*Mw + m + 2*Iw/r))/" + _DEN, equation=_DE, reference="y2dot",
         note="printed I_m: taken as IM"),
    Term("y3dot", "quantity", printed="y4", equation=_DE, reference="y3dot"),
    Term("y4dot", "quantity", printed="2*d*(tau_l/r - tau_r/r + d_l - d_r)/(Ip + 2*(Mw + Iw/r**2)*d**2)",
         equation=_DE, reference="y4dot"),
    Term("y6", "quantity", printed="dv", equation=_DE, reference="y6",
         note="the slides' state vector y = (alpha, alpha', theta, omega, x, v'): its sixth entry"),
    Term("y5dot", "quantity", printed="y6", equation=_DE, reference="y5dot",
         note="the slides define y6 = v' but use it as v (y5' = y6 = x' = v): read as v"),
    Term("y6dot", "quantity", printed="((l**2*m + IM)*(-m*l*y2**2*sin(y1) - tau_l/r - tau_l/r - d_l - d_r)"
         " + m**2*g*l**2*sin(y1)*cos(y1))/" + _DEN, equation=_DE, reference="y6dot"),
)

_FULL_TRACK = ("The slides' own constraint rows put the wheels at +-d/2 from the axle midpoint "
               "(C_right, C_left agree with d the full track)")
_CORRECTIONS = (
    Correction("S41", "Rolling of the right wheel: theta_r' is the first reduced velocity itself.", expr="1"),
    Correction("S51", "theta_l' does not depend on theta_r'.", expr="0"),
    Correction("K_w", _FULL_TRACK + "; each wheel moves at v +- d/2 omega and spins at (v +- d/2 omega)/r, so the "
               "yaw terms sum to (Mw + Iw/r^2) d^2/4 omega^2 (2 (...) d^2 is 8 times that; with d the half "
               "track it would still be 2 times too big).",
               replace=(("2*(Mw + Iw/r**2)*d**2*dtheta**2", "(Mw + Iw/r**2)*d**2/4*dtheta**2"),)),
    Correction("K_l", "The vertical velocity of the pendulum mass is -l sin(alpha) alpha' (a length is missing: "
               "as printed the term is not an energy).", replace=(("(-sin(alpha)*dalpha)", "(-l*sin(alpha)*dalpha)"),)),
    Correction("U", "Sign: alpha = 0 is upright (K_l's l cos(alpha) alpha' puts the mass at height l cos(alpha)), so "
               "U = m g l cos(alpha) + const; EOM_alpha's -m g l sin(alpha) needs it.",
               expr="m*g*l*(cos(alpha) - 1)"),
    Correction("Q_omega", _FULL_TRACK + "; the power of the wheel torques is tau_r (v + d/2 omega)/r + tau_l "
               "(v - d/2 omega)/r, so Q_omega = d/2 (tau_r - tau_l)/r (sign: the slides' S3* = r/d "
               "(theta_r' - theta_l') turns left for a faster right wheel; factor 1/4).",
               expr="d/2*(tau_r/r - tau_l/r + d_r - d_l)"),
    Correction("EOM_omega", "As Q_omega and K_w: d/dt dK/domega = (Ip + (Mw + Iw/r^2) d^2/2) omega'.",
               expr="(Ip + (Mw + Iw/r**2)*d**2/2)*ddtheta - d/2*(tau_r/r - tau_l/r + d_r - d_l)"),
    Correction("y2dot", "Solving EOM_v, EOM_alpha for alpha'': the coupling is m l (printed I_m), the torques "
               "tau_r/r + tau_l/r (printed tau_l twice) and the wheel term 2 Iw/r^2 (printed 2 Iw/r).",
               replace=(("cos(y1)*IM*", "cos(y1)*m*l*"), ("- tau_l/r - tau_l/r", "- tau_r/r - tau_l/r"),
                        ("2*Iw/r))/", "2*Iw/r**2))/"))),
    Correction("y4dot", "As EOM_omega.", expr="d/2*(tau_r/r - tau_l/r + d_r - d_l)/(Ip + (Mw + Iw/r**2)*d**2/2)"),
    Correction("y6", "The sixth state is the speed v, not its rate: the slides' own first-order equations use it "
               "so (y5' = y6 = x' = v, and y6' is v').", expr="v"),
    Correction("y6dot", "Solving EOM_v, EOM_alpha for v': the numerator's sign is reversed and tau_l is printed "
               "twice.", expr="((l**2*m + IM)*(m*l*y2**2*sin(y1) + tau_r/r + tau_l/r + d_l + d_r)"
                              " - m**2*g*l**2*sin(y1)*cos(y1))/" + _DEN),
)

YAW_INERTIA = Assumption(
    name="the yaw inertia of the body and the diametral inertia of the wheels",
    variant="slides_yaw",
    neglected="Mw*(3*r**2 + w**2)/12*dtheta**2 + 1/2*(Jyaw*cos(alpha)**2 + Jroll*sin(alpha)**2)*dtheta**2",
    description="The slides' energies give the robot's yaw inertia as Ip plus the wheels' translation and "
                "spin (K_w, K_p); the body's own rotational inertia about the vertical (Jyaw cos^2 alpha + "
                "Jroll sin^2 alpha) and each wheel's inertia about its diameter Mw (3 r^2 + w^2)/12 are "
                "absent. Variant slides_yaw: those inertias are zero.")
MOTORS_ON_PLATFORM = Assumption(
    name=("the motors react on the non-pitching platform (Q_alpha = 0: the root joint must supply the moment "
          "tau_r + tau_l about the axle)"),
    variant="slides",
    description="The slides' generalised forces put no input on the pitch (Q_alpha = 0): each motor torque acts "
                "between its wheel and the platform, which the planar root keeps level. The reaction "
                "-(tau_r + tau_l) on the platform then has to be supplied from outside: the root joint applies "
                "the moment tau_r + tau_l about the axle (0.2 N m at tau_r = tau_l = 0.1 N m; "
                "lagrangian_zoo.supports), which no wheel bearing or floor contact can (a sky-hook). The "
                "default model puts the motors' stators in the pitching body (NXTway-GS): Q_alpha = "
                "-(tau_r + tau_l). Variant slides.")
PLANAR_SPLIT = Assumption(
    name="the planar split: Lagrange's equations in the quasi-velocities v, omega",
    variant="slides_planar",
    description="The slides write K(alpha, v, omega, alpha') without any product of the yaw with the pitch "
                "(K_l has no m l^2 sin^2(alpha) omega^2/2: the pendulum mass is l sin(alpha) ahead of the "
                "yaw axis) and apply Lagrange's equations as if x and theta were coordinates with rates v, "
                "omega. That is valid only when the momentum conjugate to the constrained lateral velocity, "
                "m l sin(alpha) omega, vanishes (omega = 0 or alpha = 0). It drops the Hamel terms "
                "-m l sin(alpha) omega^2 (EOM_v) and +m l sin(alpha) v omega (EOM_omega), and with them the "
                "centrifugal pitch term -m l^2 sin(alpha) cos(alpha) omega^2 (EOM_alpha) and the "
                "alpha-dependence of the yaw inertia. Variant slides_planar: the slides_yaw model, with every "
                "reference formed on that split (sagittal quantities at omega = 0, yaw quantities at alpha = 0).")


def _reference(name):
    """fn(mech, values) for the term ``name``: Pinocchio on ``mech`` (see the block comment)."""
    def fn(mech, values):
        return float(_reference_value(mech, name, values))
    return fn


def _state(mech, values, alpha=None, nu=None):
    """(plant, basis, q, nu) at the sampled pose; nu = (v, omega, alpha') from the symbols."""
    al = values["alpha"] if alpha is None else alpha
    p = [values["x"], values["y"], values["theta"], values["theta_r"], values["theta_l"], al]
    q, _ = mech.to_model(p)
    if nu is None:
        nu = np.array([values["v"], values["dtheta"], values["dalpha"]])
    plant, basis = _plant_of(mech)
    return plant, basis, q, np.asarray(nu, dtype=float)


_PLANTS: dict = {}


def _memo_last(fn):
    """fn(mech, values) remembered for the last (mech, values) only: the cross-check evaluates every
    reference at one state before the next, and the three rows of one vector (Q_*, EOM_*, y*dot,
    K_*, C_*, the S columns) come from one computation. The result is shared: callers only read it."""
    last = {}

    def wrapper(mech, values):
        key = tuple(values.items())
        if last.get("mech") is not mech or last.get("variant") != mech.variant or last.get("key") != key:
            last.clear()
            last.update(mech=mech, variant=mech.variant, key=key, value=fn(mech, values))
        return last["value"]
    wrapper.__doc__, wrapper.__name__ = fn.__doc__, fn.__name__
    return wrapper


def _plant_of(mech):
    """(plant without friction, reduced basis) of a mechanism, built once per loaded mechanism (the
    reference functions are called at every state of the cross-check)."""
    key = id(mech)
    if key not in _PLANTS or _PLANTS[key][0] is not mech:
        if len(_PLANTS) > 32:
            _PLANTS.clear()
        _PLANTS[key] = (mech, mech.plant(friction=False), mech.reduced_basis())
    return _PLANTS[key][1:]


def _wheel_forces(mech, plant, basis, q, d_r, d_l):
    """S^T J^T F of forces d_r, d_l along the heading on the right and left wheel axles."""
    import pinocchio as pin
    model, data = plant.model, plant.data
    pin.computeJointJacobians(model, data, q)
    out = np.zeros(plant.nv)
    heading = data.oMi[model.getJointId("root_joint")].rotation[:, 0]
    for joint, f in (("wheel_right_joint", d_r), ("wheel_left_joint", d_l)):
        J = pin.getJointJacobian(model, data, model.getJointId(joint), pin.LOCAL_WORLD_ALIGNED)[:3]
        out += J.T @ (f * heading)
    return basis.matrix(plant, q).T @ out


def _generalised_forces(mech, values, q=None):
    from ..nullspace import reduced_terms
    plant, basis, q0, nu = _state(mech, values)
    q = q0 if q is None else q
    u = np.array([values["tau_r"], values["tau_l"]])
    r = reduced_terms(plant, basis, q, nu, u)
    return r["f_r"] + _wheel_forces(mech, plant, basis, q, values["d_r"], values["d_l"])


_forces_at = _memo_last(lambda mech, values: _generalised_forces(mech, values))


@_memo_last
def _residual(mech, values):
    """M_r nu' + b_r - (f_r + forces): the three reduced equations' residuals (v, omega, alpha rows)."""
    from ..nullspace import reduced_terms
    nudot = np.array([values["dv"], values["ddtheta"], values["ddalpha"]])

    def rows(alpha=None, nu=None):
        plant, basis, q, n = _state(mech, values, alpha, nu)
        u = np.array([values["tau_r"], values["tau_l"]])
        r = reduced_terms(plant, basis, q, n, u)
        return r["M_r"] @ nudot + r["b_r"] - r["f_r"] - _wheel_forces(mech, plant, basis, q, values["d_r"],
                                                                     values["d_l"])
    if mech.variant not in PLANAR:
        return rows()
    sag = rows(nu=[values["v"], 0.0, values["dalpha"]])
    yaw = rows(alpha=0.0)
    return np.array([sag[0], yaw[1], sag[2]])


@_memo_last
def _first_order(mech, values):
    """(v', omega', alpha'') at the slides' state y (y1 alpha, y2 alpha', y3 theta, y4 omega, y6 v)."""
    from ..nullspace import reduced_terms
    vals = dict(values, alpha=values["y1"], theta=values["y3"], v=values["y6"], dtheta=values["y4"],
                dalpha=values["y2"])
    u = np.array([values["tau_r"], values["tau_l"]])

    def solve(alpha=None, nu=None):
        plant, basis, q, n = _state(mech, vals, alpha, nu)
        r = reduced_terms(plant, basis, q, n, u)
        rhs = r["f_r"] + _wheel_forces(mech, plant, basis, q, values["d_r"], values["d_l"]) - r["b_r"]
        return np.linalg.solve(r["M_r"], rhs)
    if mech.variant not in PLANAR:
        return solve()
    sag = solve(nu=[vals["v"], 0.0, vals["dalpha"]])
    yaw = solve(alpha=0.0)
    return np.array([sag[0], yaw[1], sag[2]])


def _body_energies(mech, values, alpha, nu):
    """(platform, wheels, body rotation about its COM, body COM translation) kinetic energies [J]."""
    import pinocchio as pin
    plant, basis, q, n = _state(mech, values, alpha, nu)
    model, data = plant.model, plant.data
    v = basis.matrix(plant, q) @ n
    pin.forwardKinematics(model, data, q, v)
    ke = {}
    for joint in ("root_joint", "wheel_right_joint", "wheel_left_joint", "pitch"):
        i = model.getJointId(joint)
        ke[joint] = 0.5 * float(model.inertias[i].vtiv(data.v[i]))
    i = model.getJointId("pitch")
    I = model.inertias[i]
    w = data.v[i].angular
    rot = 0.5 * float(w @ I.inertia @ w)
    return ke["root_joint"], ke["wheel_right_joint"] + ke["wheel_left_joint"], rot, ke["pitch"] - rot


@_memo_last
def _energies(mech, values):
    if mech.variant not in PLANAR:
        return np.array(_body_energies(mech, values, None, None))
    sag = np.array(_body_energies(mech, values, None, [values["v"], 0.0, values["dalpha"]]))
    yaw = np.array(_body_energies(mech, values, 0.0, [0.0, values["dtheta"], 0.0]))
    return sag + yaw


def _S_entry(mech, values, i, j):
    """Paper rate i for theta_r' = 1, theta_l' = 0 (j = 1) or the reverse (j = 2), from the null space
    of the contact Jacobians: nu = (r (wr + wl)/2, r (wr - wl)/d, 0)."""
    value = _S_columns(mech, values)[j][{1: 0, 2: 1, 3: 2, 4: 3, 5: 4}[i]]
    return 0.0 if abs(value) < 1e-14 else value   # entries that vanish exactly come out as ~1e-16


@_memo_last
def _S_columns(mech, values):
    """j -> paper rates for the wheel rates of column j of S (see _S_entry), at one state."""
    r, d = mech.params["r"], mech.params["d"]
    plant, basis, q, _ = _state(mech, values)
    S = basis.matrix(plant, q)
    out = {}
    for j, (wr, wl) in ((1, (1.0, 0.0)), (2, (0.0, 1.0))):
        nu = np.array([r * (wr + wl) / 2, r * (wr - wl) / d, 0.0])
        out[j] = mech.from_model(q, S @ nu)[1]
    return out


@_memo_last
def _contact_rows(mech, values):
    """(lateral velocity of the axle midpoint, forward contact-point velocity of the right and left
    wheels) for the sampled paper rates (any rates, rolling or not)."""
    import pinocchio as pin
    p = [values[k] for k in ("x", "y", "theta", "theta_r", "theta_l", "alpha")]
    pd = [values["d" + k] for k in ("x", "y", "theta", "theta_r", "theta_l", "alpha")]
    q, v = mech.to_model(p, pd)
    plant, _ = _plant_of(mech)
    model, data = plant.model, plant.data
    pin.forwardKinematics(model, data, q, v)
    lateral = float(data.v[model.getJointId("root_joint")].linear[1])
    heading = np.array([np.cos(p[2]), np.sin(p[2]), 0.0])
    right, left = (float(heading @ c.contact_velocity(model, data, q, v)) for c in plant.constraints)
    return lateral, right, left


def _forward_speed(mech, values):
    """The axle midpoint's forward speed [m/s] from Pinocchio at the sampled state (the planar
    root's body-frame x velocity for nu = (v, omega, alpha'))."""
    import pinocchio as pin
    plant, basis, q, nu = _state(mech, values)
    model, data = plant.model, plant.data
    pin.forwardKinematics(model, data, q, basis.matrix(plant, q) @ nu)
    return float(data.v[model.getJointId("root_joint")].linear[0])


def _reference_value(mech, name, values):
    if name.startswith("C_"):
        lat, right, left = _contact_rows(mech, values)
        return {"C_lateral": lat, "C_right": right, "C_left": left}[name]
    if name.startswith("S") and len(name) == 3:
        return _S_entry(mech, values, int(name[1]), int(name[2]))
    if name in ("K_w", "K_p", "K_l"):
        plat, wheels, rot, trans = _energies(mech, values)
        return {"K_w": wheels, "K_p": plat + rot, "K_l": trans}[name]
    if name == "U":
        import pinocchio as pin
        plant, _, q, _ = _state(mech, values)
        q0, _ = _state(mech, values, alpha=0.0)[2], None
        return (pin.computePotentialEnergy(plant.model, plant.data, q)
                - pin.computePotentialEnergy(plant.model, plant.data, q0))
    if name.startswith("Q_"):
        return _forces_at(mech, values)[{"Q_v": 0, "Q_omega": 1, "Q_alpha": 2}[name]]
    if name.startswith("EOM_"):
        return _residual(mech, values)[{"EOM_v": 0, "EOM_omega": 1, "EOM_alpha": 2}[name]]
    if name == "y6":
        return _forward_speed(mech, values)
    if name in ("y1dot", "y3dot", "y5dot"):
        return values[{"y1dot": "y2", "y3dot": "y4", "y5dot": "y6"}[name]]
    if name in ("y2dot", "y4dot", "y6dot"):
        return _first_order(mech, values)[{"y6dot": 0, "y4dot": 1, "y2dot": 2}[name]]
    raise KeyError(name)


def paper_equations(mech):
    """The slides' own equations of motion (crosscheck.paper_equations): their first-order system
    y2dot, y4dot, y6dot, corrected, with no external forces (d_l = d_r = 0), as p'' = f(p, p', u) in
    the paper coordinates (x, y, theta, theta_r, theta_l, alpha): v = x' cos(theta) + y' sin(theta),
    omega = theta', and the accelerations of x, y and the wheels follow from rolling. It is the
    slides' planar split (the sagittal equations hold at omega = 0, the yaw one at alpha = 0) with
    the motors of `slides` (Q_alpha = 0)."""
    import sympy as sp

    from ..symbolic import parse
    names = [p.name for p in PARAMETERS] + ["y1", "y2", "y3", "y4", "y5", "y6", "tau_r", "tau_l", "d_l", "d_r"]
    ns = {n: sp.Symbol(n, real=True) for n in names}
    fixes = {c.term: c for c in _CORRECTIONS}
    exprs = []
    for name in ("y2dot", "y4dot", "y6dot"):
        term = next(t for t in _TERMS if t.name == name)
        text = fixes[name].apply(term.printed) if name in fixes else term.printed
        exprs.append(parse(text, ns, name).subs({ns["d_l"]: 0, ns["d_r"]: 0}))
    args = [ns["y1"], ns["y2"], ns["y4"], ns["y6"], ns["tau_r"], ns["tau_l"]] + [ns[p.name] for p in PARAMETERS]
    f = sp.lambdify(args, exprs, "numpy")
    values = [mech.params[p.name] for p in PARAMETERS]
    r, d = mech.params["r"], mech.params["d"]

    def acceleration(p, pd, u):
        th, al = p[2], p[5]
        c, s_ = math.cos(th), math.sin(th)
        v, w, ad = pd[0] * c + pd[1] * s_, pd[2], pd[5]
        add, wd, vd = (float(x) for x in f(al, ad, w, v, u[0], u[1], *values))
        return np.array([vd * c - v * w * s_, vd * s_ + v * w * c, wd, (vd + d / 2 * wd) / r, (vd - d / 2 * wd) / r,
                         add])
    return acceleration


PRINTED_TERMS = PrintedTerms(
    source="E. Lew, 'Modeling the Two-Wheeled Self-Balancing Robot' (slides, 2019): 'Approach' (constraints, S), "
           "'Energy Expressions', 'Lagrangian Method', 'DE System Conversion for TWIP'",
    terms=_TERMS,
    inputs=("tau_r", "tau_l"),
    corrections=_CORRECTIONS,
    assumptions=(MOTORS_ON_PLATFORM, YAW_INERTIA, PLANAR_SPLIT),
    references={t.reference: _reference(t.reference) for t in _TERMS},
    equations=paper_equations,
    ranges={"alpha": (-1.0, 1.0), "v": (-1.0, 1.0), "dv": (-3.0, 3.0), "d_l": (-1.0, 1.0), "d_r": (-1.0, 1.0),
            "tau_r": (-0.4, 0.4), "tau_l": (-0.4, 0.4), "y1": (-1.0, 1.0), "y2": (-3.0, 3.0),
            "y3": (-3.0, 3.0), "y4": (-3.0, 3.0), "y5": (-1.0, 1.0), "y6": (-1.0, 1.0)},
)
# ================================ end of the printed terms ====================================


SPEC = MechanismSpec(
    name="twip",
    title="Two-wheeled self-balancing robot (planar base, two rolling wheels, pitching body; nonholonomic)",
    paper='E. Lew, "Modeling the Two-Wheeled Self-Balancing Robot", lecture slides, 2019',
    citation=CITATION,
    xacro=robots_dir() / "twip" / "twip.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=ACTUATED,
    scenarios={"passive": passive, "balance": balance, "drive": drive},
    default_scenario="balance",
    demo_scenarios=("balance",),
    extras={"control": CONTROL},
    variants=VARIANTS,
    variant_allow=VARIANT_ALLOW,
    root_joint="planar",
    plant_extras=plant_extras,
    equilibria={"upright": [0.0] * 6},
    relations=((lambda p: p["w"] < p["d"], "the wheels (width w) must not overlap: w < d"),),
    input_map=input_map,
    supports=supports,
    reduced_velocities=REDUCED_VELOCITIES,
    printed_terms=PRINTED_TERMS,
    replay_traces=("base_footprint",),
)
