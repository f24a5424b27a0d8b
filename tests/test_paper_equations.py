"""Trajectory-level cross-check: the paper's own (typo-corrected) equations of motion, derived by
sympy without Pinocchio and integrated by a plain RK4 written here, reproduce the simulator's run of
the URDF variant that makes the paper's assumptions. Two independent routes to the same motion."""
import numpy as np

import lagrangian_zoo as lz
from lagrangian_zoo.crosscheck import paper_equations


def rk4_paper(f, p, pd, schedule, dt, n):
    x = np.concatenate([p, pd]).astype(float)
    k = len(p)
    for i in range(n):
        u = schedule(i * dt)
        g = lambda y: np.concatenate([y[k:], f(y[:k], y[k:], u)])  # noqa: E731
        k1 = g(x)
        k2 = g(x + dt / 2 * k1)
        k3 = g(x + dt / 2 * k2)
        k4 = g(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[:k], x[k:]


def test_paper_equations_reproduce_the_paper_variant():
    mech = lz.load("rotary_pendulum", variant="paper_assumptions")
    f = paper_equations(mech)
    # the first 0.5 s of the paper's torque test (tau1 = 0.15 N m), damping on
    traj = lz.run_scenario(mech, "paper_torque_test", t_final=0.5, dt=1e-3)
    p, pd = rk4_paper(f, np.zeros(3), np.zeros(3), lambda t: [0.15, 0.0], 1e-3, 500)
    # same RK4 step on the same equations: agreement to round-off accumulated over 500 steps
    # (measured 6e-15 rad and 1e-13 rad/s at |pd| ~ 30 rad/s)
    np.testing.assert_allclose(traj.p[-1], p, rtol=0, atol=1e-11)
    np.testing.assert_allclose(traj.pd[-1], pd, rtol=0, atol=1e-10)
    # and the consistent model really is a different motion (the paper's neglect matters)
    other = lz.run_scenario(lz.load("rotary_pendulum"), "paper_torque_test", t_final=0.5, dt=1e-3)
    assert np.abs(other.p[-1] - p).max() > 1e-3
