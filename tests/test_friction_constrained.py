"""RK4's friction-stiffness bound for a constrained plant uses the constrained motion's inertia
(dynamics.friction_stiffness(..., basis=S), simulate's check), on the skate of tests/models.

Hand: at yaw 0 the skate's M over (x, y, yaw) is [[1, 0, 0], [0, 1, a], [0, a, I + a^2]] (1 kg,
a = 0.15 m, I = 0.01 kg m^2). Damping d on x only; unconstrained the x motion alone has rate d / 1.
Constrained by x' = y' (S = [(1, 1, 0), (0, 0, 1)]): S^T D S = diag(d, 0), S^T M S = [[2, a],
[a, I + a^2]], so the rate is d (I + a^2) / (2 (I + a^2) - a^2) = 0.765 d.
"""
import numpy as np
import pytest

import _generic_models as G
from lagrangian_zoo import dynamics
from lagrangian_zoo.constraints import LinearVelocityConstraint
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

A, I, D = 0.15, 0.01, 1000.0


def _skate():
    model = G.skate()
    model.damping[:] = [D, 0.0, 0.0]
    return model


def test_constrained_rate_by_hand():
    model = _skate()
    data = model.createData()
    q = np.zeros(3)
    assert dynamics.friction_stiffness(model, data, q) == pytest.approx(D, rel=1e-12)
    S = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    rate = D * (I + A**2) / (2 * (I + A**2) - A**2)
    assert dynamics.friction_stiffness(model, data, q, basis=S) == pytest.approx(rate, rel=1e-12)


def test_rk4_check_uses_the_constrained_rate():
    """A step allowed for the constrained rate (0.765 d) but not for the unconstrained one (d) runs
    for the constrained plant and is refused for the free one."""
    dt = dynamics.RK4_STABILITY / (0.9 * D)   # between the two bounds
    constrained = Plant(_skate(), constraints=[LinearVelocityConstraint([[1.0, -1.0, 0.0]])])
    # check_balance=False: at 0.9 of the stability limit RK4 is stable but chatters at ~v_eps across
    # the stiff tanh law (see test_friction), which the energy-balance check would call a divergence;
    # this test is about which rate the stability guard uses
    out = simulate(constrained, np.zeros(3), np.array([0.5, 0.5, 0.0]), 20 * dt, dt=dt, check_balance=False)
    assert np.all(np.isfinite(out["v"])) and abs(out["v"][-1, 0]) < 0.5
    with pytest.raises(ZooError, match="beyond RK4's stability limit"):
        simulate(Plant(_skate()), np.zeros(3), np.array([0.5, 0.0, 0.0]), 20 * dt, dt=dt)
