"""twip_extender's linearisation in paper coordinates about upright (for the LQR, the PID tuning and
the damping study).
"""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ...errors import ZooError
from .model import plant_extras, wheel_bearings

def control_model(mech, friction: str = "viscous"):
    """A Plant for control design: the mechanism's constraints and end stops, joint friction
    viscous only ("viscous": the Coulomb part is set-valued at rest and has no linearisation),
    all ("all") or none ("none")."""
    from ...plant import Plant
    model = pin.Model(mech.model)
    if friction in ("viscous", "none"):
        model.friction[:] = 0.0
    if friction == "none":
        model.damping[:] = 0.0
    extras = plant_extras(mech)
    elements = [e for e in extras["elements"] if not getattr(e, "is_friction", False)]
    if friction != "none":   # the bearings' friction as the joints': viscous only unless "all"
        import dataclasses
        elements += [e if friction == "all" else dataclasses.replace(e, mu=0.0) for e in wheel_bearings(mech)]
    return Plant(model, B=mech.input_matrix(), elements=elements, constraints=extras["constraints"])


def holding_input(mech, Q: float, theta2: float = 0.0) -> np.ndarray:
    """u_eq = (0, 0, 0, (M2u + M) g cos theta2): at upright only the actuator holds a load."""
    p = mech.params
    return np.array([0.0, 0.0, 0.0, (p["M2u"] + p["M"]) * p["g"] * math.cos(theta2)])


def paper_acceleration(mech, plant, p, pd, u) -> np.ndarray:
    """p'' from the plant (KKT with the rolling constraint): a = J p'' exactly (J constant)."""
    q, v = mech.to_model(p, pd)
    a = plant.acceleration(q, v, u)
    J = mech.coordinates.jacobian(mech.model)
    return np.linalg.lstsq(J, a, rcond=None)[0]


def linearize_paper(mech, Q: float = 0.1, plant=None, h: float = 1e-6):
    """(A, B) of x' = A x + B (u - u_eq) in paper coordinates x = (p - p_eq, p') about upright at
    rest with the payload at Q, by central differences of ``paper_acceleration`` (step h)."""
    from ...control import Linearization
    plant = plant or control_model(mech)
    p0 = np.array([0.0, 0.0, 0.0, 0.0, Q])
    u0 = holding_input(mech, Q)
    a0 = paper_acceleration(mech, plant, p0, np.zeros(5), u0)
    if np.abs(a0).max() > 1e-8:
        raise ZooError(f"upright with Q = {Q} m and u = {u0.tolist()} is not an equilibrium (p'' = {a0.tolist()})")
    A = np.zeros((10, 10))
    B = np.zeros((10, 4))
    A[:5, 5:] = np.eye(5)
    for k in range(5):
        e = np.zeros(5)
        e[k] = h
        A[5:, k] = (paper_acceleration(mech, plant, p0 + e, np.zeros(5), u0)
                    - paper_acceleration(mech, plant, p0 - e, np.zeros(5), u0)) / (2 * h)
        A[5:, 5 + k] = (paper_acceleration(mech, plant, p0, e, u0)
                        - paper_acceleration(mech, plant, p0, -e, u0)) / (2 * h)
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        B[5:, k] = (paper_acceleration(mech, plant, p0, np.zeros(5), u0 + e)
                    - paper_acceleration(mech, plant, p0, np.zeros(5), u0 - e)) / (2 * h)
    q_eq, _ = mech.to_model(p0)
    return Linearization(A=A, B=B, q_eq=q_eq, u_eq=u0, name="upright")
