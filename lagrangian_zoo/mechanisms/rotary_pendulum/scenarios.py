"""Scenarios: the paper's torque test, the passive release, swing-up and balance (functions of ``mech``)."""
from __future__ import annotations

import math

from ...errors import ZooError
from ...inputs import PiecewiseConstant
from ...spec import Scenario
from .control import PAPER_TORQUES


def paper_torque_test(mech) -> Scenario:
    """Section 4: tau1 = 0.15 N m on arm 1 for 1 s, then tau2 = 0.13 N m on arm 2 for 1 s,
    pendulum upright at rest, damping of Table 1."""
    schedule = PiecewiseConstant([(0.0, 1.0, [0.15, 0.0]), (1.0, 2.0, [0.0, 0.13])])
    return Scenario("paper_torque_test", paper_torque_test.__doc__, p0=[0, 0, 0], pd0=[0, 0, 0],
                    t_final=2.0, inputs=schedule)


def passive(mech) -> Scenario:
    """No input, no damping, released at rest with the pendulum tilted 0.3 rad: energy is conserved."""
    return Scenario("passive", passive.__doc__, p0=[0.0, 0.4, 0.3], pd0=[0, 0, 0], t_final=5.0,
                    inputs=None, friction=False)


def swing_up_and_balance_scenario(mech, torque_limits=PAPER_TORQUES, rate: float = 500.0,
                                  t_final: float = 10.0, push_torque: float = 0.1, push_time: float = 5.0,
                                  push_duration: float = 0.02, p0=(0.0, 0.0, math.pi), pd0=(0.0, 0.0, 0.0),
                                  dt: float = 1e-3, swing_up_options=None) -> Scenario:
    """Energy swing-up from hanging at rest, LQR balance upright, a push on the pendulum mid-way.

    torque_limits: (arm 1, arm 2) [N m], each > 0; rate: control rate [Hz] (zero-order hold);
    push: a torque pulse on the pendulum joint of push_torque [N m] for push_duration [s] at
    push_time [s] (0.1 N m for 20 ms: an impulse of 2e-3 N m s, a tap of 0.2 N at the tip, worth
    0.6 rad/s of pendulum rate with the arms held); push_torque = 0: no push. swing_up_options: overrides of
    CONTROL["swing_up"] (e.g. a lower "accel_limits" to go with lower torque limits).
    """
    from ...control import JointTorquePulse, swing_up_and_balance  # control imports the mechanism registry
    from ...inputs import ZeroOrderHold
    if not (math.isfinite(rate) and rate > 0):
        raise ZooError(f"control rate {rate!r} Hz is not allowed; it must be > 0")
    controller = swing_up_and_balance(mech, input_limits=torque_limits, period=1.0 / rate,
                                      swing_up=swing_up_options)
    push = (JointTorquePulse("joint3", push_torque, push_time, push_duration),) if push_torque else ()
    return Scenario("swing_up_and_balance", swing_up_and_balance_scenario.__doc__, p0=list(p0), pd0=list(pd0),
                    t_final=t_final, inputs=ZeroOrderHold(controller, 1.0 / rate), dt=dt, elements=push)


SCENARIOS = {"paper_torque_test": paper_torque_test, "passive": passive,
             "swing_up_and_balance": swing_up_and_balance_scenario}
