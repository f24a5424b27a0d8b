"""twip_extender's controllers: the lift_and_hold references, the LQR in paper coordinates and the
paper's five PID loops (section V) with their gains.
"""
from __future__ import annotations

import numpy as np

from .linearization import holding_input, linearize_paper
from .model import NAMES, check_payload

# Actuator limits (the paper gives none; chosen, stated in the model card): wheel motors 5 N m each
# (a geared hub motor of a small wheelchair-type vehicle), link-2 motor 5 N m, linear actuator 50 N
# (4.6 times the weight of the moving mass M2u + M).
INPUT_LIMITS = (5.0, 5.0, 5.0, 50.0)
CONTROL_RATE = 200.0   # Hz, zero-order hold


class LiftAndHoldReference:
    """The lift_and_hold references in paper coordinates: drive ``distance`` [m] forward (both wheels
    by distance / RW, minimum jerk over [t_drive, t_drive + T_drive]), then raise the payload from
    Q_start to Q_target [m] (minimum jerk over [t_lift, t_lift + T_lift]); links upright throughout.
    ``__call__(t)`` -> (p_ref (5,), pd_ref (5,))."""

    def __init__(self, mech, distance=1.0, Q_start=0.02, Q_target=0.18, t_drive=0.0, T_drive=4.0, t_lift=4.0,
                 T_lift=1.5):
        for name, Q in (("commanded payload height Q_target", Q_target), ("payload start Q_start", Q_start)):
            check_payload(mech, Q, name)
        from ...control.references import min_jerk   # here: importing the registry stays free of scipy
        self.min_jerk = min_jerk
        self.rw = mech.params["RW"]
        self.distance, self.Q_start, self.Q_target = float(distance), float(Q_start), float(Q_target)
        self.t_drive, self.T_drive, self.t_lift, self.T_lift = t_drive, T_drive, t_lift, T_lift

    def __call__(self, t):
        d, dd = self.min_jerk(t, self.t_drive, self.t_drive + self.T_drive, 0.0, self.distance / self.rw)
        Q, dQ = self.min_jerk(t, self.t_lift, self.t_lift + self.T_lift, self.Q_start, self.Q_target)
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
CONTROL_EXTRAS = {"target": "upright", "input_limits": INPUT_LIMITS,
                  "reduced": {"coordinates": None, "scales": dict(zip(
                      NAMES + ("ddeltaL", "ddeltaR", "dtheta1", "dtheta21", "dQ"), LQR_SCALES))}}


def lqr_gain(mech, rate=CONTROL_RATE, scales=LQR_SCALES, limits=INPUT_LIMITS, lin=None):
    """The sampled-data LQR (``control.lqr``, period 1/rate [s]) of ``linearize_paper`` with Bryson
    weights: state scales ``scales`` (x = (p - p_eq, p')), inputs at ``limits``."""
    from ...control import lqr
    lin = lin or linearize_paper(mech)
    Qw = np.diag(1.0 / np.asarray(scales, dtype=float) ** 2)
    Rw = np.diag(1.0 / np.asarray(limits, dtype=float) ** 2)
    return lqr(lin, Qw, Rw, period=1.0 / rate)


class FiveLoopPID:
    """The paper's control strategy (section V): five PID loops, a ``control.pid_cascade.PIDCascade``
    (back-calculation anti-windup, outputs clipped at the actuators' limits); wiring ``five_loops``:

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
        self.mech, self.ref = mech, reference
        self.ff = (mech.params["M2u"] + mech.params["M"]) * mech.params["g"]
        self.cascade = five_loops(gains, limits=limits, feed_forward=self.ff)
        self.state = PaperState(mech)

    def reset(self):
        self.cascade.reset()
        self.state.reset()

    def deviation(self, t, q, v):
        """(d, d') = (p - p_ref, p' - p'_ref) in paper coordinates (the links' references are upright)."""
        p, pd = self.state(t, q, v)
        pr, pdr = self.ref(t)
        return p - pr, pd - pdr

    def __call__(self, t, q, v):
        return self.cascade.step(t, *self.deviation(t, q, v))


def five_loops(gains=None, limits=INPUT_LIMITS, feed_forward: float = 0.0):
    """The five loops' ``PIDCascade`` over d = p - p_ref (paper coordinates): inner loops on
    (deltaL, deltaR, theta1, theta2, Q), the link-1 loop reversed (s = -1) with its setpoint shifted
    by the outer PD loop on the wheels' mean position error (kc, kcv); u = (T_L, T_R, T_m, F_a) with
    the link-1 loop's output on both wheels and ``feed_forward`` [N] on F_a. limits: (T_L, T_R, T_m
    [N m], F_a [N]) or None (for the linear design)."""
    from ...control import PID
    from ...control.pid_cascade import PIDCascade
    g = dict(PID_GAINS if gains is None else gains)
    loop_limits = None if limits is None else [limits[0], limits[1], limits[0], limits[2], limits[3]]
    pid = PID(kp=[g["kpw"], g["kpw"], g["kp1"], g["kp2"], g["kpQ"]],
              ki=[g["kiw"], g["kiw"], g["ki1"], g["ki2"], g["kiQ"]],
              kd=[g["kdw"], g["kdw"], g["kd1"], g["kd2"], g["kdQ"]], limits=loop_limits)
    column = np.array([[0.0], [0.0], [1.0], [0.0], [0.0]])   # the outer loop shifts link 1's setpoint
    output_map = [[1, 0, 1, 0, 0], [0, 1, 1, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1]]
    return PIDCascade(pid, outputs=np.eye(5), signs=[1, 1, -1, 1, 1], outer=[[0.5, 0.5, 0, 0, 0]],
                      outer_kp=g["kc"] * column, outer_kd=g["kcv"] * column, output_map=output_map,
                      offset=[0.0, 0.0, 0.0, feed_forward], limits=limits)


def pid_feedback_matrix(g) -> np.ndarray:
    """The PD part of ``FiveLoopPID`` as u = -F x (x = (p, p'), paper coordinates, at rest
    references): for the linear design and the damping study."""
    return five_loops(g, limits=None).feedback_matrix()


def pid_closed_loop(lin, gains=None) -> np.ndarray:
    """Closed-loop matrix of the linearised plant ``lin`` (``linearize_paper``) under the five loops:
    the PD part u = -F x plus the integrators of the loops with ki > 0 (with ``PID_GAINS``: the
    payload loop's, F_a += kiQ z, z' = Q_ref - Q)."""
    return five_loops(gains, limits=None).closed_loop(lin.A, lin.B)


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
