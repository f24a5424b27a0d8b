"""twip_extender's scenarios: passive, lift_and_hold (PID or LQR) and balance_recovery.
"""
from __future__ import annotations

import inspect
import math

from ...errors import ZooError
from ...spec import Scenario
from .control import CONTROL_RATE, INPUT_LIMITS, FiveLoopPID, LiftAndHoldReference, PaperLQR, lqr_gain
from .model import check_payload

def passive(mech) -> Scenario:
    """No input, no friction, 0.25 s: the body released slightly tilted (theta1 = 0.05, theta2 =
    -0.03 rad), the payload thrown up the stroke at 1 m/s from mid-stroke so that it stays inside the
    stroke (the end stops, which dissipate, are not touched); energy is conserved."""
    lo, hi = mech.params["Qmin"], mech.params["Qmax"]
    Q0 = 0.5 * (lo + hi)
    return Scenario("passive", passive.__doc__, p0=[0.0, 0.0, 0.05, -0.03, Q0], pd0=[0, 0, 0, 0, 1.0],
                    t_final=0.25, inputs=None, friction=False)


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
    from ...control import FramePush
    from ...control.saturation import check_limits
    from ...inputs import ZeroOrderHold
    if controller not in ("pid", "lqr"):
        from ...errors import unknown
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


def balance_recovery(mech, controller: str = "pid", tilt: float = 0.05, Q: float = 0.1, t_final: float = 4.0,
                     limits=INPUT_LIMITS, rate: float = CONTROL_RATE, dt: float = 5e-4,
                     coulomb: str = "regularised") -> Scenario:
    """Hold upright in place with the payload at Q [m] from a link-1 tilt of `tilt` rad at rest
    (the damping study's run): controller "pid" or "lqr"; coulomb "regularised" or "exact"
    (stick-slip, adaptive integrator only; measured: 11 stick-slip events in 2 s, balance 3e-14 J)."""
    from ...control.saturation import check_limits
    from ...inputs import ZeroOrderHold
    check_payload(mech, Q, "payload height Q")
    limits = check_limits(limits, 4)
    ref = LiftAndHoldReference(mech, distance=0.0, Q_start=Q, Q_target=Q)
    if controller == "pid":
        law = FiveLoopPID(mech, ref, limits=limits, rate=rate)
    elif controller == "lqr":
        law = PaperLQR(mech, lqr_gain(mech, rate=rate, limits=limits).K, ref, limits=limits)
    else:
        from ...errors import unknown
        raise unknown("controller of balance_recovery", controller, ("pid", "lqr"))
    return Scenario("balance_recovery", balance_recovery.__doc__, p0=[0.0, 0.0, float(tilt), 0.0, Q], pd0=[0.0] * 5,
                    t_final=t_final, inputs=ZeroOrderHold(law, 1.0 / rate), dt=dt,
                    plant_options=_coulomb_option(coulomb))


def _coulomb_option(coulomb: str) -> dict:
    from ...plant import COULOMB_MODELS
    if coulomb not in COULOMB_MODELS:
        from ...errors import unknown
        raise unknown("Coulomb friction model", coulomb, COULOMB_MODELS)
    return {"coulomb": coulomb}


SCENARIOS = {"passive": passive, "lift_and_hold": lift_and_hold, "lift_and_hold_lqr": lift_and_hold_lqr,
             "balance_recovery": balance_recovery}
