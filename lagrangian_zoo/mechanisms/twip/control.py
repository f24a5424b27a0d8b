"""twip control: the LQR balance in reduced coordinates (gains by Bryson's rule), its sampling
period and tested tilt range, and the figure-eight reference of the drive scenario."""
from __future__ import annotations

import numpy as np

from .controllability import accessibility_model
from .model import TAU_MAX, paper_state

# the balance task runs every 4 ms as in NXTway-GS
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


def balance_controller(mech, reference=None, torque_limits=None):
    """(controller, reduced linearisation, LQR design) of the sampled LQR at upright (``CONTROL``'s weights), tracking
    ``reference`` (a FigureEight) if given; torques saturated at torque_limits [N m]."""
    from ...control.reduced_linearization import reduced_balance_controller
    return reduced_balance_controller(mech, input_limits=torque_limits, period=CONTROL_PERIOD, reference=reference)



class FigureEight:
    """Reference path: the lemniscate of Gerono x = a sin(phi), y = a sin(phi) cos(phi), phi = 2 pi t / T
    (one eight per period T [s]; speed a phi' sqrt(cos^2 phi + cos^2 2 phi) > 0 everywhere, so the
    heading is defined along it). Calling it at t gives (p_ref, nu_ref, u_ref) for
    ``control.reduced_linearization.ReducedStateFeedback``: the pose and wheel angles of a robot rolling exactly
    along the path upright, its (v, omega, 0) and the feed-forward torques of that motion."""

    def __init__(self, mech, a: float = 0.5, period: float = 20.0, t_final: float | None = None, grid: float = 1e-3):
        from ...control.reduced_linearization import mechanism_basis
        from ...errors import ZooError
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
        from ...control.reduced_linearization import reduced_feedforward
        q_ref, _ = self.mech.to_model(p_ref)
        u_ref = reduced_feedforward(self.plant, self.basis, q_ref, nu_ref, nu_dot)
        return p_ref, nu_ref, u_ref

