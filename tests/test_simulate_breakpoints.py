"""Input switches that fall between RK4 steps: the integrator must step exactly to them.

A 2 kg block on a frictionless rail pushed by F = 2 N until t_off = 0.5004 s (dt = 1 ms): the exact
motion is piecewise polynomial, x = F t^2/(2m) then x(t_off) + v(t_off)(t - t_off). RK4 is exact on
polynomials of degree <= 4, so any mismatch beyond round-off means the switch was not honoured
(stepping over it gives an error of ~F/m * dt * 0.4 ms ~ 3e-4 m).
"""
import numpy as np
import pytest

from _generic_models import rail_block
from lagrangian_zoo.inputs import PiecewiseConstant, ZeroOrderHold
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

M, F, T_OFF = 2.0, 2.0, 0.5004


@pytest.mark.parametrize("integrator", ["rk4", "adaptive"])
def test_switch_between_steps_is_exact(integrator):
    model = rail_block()
    plant = Plant(model, friction=False)
    sched = PiecewiseConstant([(0.0, T_OFF, [F])])
    out = simulate(plant, np.zeros(1), np.zeros(1), 1.0, inputs=sched, dt=1e-3, integrator=integrator)
    t = out["t"]
    a = F / M
    exact = np.where(t <= T_OFF, 0.5 * a * t**2, 0.5 * a * T_OFF**2 + a * T_OFF * (t - T_OFF))
    np.testing.assert_allclose(out["q"][:, 0], exact, rtol=0, atol=1e-11)
    # recorded on the dt grid only: the breakpoint is a step end, not a sample
    np.testing.assert_allclose(np.diff(t), 1e-3, rtol=0, atol=1e-12)


def test_zero_order_hold_off_the_grid():
    """A 300 Hz digital controller on a 1 ms grid: u is computed at k/300 s and held. With
    u = -K x for a pure mass the exact sampled recursion is known; compare at the samples."""
    model = rail_block()
    plant = Plant(model, friction=False)
    K, T = 4.0, 1.0 / 300.0
    law = ZeroOrderHold(lambda t, q, v: np.array([-K * q[0]]), T)
    assert law.breakpoints(0.0, 0.02) == pytest.approx([k * T for k in range(1, 6)])
    out = simulate(plant, np.array([0.1]), np.zeros(1), 0.5, inputs=law, dt=1e-3)
    # exact ZOH recursion of x'' = u/M over one period
    x, v, ts, xs = 0.1, 0.0, [0.0], [0.1]
    for _ in range(int(0.5 / T)):
        u = -K * x
        x, v = x + v * T + 0.5 * u / M * T**2, v + u / M * T
        ts.append(ts[-1] + T)
        xs.append(x)
    # compare on samples shared by both grids (multiples of 10 ms = 3 periods = 10 steps)
    for k in range(0, 150, 3):
        i = int(round(ts[k] / 1e-3))
        assert out["t"][i] == pytest.approx(ts[k], abs=1e-12)
        assert out["q"][i, 0] == pytest.approx(xs[k], abs=1e-12)
