"""Argument checks shared by ``simulate`` and ``simulate_batch``: one clear ZooError naming the bad
value and what is allowed, before any integration starts."""
from __future__ import annotations

import numpy as np

from .. import dynamics
from ..errors import StateError, ZooError

INTEGRATORS = ("rk4", "adaptive")

# Recorded samples and input segments are held in memory: beyond this a run would exhaust it (a
# sample of a small mechanism is ~200 bytes; 1e7 of them ~2 GB) or run for days.
MAX_SAMPLES = 10_000_000

_NUMBER = (int, float, np.integer, np.floating)


def positive_seconds(value, name: str) -> float:
    """value as a float number of seconds > 0, else ZooError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, _NUMBER):
        raise ZooError(f"{name} = {value!r} is not allowed; it must be a number of seconds > 0")
    value = float(value)
    if not (np.isfinite(value) and value > 0):
        raise ZooError(f"{name} = {value!r} s is not allowed; it must be > 0")
    return value


def check_integrator(integrator) -> None:
    if integrator not in INTEGRATORS:
        raise ZooError(f"unknown integrator {integrator!r}; allowed: {', '.join(INTEGRATORS)}")


def check_args(plant, t_final, dt, integrator):
    """(t_final, dt) as floats [s], checked against each other and MAX_SAMPLES."""
    check_integrator(integrator)
    t_final, dt = positive_seconds(t_final, "t_final"), positive_seconds(dt, "dt")
    if dt > t_final:
        raise ZooError(f"dt = {dt} s is larger than t_final = {t_final} s")
    if t_final / dt > MAX_SAMPLES:
        raise ZooError(f"t_final / dt = {t_final / dt:.3g} samples is more than {MAX_SAMPLES:,}; "
                       f"use a larger dt or a shorter t_final")
    return t_final, dt


def check_tolerances(rtol, atol, max_step):
    """The adaptive integrator's settings: scipy would raise its own errors (or warn and clip)."""
    for name, value, lo in (("rtol", rtol, 1e-14), ("atol", atol, 0.0)):
        if isinstance(value, bool) or not isinstance(value, _NUMBER) or not (np.isfinite(value) and lo <= value < 1):
            raise ZooError(f"{name} = {value!r} is not allowed; it must be a number in [{lo:g}, 1)")
    if isinstance(max_step, bool) or not isinstance(max_step, _NUMBER) or np.isnan(max_step) or max_step <= 0:
        raise ZooError(f"max_step = {max_step!r} is not allowed; it must be a number of seconds > 0 (inf: no limit)")


def check_constraints(plant, q0, v0, rtol=1e-9):
    """Velocity constraints hold at acceleration level only, so A v0 = 0 must hold at the start."""
    if not getattr(plant, "constraints", None):
        return
    A = plant.constraint_matrix(q0)
    residual = A @ v0
    if np.abs(residual).max() > rtol * max(1.0, np.abs(A).max() * np.abs(v0).max()):
        raise StateError(f"initial velocity violates the plant's velocity constraints: A v0 = {residual.tolist()}; "
                         f"start from plant.project_velocity(q0, v0)")


def check_rk4_stiffness(plant, q0, dt):
    """Refuse an RK4 step beyond its stability limit for the joint friction (stiff with Coulomb's
    regularised law: rate ~ mu / (v_eps M)); it would chatter at ~v_eps instead of resting."""
    if not plant.friction:
        return
    D = plant.rest_damping() if hasattr(plant, "rest_damping") else None   # friction elements included
    if D is None:
        D = -dynamics.friction_law_jacobian(np.zeros(plant.model.nv), np.asarray(plant.model.damping),
                                            np.asarray(plant.model.friction), plant.v_eps)
    if not np.any(D):
        return
    basis = None
    if getattr(plant, "constraints", None):  # the constrained motion's inertia (see friction_stiffness)
        import scipy.linalg
        basis = scipy.linalg.null_space(plant.constraint_matrix(q0))
    rate = dynamics.friction_stiffness(plant.model, plant.data, q0, plant.v_eps, basis, D=D)
    if dt * rate > dynamics.RK4_STABILITY:
        raise ZooError(f"dt = {dt:g} s is beyond RK4's stability limit {dynamics.RK4_STABILITY / rate:.3g} s for "
                       f"this joint friction (rate {rate:.3g} 1/s); use a smaller dt, the adaptive integrator, "
                       f"or a larger Coulomb width v_eps")
