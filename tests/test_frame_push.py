"""control.FramePush: a timed force at a frame, against the hand solution on the 2 kg block on its
rail (tests/models/rail_block.urdf, frictionless): F along the rail for [t0, t0 + T) gives
v = F T / m after it, x = F T (t_end - t0 - T/2) / m; its work F x_push is external work.
A force across the rail does nothing (the joint's Jacobian has no such row)."""
import numpy as np
import pytest

import _generic_models as G
from lagrangian_zoo.control import FramePush
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

M = 2.0


def _plant(force):
    model = G.rail_block()
    model.damping[:] = 0.0
    model.friction[:] = 0.0
    return Plant(model, elements=[FramePush("block", force, start=0.2, duration=0.3)])


@pytest.mark.parametrize("integrator", ["rk4", "adaptive"])
def test_push_along_the_rail(integrator):
    F = 4.0
    out = simulate(_plant([F, 0.0, 0.0]), np.zeros(1), np.zeros(1), 1.0, dt=1e-3, integrator=integrator)
    t, x, v = out["t"], out["q"][:, 0], out["v"][:, 0]
    v_hand = F / M * np.clip(t - 0.2, 0.0, 0.3)
    # the impulse F T is exact: after the push v = F T / m (to the adaptive integrator's rtol 1e-10)
    np.testing.assert_allclose(v[t >= 0.5], F * 0.3 / M, rtol=0, atol=1e-9)
    # during it, the step that ends at a switching time evaluates its last stage with the force
    # already switched (both integrators take t <= t_end inclusive): at most F/m of one stage's share
    # of a 1 ms step early or late, a few F dt / m
    assert np.abs(v - v_hand).max() <= F / M * 1e-3
    assert x[-1] == pytest.approx(F * 0.3 / M * (1.0 - 0.2 - 0.15), abs=F / M * 1e-3 * 1.0)
    # its work is external, and the balance closes with it
    # (RK4: the switching stage also enters the work integral, 2e-7 J here; adaptive: its rtol)
    tol = 1e-6 if integrator == "rk4" else 1e-9
    assert out["energy"][-1] - out["energy"][0] == pytest.approx(out["work_external"][-1], abs=tol)
    assert out["work_external"][-1] == pytest.approx(0.5 * M * (F * 0.3 / M) ** 2, abs=tol)


def test_push_across_the_rail_does_nothing_and_bad_input():
    out = simulate(_plant([0.0, 5.0, 3.0]), np.zeros(1), np.zeros(1), 1.0, dt=1e-3)
    assert np.all(out["v"] == 0.0)
    with pytest.raises(ZooError, match="force must be 3 finite numbers"):
        FramePush("block", [1.0, 2.0], 0.0, 1.0)
    with pytest.raises(ZooError, match="duration > 0"):
        FramePush("block", [1.0, 0.0, 0.0], 0.0, 0.0)
