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


@pytest.mark.parametrize("integrator", ["rk4", "adaptive"])
def test_timed_push_is_not_stepped_over(integrator):
    """A 0.1 N m push on the hanging pendulum for 17 ms (not a multiple of dt): both integrators
    must end steps at its edges (Plant.breakpoints). Right after it, the generalised momentum
    (M v)_3 equals the impulse 1.7e-3 N m s (gravity, Coriolis and damping act on it for only 17 ms
    from rest: < 0.5 %), and its work is booked as external work."""
    import lagrangian_zoo as lz
    from lagrangian_zoo import dynamics
    from lagrangian_zoo.control import JointTorquePulse

    mech = lz.load("rotary_pendulum")
    plant = mech.plant(elements=[JointTorquePulse("joint3", 0.1, 0.0103, 0.017)])
    q0, v0 = mech.to_model([0.0, 0.0, np.pi])
    out = simulate(plant, q0, v0, 0.04, dt=1e-3, integrator=integrator)
    i = int(np.searchsorted(out["t"], 0.0273 + 1e-9))  # first sample after the push
    Mv = dynamics.mass_matrix(mech.model, mech.data, out["q"][i]) @ out["v"][i]
    assert Mv[2] == pytest.approx(0.1 * 0.017, rel=5e-3)
    assert out["work_external"][-1] > 0 and out["work_input"][-1] == 0
    dE = out["energy"] - out["energy"][0]
    W = out["work_input"] + out["work_friction"] + out["work_external"]
    # RK4 at 1 ms: 1.6e-8 J measured on a 9e-4 J change (|E| ~ 0.1 J); DOP853 ~1e-11 J
    assert np.abs(dE - W).max() < 1e-7
