"""End stops (forces.EndStop): a stiff unilateral spring-damper at a prismatic joint's limits.

The 2 kg frictionless block on its rail (limits [-0.5, 0.5] m) is pushed by F = 20 N from rest at
x = 0: it reaches the upper stop at v_hit = sqrt(2 F 0.5 / m) = sqrt(10) m/s with E_hit = 10 J.
Undamped, energy gives the deepest penetration d_max = (F + sqrt(F^2 + 2 k E_hit)) / k (14.3 mm for
k = 1e5 N/m); damping only lowers it. At rest against the stop it sits at d = F / k (0.2 mm).
Energy: E(t) - E(0) = W_input + W_external (damper), with the stop spring's k d^2 / 2 in E.
"""
import math

import numpy as np
import pytest

import _generic_models as G
from lagrangian_zoo.errors import ModelError
from lagrangian_zoo.forces import EndStop
from lagrangian_zoo.inputs import PiecewiseConstant
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

M, F, K = 2.0, 20.0, 1e5


def _block():
    model = G.rail_block()
    model.damping[:] = 0.0
    model.friction[:] = 0.0
    return model


@pytest.mark.parametrize("zeta,integrator", [(0.0, "adaptive"), (0.7, "adaptive"), (0.7, "rk4")])
def test_payload_driven_past_its_limit_stops_there(zeta, integrator):
    c = 2 * zeta * math.sqrt(K * M)
    stop = EndStop("rail", k=K, c=c)
    plant = Plant(_block(), elements=[stop])
    T = 1.5
    out = simulate(plant, np.zeros(1), np.zeros(1), T, inputs=PiecewiseConstant([(0.0, T, [F])]),
                   dt=2e-4 if integrator == "rk4" else 1e-3, integrator=integrator)
    x = out["q"][:, 0]
    e_hit = F * 0.5
    d_max = (F + math.sqrt(F**2 + 2 * K * e_hit)) / K
    pen = x.max() - 0.5
    if zeta == 0:  # undamped: the bound is reached (energy conservation); the 1 ms samples may miss
        # the peak by up to half a step: relative (1/2) (w dt / 2)^2 = 6e-3 for w = sqrt(k / m)
        w_dt = math.sqrt(K / M) * 1e-3
        assert d_max * (1 - 0.5 * (w_dt / 2) ** 2) < pen <= d_max * (1 + 1e-9)
    else:
        assert 0 < pen < d_max  # measured 9.5 mm < 14.3 mm
        # damped, it comes to rest against the stop at the static penetration F / k
        assert x[-1] - 0.5 == pytest.approx(F / K, rel=1e-3)
        assert abs(out["v"][-1, 0]) < 1e-3
        assert out["work_external"][-1] < 0  # the damper dissipated energy
    # never beyond the stated bound: 15 mm
    assert x.max() < 0.5 + 0.015
    # energy balance with the spring's storage in E and the damper's loss in work_external
    err = np.abs(out["energy"] - out["energy"][0] - out["work_input"] - out["work_external"]).max()
    tol = 1e-8 if integrator == "adaptive" else 1e-4  # RK4 at 0.2 ms across the stiff contact
    assert err < tol * out["work_input"][-1]
    # the energy E includes the stop spring: at the end E = kinetic + k d^2 / 2
    d = max(x[-1] - 0.5, 0.0)
    assert out["energy"][-1] - out["energy"][0] == pytest.approx(
        0.5 * M * out["v"][-1, 0] ** 2 + 0.5 * K * d**2, abs=1e-9)


def test_end_stop_forces_and_bad_input():
    model = _block()
    stop = EndStop("rail", k=100.0, c=10.0).bind(model)
    data = model.createData()
    f, fc = stop.generalized_forces(model, data, np.array([0.6]), np.array([1.0]), 0.0)
    assert f[0] == pytest.approx(-(100 * 0.1 + 10 * 1.0)) and fc[0] == pytest.approx(-10.0)
    f, _ = stop.generalized_forces(model, data, np.array([0.6]), np.array([-5.0]), 0.0)
    assert f[0] == 0.0  # separating fast: the damper would pull, the stop does not
    f, fc = stop.generalized_forces(model, data, np.array([-0.52]), np.array([0.0]), 0.0)
    assert f[0] == pytest.approx(2.0) and fc[0] == pytest.approx(2.0)
    # the lower stop's damper, by hand: moving into it at 1 m/s, f = k d - c x' = 2 + 10 N (spring part
    # 2 N); separating at 5 m/s the damper would pull (2 - 50 < 0): nothing
    f, fc = stop.generalized_forces(model, data, np.array([-0.52]), np.array([-1.0]), 0.0)
    assert f[0] == pytest.approx(12.0) and fc[0] == pytest.approx(2.0)
    assert stop.generalized_forces(model, data, np.array([-0.52]), np.array([5.0]), 0.0)[0][0] == 0.0
    assert stop.generalized_forces(model, data, np.array([0.1]), np.array([3.0]), 0.0)[0][0] == 0.0
    assert stop.potential_energy(model, data, np.array([0.6])) == pytest.approx(0.5)
    with pytest.raises(ModelError, match="k = -1"):
        EndStop("rail", k=-1.0).bind(model)
    with pytest.raises(ModelError, match="lower = 0.3 must be below upper = 0.2"):
        EndStop("rail", k=1.0, lower=0.3, upper=0.2).bind(model)
