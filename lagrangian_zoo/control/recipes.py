"""Controllers assembled from a mechanism's control data, ``SPEC.extras["control"]``:

    passive_joint   the joint whose energy the swing-up regulates (e.g. "joint3")
    target          the equilibrium to reach and hold (a key of SPEC.equilibria, e.g. "upright")
    input_limits    default per-actuator limits [N m or N] (each > 0)
    lqr_scales      {joint: (max deviation, max rate)} for Bryson's rule Q = diag(1/scale^2)
                    (joints not listed: 1); R = diag(1/limit^2)
    swing_up        keyword arguments of ``EnergySwingUp`` (accel_limits, gain, home_gains,
                    target_energy, shape)
    catch           {joint: (max |deviation|, max |rate|)}: where the swing-up hands over to LQR
    release_angle   |deviation| of the passive joint beyond which LQR hands back to the swing-up

Everything here is generic; the numbers and names are the mechanism's.
"""
from __future__ import annotations

import numpy as np

from ..errors import ZooError
from ..joints import joint_slot
from .linearize import equilibrium_configuration, linearize
from .lqr import lqr_controller
from .saturation import check_limits
from .swing_up import EnergySwingUp
from .switching import NearEquilibrium, Outside, Switching


def control_data(mech) -> dict:
    data = mech.spec.extras.get("control")
    if not data:
        raise ZooError(f"{mech.name} declares no control data (SPEC.extras['control'])")
    return data


def _velocity_index(model, joint, purpose):
    return joint_slot(model, joint, purpose=purpose).idx_v


def bryson_weights(model, scales: dict, input_limits):
    """Q = diag(1 / scale^2) over x = (dq, v) from {joint: (max deviation, max rate)}, R = diag(1/limit^2)."""
    nv = model.nv
    diag = np.ones(2 * nv)
    for joint, (pos, rate) in scales.items():
        if not (pos > 0 and rate > 0):
            raise ZooError(f"LQR scales of {joint} must be > 0, got {(pos, rate)}")
        i = _velocity_index(model, joint, "an LQR scale")
        diag[i], diag[nv + i] = 1.0 / pos ** 2, 1.0 / rate ** 2
    lim = np.asarray(input_limits, dtype=float)
    return np.diag(diag), np.diag(1.0 / lim ** 2)


def default_weights(mech, input_limits=None):
    """The mechanism's Bryson weights if it declares control data, else Q = I, R = I."""
    data = mech.spec.extras.get("control") or {}
    nu = len(mech.spec.actuated)
    if "lqr_scales" not in data:
        return np.eye(2 * mech.model.nv), np.eye(nu)
    limits = check_limits(input_limits if input_limits is not None else data["input_limits"], nu)
    return bryson_weights(mech.model, data["lqr_scales"], limits)


def balance_controller(mech, at=None, input_limits=None, period=None, Q=None, R=None, friction=True):
    """(StateFeedback, Linearization, LQRDesign): LQR about equilibrium ``at`` (default: the control
    target), sampled design for ``period`` s, inputs saturated at ``input_limits``."""
    data = mech.spec.extras.get("control") or {}
    at = at or data.get("target")
    if at is None:
        raise ZooError(f"{mech.name}: name the equilibrium to balance at; allowed: {sorted(mech.spec.equilibria)}")
    nu = len(mech.spec.actuated)
    limits = None
    if input_limits is not None or "input_limits" in data:
        limits = check_limits(input_limits if input_limits is not None else data["input_limits"], nu)
    plant = mech.plant(friction=friction)
    lin = linearize(plant, equilibrium_configuration(mech, at), name=at)
    if Q is None or R is None:
        Q0, R0 = default_weights(mech, limits)
        Q, R = (Q0 if Q is None else Q), (R0 if R is None else R)
    controller, design = lqr_controller(mech.model, lin, Q, R, limits, period)
    return controller, lin, design


def swing_up_and_balance(mech, input_limits=None, period=None, swing_up=None, catch=None, release_angle=None):
    """Energy swing-up of the passive joint, LQR once inside the catch region, back to the swing-up
    if the passive joint leaves +-release_angle. Run it under ``inputs.ZeroOrderHold(c, period)``.

    Returns the ``Switching`` controller; its ``first`` is the swing-up, ``second`` the LQR.
    """
    data = control_data(mech)
    nu = len(mech.spec.actuated)
    limits = check_limits(input_limits if input_limits is not None else data["input_limits"], nu)
    balance, lin, _ = balance_controller(mech, data["target"], limits, period)
    options = dict(data["swing_up"])
    options.update(swing_up or {})
    plant = mech.plant()
    pump = EnergySwingUp(plant, data["passive_joint"], lin.q_eq, limits=limits, **options)
    region = dict(data["catch"])
    region.update(catch or {})
    idx = [_velocity_index(mech.model, j, "the catch region") for j in region]
    engage = NearEquilibrium(mech.model, lin.q_eq, idx, [r[0] for r in region.values()],
                             [r[1] for r in region.values()])
    release_angle = data.get("release_angle") if release_angle is None else release_angle
    release = None
    if release_angle is not None:
        passive = _velocity_index(mech.model, data["passive_joint"], "the release angle")
        release = Outside(NearEquilibrium(mech.model, lin.q_eq, [passive], release_angle))
    return Switching(pump, balance, engage, release)
