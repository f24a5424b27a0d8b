"""twip scenarios: passive rolling, LQR balance, figure-eight drive (functions of ``mech``)."""
from __future__ import annotations

from ...spec import Scenario
from .control import CONTROL_PERIOD, FigureEight, balance_controller
from .model import TAU_MAX, check_rolling, paper_state


def passive(mech, p0=None, pd0=None, t_final: float = 2.0) -> Scenario:
    """No input, no friction: rolling at v = 0.3 m/s and turning at 0.5 rad/s with the body released
    at 0.1 rad from upright; it falls (the body passes through the floor: no body-floor contact is
    modelled). Energy is conserved (rolling contacts do no work). p0, pd0: paper coordinates."""
    p, pd = paper_state(mech, alpha=0.1, v=0.3, omega=0.5)
    p = list(p0) if p0 is not None else p
    pd = list(pd0) if pd0 is not None else pd
    check_rolling(mech, p, pd)
    return Scenario("passive", passive.__doc__, p0=p, pd0=pd, t_final=t_final, inputs=None, friction=False)



def balance(mech, alpha0: float = 0.15, t_final: float = 4.0, torque_limits=(TAU_MAX, TAU_MAX)) -> Scenario:
    """LQR balance at upright (sampled design, 4 ms zero-order hold, torques saturated at
    torque_limits [N m]) from rest tilted by alpha0 [rad]; it rolls to recover and returns to its
    start (s, theta regulated to 0)."""
    from ...inputs import ZeroOrderHold
    controller, _, _ = balance_controller(mech, torque_limits=torque_limits)
    p, pd = paper_state(mech, alpha=alpha0)
    return Scenario("balance", balance.__doc__, p0=p, pd0=pd, t_final=t_final,
                    inputs=ZeroOrderHold(controller, CONTROL_PERIOD), dt=CONTROL_PERIOD / 2)



def drive(mech, size: float = 0.5, period: float = 20.0, t_final: float | None = None,
          torque_limits=(TAU_MAX, TAU_MAX)) -> Scenario:
    """Balance while following a figure eight (lemniscate of Gerono, half-width `size` [m], one eight
    per `period` [s]; peak speed 0.22 m/s, peak yaw rate 1.1 rad/s with the defaults): the LQR of
    ``balance`` tracks the reference's distance rolled, heading and rates, with feed-forward torques
    from the reduced dynamics. Starts on the path at the reference speed."""
    from ...inputs import ZeroOrderHold
    t_final = period if t_final is None else t_final
    ref = FigureEight(mech, size, period, t_final)
    controller, _, _ = balance_controller(mech, reference=ref, torque_limits=torque_limits)
    p, pd = ref.start()
    sc = Scenario("drive", drive.__doc__, p0=p, pd0=pd, t_final=t_final,
                  inputs=ZeroOrderHold(controller, CONTROL_PERIOD), dt=CONTROL_PERIOD / 2)
    sc.reference = ref
    return sc

