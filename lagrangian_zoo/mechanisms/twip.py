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
  slides       the torques act between each wheel and the platform, which does not pitch: the
               pitch equation has no input (the slides' EOM_alpha = 0)
  body_motors  the motors sit in the pitching body (the real NXTway-GS): each torque reacts on the
               body, B column = e_wheel - e_pitch (power tau (theta_w' - alpha'))
  consistent   = body_motors (the physically complete model; the default of every tool)
The URDF is the same for all three; only the input map differs.
"""
from __future__ import annotations

import math

import numpy as np

from ..constraints import RollingWheel
from ..coordinates import JointCoordinateMap, PlanarBaseCoordinateMap
from ..errors import StateError
from ..paths import robots_dir
from ..spec import MechanismSpec, Parameter, Scenario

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
    Parameter("Jyaw", 0.00106, "kg m^2", "positive", f"{NXT}: J_phi = M (W^2 + D^2)/12",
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
VARIANTS = {"consistent": {}, "body_motors": {}, "slides": {}}
MOTORS_IN_BODY = {"consistent": True, "body_motors": True, "slides": False}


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
    from ..control.reduced import reduced_balance_controller
    return reduced_balance_controller(mech, input_limits=torque_limits, period=CONTROL_PERIOD, reference=reference)


def balance(mech, alpha0: float = 0.15, t_final: float = 4.0, torque_limits=(TAU_MAX, TAU_MAX)) -> Scenario:
    """LQR balance at upright (sampled design, 4 ms zero-order hold, torques saturated at
    torque_limits [N m]) from rest tilted by alpha0 [rad]; it rolls to recover and returns to its
    start (s, theta regulated to 0)."""
    from ..inputs import ZeroOrderHold
    controller, _, _ = _controller(mech, torque_limits=torque_limits)
    p, pd = paper_state(mech, alpha=alpha0)
    return Scenario("balance", balance.__doc__, p0=p, pd0=pd, t_final=t_final,
                    inputs=ZeroOrderHold(controller, CONTROL_PERIOD), dt=0.002)


class FigureEight:
    """Reference path: the lemniscate of Gerono x = a sin(phi), y = a sin(phi) cos(phi), phi = 2 pi t / T
    (one eight per period T [s]; speed a phi' sqrt(cos^2 phi + cos^2 2 phi) > 0 everywhere, so the
    heading is defined along it). Calling it at t gives (p_ref, nu_ref, u_ref) for
    ``control.reduced.ReducedStateFeedback``: the pose and wheel angles of a robot rolling exactly
    along the path upright, its (v, omega, 0) and the feed-forward torques of that motion."""

    def __init__(self, mech, a: float = 0.5, period: float = 20.0, t_final: float | None = None, grid: float = 1e-3):
        from ..control.reduced import mechanism_basis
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
        from ..control.reduced import reduced_feedforward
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
                  inputs=ZeroOrderHold(controller, CONTROL_PERIOD), dt=0.002)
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

def symbolic_reduced_model(variant: str = "consistent"):
    """(M_r, b_r, B_r, symbols) as sympy matrices over theta, alpha, v, omega, alpha_dot and the
    parameter symbols (r d M Ip Mw Iw Id m l IM Jyaw Jroll g); B_r = S^T B (3 x 2) for u = (tau_r, tau_l)."""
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


SPEC = MechanismSpec(
    name="twip",
    title="Two-wheeled self-balancing robot (planar base, two rolling wheels, pitching body; 4 DOF, nonholonomic)",
    paper='E. Lew, "Modeling the Two-Wheeled Self-Balancing Robot", lecture slides, 2019',
    xacro=robots_dir() / "twip" / "twip.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=ACTUATED,
    scenarios={"passive": passive, "balance": balance, "drive": drive},
    default_scenario="balance",
    demo_scenarios=("balance", "drive"),
    extras={"control": CONTROL},
    variants=VARIANTS,
    root_joint="planar",
    plant_extras=plant_extras,
    equilibria={"upright": [0.0] * 6},
    relations=((lambda p: p["w"] < p["d"], "the wheels (width w) must not overlap: w < d"),),
    input_map=input_map,
    reduced_velocities=REDUCED_VELOCITIES,
)
