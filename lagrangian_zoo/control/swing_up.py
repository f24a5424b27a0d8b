"""Energy-based swing-up of a passive pendulum coordinate (Åström and Furuta).

K. J. Åström and K. Furuta, "Swinging up a pendulum by energy control", Automatica 36(2):287-295,
2000. For a pendulum J th'' - m g l sin th = -m l u cos th driven by its pivot's acceleration u, the
energy E = J th'^2 / 2 + m g l (cos th - 1) (zero upright at rest) obeys E' = -m l u th' cos th, and
the law u = sat_ng(k (E - E0) sign(th' cos th)) drives E to E0, the pivot acceleration saturated
at n g (their section 4).

Generic form used here: the input is, as in the paper, an acceleration, that of the actuated
coordinates (alpha = B^T a), turned into inputs u by collocated partial feedback linearisation
(``pfl.CollocatedPFL``). The mechanism names the passive joint p whose energy is regulated, the
target equilibrium, the acceleration limits and gains; everything else comes from the model:
  E(q, v) = 1/2 M_pp(q) v_p^2 + V(q) - V(q_target)    (the pendulum's energy, other joints frozen),
  dE/dt   = M_pp v_p c(q, v) alpha + (terms without alpha),  c = d a_p / d alpha,  w = v_p c,
  alpha   = sat_amax( k (E0 - E) sign(w) ) - kp (B^T dq) - kd (B^T v),   u = sat(PFL(q, v, alpha)),
so each actuated coordinate accelerates in the direction that raises (or lowers) E, at most at
amax; for the cart-pendulum c is proportional to cos th and this is Åström and Furuta's law. The
PD "home" term (kp, kd >= 0, per actuated coordinate) keeps the actuated joints near the target
configuration while pumping (the paper's cart has a finite track for the same reason).
V must depend on the passive coordinate only (true when the actuated bodies move in a level plane,
as the rotary pendulum's arms, or turn about a horizontal axle, as a TWIP's wheels).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..errors import ZooError, unknown
from ..joints import joint_slot
from .pfl import CollocatedPFL
from .saturation import check_limits, saturate

SHAPES = ("sign", "linear")


class PassiveEnergy:
    """E(q, v) of one passive 1-dof joint: 1/2 M_pp v_p^2 + V(q) - V(q_target) [J]."""

    def __init__(self, model, joint: str, q_target):
        index = joint_slot(model, joint, purpose="the swing-up").idx_v
        self.model, self.data, self.index = model, model.createData(), index
        self.q_target = np.asarray(q_target, dtype=float).copy()
        self.V_target = float(pin.computePotentialEnergy(model, self.data, self.q_target))

    def __call__(self, q, v) -> float:
        M = pin.crba(self.model, self.data, q)
        Mpp = M[self.index, self.index]
        V = float(pin.computePotentialEnergy(self.model, self.data, q))
        return 0.5 * Mpp * v[self.index] ** 2 + V - self.V_target


class EnergySwingUp:
    """alpha = sat(k (E0 - E) sign(w)) - kp B^T dq - kd B^T v, u = sat(PFL(alpha)); see the module
    docstring.

    plant: a ``Plant``; joint: the passive joint; q_target: the target equilibrium configuration.
    accel_limits amax [rad/s^2 or m/s^2, per actuated coordinate, > 0]; gain k [amax units per J,
    per actuated coordinate, >= 0, 0: that actuator does not pump]; limits: input limits (> 0);
    target_energy E0 [J] (0: the target's energy); home_gains (kp [1/s^2], kd [1/s]) or None;
    shape "sign" (the paper's) or "linear" (alpha = k (E0 - E) w).
    Memoryless: runs continuously or under ``inputs.ZeroOrderHold``.
    """

    def __init__(self, plant, joint: str, q_target, accel_limits, gain, limits, target_energy: float = 0.0,
                 home_gains=None, shape: str = "sign"):
        if shape not in SHAPES:
            raise unknown("swing-up shape", shape, SHAPES)
        self.plant, self.model, self.B = plant, plant.model, plant.B
        nu = plant.nu
        self.pfl = CollocatedPFL(plant)
        self.energy = PassiveEnergy(plant.model, joint, q_target)
        self.q_target = self.energy.q_target
        self.gain = _per_input(gain, nu, "swing-up gain", allow_zero=True)
        if not np.any(self.gain > 0):
            raise ZooError("swing-up gain must be > 0 for at least one actuator")
        self.accel_limits = _per_input(accel_limits, nu, "swing-up acceleration limit")
        self.limits = check_limits(limits, nu)
        self.E0, self.shape = float(target_energy), shape
        self.home = None
        if home_gains is not None:
            if len(home_gains) != 2:
                raise ZooError(f"home_gains must be (kp, kd), got {home_gains!r}")
            self.home = tuple(_per_input(g, nu, "swing-up home gain", allow_zero=True) for g in home_gains)

    def acceleration_command(self, q, v) -> np.ndarray:
        """alpha (nu,): the commanded accelerations of the actuated coordinates."""
        dE = self.E0 - self.energy(q, v)
        w = v[self.energy.index] * self.pfl.sensitivity(q, v)[self.energy.index]
        # sign(0) := +1: at rest at the bottom w = 0, and the paper's law would never start
        pump = self.gain * dE * (np.where(w >= 0, 1.0, -1.0) if self.shape == "sign" else w)
        alpha = np.clip(pump, -self.accel_limits, self.accel_limits)
        if self.home is not None:
            dq = pin.difference(self.model, self.q_target, q)
            alpha = alpha - self.home[0] * (self.B.T @ dq) - self.home[1] * (self.B.T @ v)
        return alpha

    def __call__(self, t, q, v) -> np.ndarray:
        _, u = self.pfl.solve(q, v, self.acceleration_command(q, v), t)
        return saturate(u, self.limits)

    def reset(self):
        pass


def _per_input(x, n, name, allow_zero=False):
    try:
        g = np.broadcast_to(np.asarray(x, dtype=float), (n,)).copy()
    except ValueError:
        raise ZooError(f"{name} {x!r}: expected one number or {n}") from None
    low_ok = (g >= 0) if allow_zero else (g > 0)
    if not np.all(np.isfinite(g)) or not np.all(low_ok):
        raise ZooError(f"{name} {x!r} not allowed; each must be finite and {'>= 0' if allow_zero else '> 0'}")
    return g
