"""Scenarios (functions of ``mech``): settling, passive, a vertical bump, lateral kicks; the replay scene."""
from __future__ import annotations

import math

import numpy as np

from ...errors import ZooError
from ...spec import Scenario
from .model import COORDINATES, DAMPING, VALID_STATES, index, static_state

_N = COORDINATES.size    # paper coordinates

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
    return Scenario("static", static.__doc__, p0=np.zeros(_N), pd0=np.zeros(_N),
                    t_final=8.0, params={"V": 0.0}, dt=1e-3)  # settling only: 1 ms is stable (w dt 0.3)


def passive(mech) -> Scenario:
    """No damping, standing (V = 0, no creep): from the static equilibrium with the car body
    displaced 10 mm laterally, 5 mm down and rolled 0.01 rad; energy is conserved."""
    p0 = static_state(mech)
    p0[index("y1")] += 0.01
    p0[index("z1")] -= 0.005
    p0[index("theta1")] += 0.01
    return Scenario("passive", passive.__doc__, p0=p0, pd0=np.zeros(_N), t_final=2.0,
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
    return Scenario("vertical_bump", vertical_bump.__doc__, p0=static_state(mech), pd0=np.zeros(_N),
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
    limit = VALID_STATES["p"]
    if not (math.isfinite(float(offset)) and abs(float(offset)) <= limit):
        raise ZooError(f"offset {offset!r} m is not allowed; |offset| <= {limit:g} m (where the linear "
                       f"wheel-rail contact holds; the flange clearance is about 8 mm)")
    p0 = static_state(mech)
    p0[index("y6")] += offset
    params = {} if speed is None else {"V": speed}
    return Scenario("lateral_kick", lateral_kick.__doc__, p0=p0, pd0=np.zeros(_N), t_final=t_final,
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


SCENARIOS = {"static": static, "passive": passive, "vertical_bump": vertical_bump, "lateral_kick": lateral_kick,
             "lateral_kick_below": lateral_kick_below, "lateral_kick_above": lateral_kick_above}
