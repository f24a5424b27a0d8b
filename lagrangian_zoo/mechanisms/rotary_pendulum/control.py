"""Control: the actuators' limits and the gains of the generic swing-up and LQR recipes.

The controllers themselves are generic (``lagrangian_zoo.control``: ``swing_up_and_balance``, LQR);
this mechanism supplies what they need, ``CONTROL`` (``SPEC.extras["control"]``), and the
equilibria (``model.EQUILIBRIA``).
"""
from __future__ import annotations

import math

# The paper applies 0.15 N m (arm 1) and 0.13 N m (arm 2) in its section 4 test and gives no motor
# ratings; those torques are taken as the actuators' limits.
PAPER_TORQUES = (0.15, 0.13)

# What lagrangian_zoo.control.recipes needs; all "chosen" values were tuned in simulation with the
# default parameters (swing-up in ~2.4 s from hanging, see the model card) and are options.
CONTROL = {
    "passive_joint": "joint3",
    "target": "upright",
    "input_limits": PAPER_TORQUES,
    # Bryson's rule, chosen: arm 2 (relative angle) kept within ~0.1 rad because the pivot's lever
    # arm, hence the control authority, falls as arm 2 folds; arm 1 is free to wander (3 rad)
    "lqr_scales": {"joint1": (3.0, 3.0), "joint2": (0.1, 3.0), "joint3": (0.1, 3.0)},
    # Åström and Furuta's law at the arms' acceleration level (see control/swing_up.py), chosen:
    # 40 rad/s^2 on arm 1 is a pivot acceleration of ~0.9 g at (L1 + L2); the gain saturates the
    # command until |E0 - E| < 40/3000 J; E0 = 0.01 J (5 % of 2 m3 g l3) above upright makes up for
    # the damping b3; home PD: arm 1 wn = 2 rad/s, arm 2 wn = 10 rad/s, both critically damped
    "swing_up": {"accel_limits": 40.0, "gain": 3000.0, "home_gains": ((4.0, 100.0), (4.0, 20.0)),
                 "target_energy": 0.01},
    # hand over to LQR within 0.3 rad of upright at < 3 rad/s, arm 2 within 0.5 rad, arms < 10 rad/s
    "catch": {"joint1": (math.inf, 10.0), "joint2": (0.5, 10.0), "joint3": (0.3, 3.0)},
    "release_angle": 0.6,
}
