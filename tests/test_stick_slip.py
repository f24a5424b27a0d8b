"""Exact stick-slip Coulomb friction (Plant(coulomb="exact"), adaptive integrator with events)
against hand solutions, beside the regularised law -mu tanh(v / v_eps) on the same problems.

Block of mass m = 2 kg on a horizontal rail (tests/models/rail_block.urdf), Coulomb force limit mu:
  sliding from v0, no viscous: v = v0 - (mu/m) t, stops at t_s = m v0 / mu after x_s = m v0^2 / (2 mu);
    with viscous b: v = (v0 + mu/b) exp(-b t/m) - mu/b, t_s = (m/b) ln(1 + b v0/mu);
    the friction work is -(1/2) m v0^2 = -mu x_s (b = 0): all the kinetic energy.
  force F < mu at rest: the exact law holds the block (x = 0 exactly); the regularised law creeps
    at v* = v_eps artanh(F/mu), so x(T) <= v* T.
  ramp F = k t from rest: breakaway at t_r = mu / k (the holding force reaches mu), then
    m x'' = k (t - t_r): x = k (t - t_r)^3 / (6 m).
  constant F > mu against the motion: stops at t_s = m v0 / (F + mu) and slides back with
    acceleration (F - mu) / m (it must not stick).
Pendulum (rotary_pendulum's joint 3) tilted by q3 at rest with its arms free: the holding torque is
the gravity torque m3 g l3 sin q3, so it sticks when that is below mu and falls otherwise.
"""
import math

import numpy as np
import pytest

import _generic_models as G
from lagrangian_zoo import dynamics, load
from lagrangian_zoo.errors import UnknownNameError, ZooError
from lagrangian_zoo.inputs import Continuous, PiecewiseConstant
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

M = 2.0
V_EPS = dynamics.COULOMB_V_EPS


def _block(b, mu, coulomb):
    model = G.rail_block()
    model.damping[:] = b
    model.friction[:] = mu
    return Plant(model, coulomb=coulomb)


@pytest.mark.parametrize("b", [0.0, 0.5])
def test_exact_sliding_block_stops_at_the_hand_time_and_dissipates_its_energy(b):
    mu, v0 = 1.0, 0.5
    out = simulate(_block(b, mu, "exact"), np.zeros(1), np.array([v0]), 1.5, dt=1e-3, integrator="adaptive")
    t, x, v = out["t"], out["q"][:, 0], out["v"][:, 0]
    if b == 0:
        t_s, x_s = M * v0 / mu, M * v0**2 / (2 * mu)
        v_hand = np.maximum(v0 - mu / M * t, 0.0)
    else:
        t_s = M / b * math.log(1 + b * v0 / mu)
        x_s = M / b * (v0 - mu / b * math.log(1 + b * v0 / mu))
        v_hand = np.maximum((v0 + mu / b) * np.exp(-b * t / M) - mu / b, 0.0)
    # the velocity is the hand solution to the integrator's tolerance (rtol 1e-10), and exactly 0
    # from the stop on (the stuck state: v is a constrained, not an integrated, zero)
    np.testing.assert_allclose(v, v_hand, rtol=0, atol=1e-9)
    assert np.all(v[t > t_s + 1e-9] == 0.0)
    assert out["stick_slip_events"] == 1
    # one sample after the stop the block is at rest at x_s, and stays at exactly the same position
    after = t > t_s
    assert x[after][0] == pytest.approx(x_s, abs=1e-10)
    assert np.all(x[after] == x[after][0])
    # all the kinetic energy went into friction work: W_fr = -(1/2) m v0^2, the balance closes
    assert out["work_friction"][-1] == pytest.approx(-0.5 * M * v0**2, abs=1e-10)
    if b == 0:
        assert -out["work_friction"][-1] == pytest.approx(mu * x_s, abs=1e-10)  # friction work mu x_s
    err = np.abs(out["energy"] - out["energy"][0] - out["work_friction"]).max()
    assert err < 1e-10


def test_regularised_sliding_block_friction_work_and_stop():
    """The same slide with the regularised law: the friction work still equals the energy lost
    (balance to 1e-10), and |W_fr| <= mu times the distance travelled (|tanh| < 1), which is
    Coulomb's x_s plus (pi^2/12) v_eps tau (tau = m v_eps / mu; see test_friction.py)."""
    mu, v0 = 1.0, 0.5
    out = simulate(_block(0.0, mu, "regularised"), np.zeros(1), np.array([v0]), 1.5, dt=1e-3,
                   integrator="adaptive")
    x = out["q"][:, 0]
    assert out["work_friction"][-1] == pytest.approx(out["energy"][-1] - out["energy"][0], abs=1e-10)
    assert -out["work_friction"][-1] <= mu * x[-1]
    tau = M * V_EPS / mu
    assert x[-1] - M * v0**2 / (2 * mu) == pytest.approx(np.pi**2 / 12 * V_EPS * tau, rel=2e-3)
    assert abs(out["v"][-1, 0]) < 1e-9  # it comes to rest too, but only asymptotically


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_small_load_exact_holds_exactly_regularised_creeps_within_bound(direction):
    mu, T, F = 1.0, 1.0, 0.5 * direction
    inputs = PiecewiseConstant([(0.0, T, [F])])
    exact = simulate(_block(0.0, mu, "exact"), np.zeros(1), np.zeros(1), T, inputs=inputs, dt=1e-3,
                     integrator="adaptive")
    assert np.all(exact["q"] == 0.0) and np.all(exact["v"] == 0.0)
    assert exact["stick_slip_events"] == 0 and np.all(exact["work_friction"] == 0.0)
    reg = simulate(_block(0.0, mu, "regularised"), np.zeros(1), np.zeros(1), T, inputs=inputs, dt=1e-3,
                   integrator="adaptive")
    v_creep = V_EPS * np.arctanh(abs(F) / mu)  # 0.549 mm/s
    x = reg["q"][-1, 0] * direction
    assert 0.99 * v_creep * T * (1 - 0.02) < x <= v_creep * T  # the stated creep bound: v* T = 0.55 mm


def test_ramp_load_breaks_away_at_the_friction_limit():
    mu, k = 1.0, 1.0  # F = k t [N]: breakaway at t_r = 1 s
    out = simulate(_block(0.0, mu, "exact"), np.zeros(1), np.zeros(1), 2.0,
                   inputs=Continuous(lambda t, q, v: np.array([k * t])), dt=1e-3, integrator="adaptive")
    t, x = out["t"], out["q"][:, 0]
    t_r = mu / k
    np.testing.assert_allclose(x, np.where(t > t_r, k * (t - t_r) ** 3 / (6 * M), 0.0), rtol=0, atol=1e-12)
    assert np.all(x[t <= t_r] == 0.0)  # held exactly until the load reaches mu
    assert out["stick_slip_events"] == 1
    # while sliding, friction work -mu x; energy balance with the input work
    assert out["work_friction"][-1] == pytest.approx(-mu * x[-1], rel=1e-9)
    assert np.abs(out["energy"] - out["energy"][0] - out["work_input"] - out["work_friction"]).max() < 1e-10


def test_load_above_the_limit_reverses_instead_of_sticking():
    mu, F, v0 = 1.0, -3.0, 0.5  # F opposes the initial motion and exceeds mu
    out = simulate(_block(0.0, mu, "exact"), np.zeros(1), np.array([v0]), 1.0,
                   inputs=PiecewiseConstant([(0.0, 1.0, [F])]), dt=1e-3, integrator="adaptive")
    t, v = out["t"], out["v"][:, 0]
    t_s = M * v0 / (abs(F) + mu)  # 0.25 s
    v_hand = np.where(t < t_s, v0 - (abs(F) + mu) / M * t, -(abs(F) - mu) / M * (t - t_s))
    np.testing.assert_allclose(v, v_hand, rtol=0, atol=1e-9)
    assert out["stick_slip_events"] == 1


@pytest.mark.parametrize("mu,sticks", [(0.02, True), (0.005, False)])
def test_tilted_pendulum_sticks_when_gravity_torque_is_below_the_limit(mu, sticks):
    mech = load("rotary_pendulum")
    model = mech.model.copy()
    model.damping[:] = 0.0
    model.friction[:] = 0.0
    model.friction[2] = mu  # Coulomb on the pendulum joint only; the arms are free
    plant = Plant(model, B=mech.input_matrix(), coulomb="exact")
    q3 = 0.1
    load_torque = mech.params["m3"] * mech.params["g"] * mech.params["l3"] * math.sin(q3)  # 9.8e-3 N m
    q0, v0 = mech.to_model([0.0, 0.0, q3], [0, 0, 0])
    mode = plant.stick_slip_mode(q0, v0, np.zeros(2), 0.0, np.zeros(3), candidates=[2])
    if sticks:
        assert mode[2] == 0
        hold = plant.evaluate_stick(q0, v0, np.zeros(2), 0.0, mode)[4]
        assert abs(hold[0]) == pytest.approx(load_torque, rel=1e-12)  # holding torque = gravity torque
    else:
        assert mode[2] == 1.0  # falls forward (q3 grows)
    out = simulate(plant, q0, v0, 0.5, dt=1e-3, integrator="adaptive")
    p, _ = mech.coordinates.from_trajectory(model, out["q"], out["v"], out["t"])
    if sticks:
        # the stuck joint is held exactly: its (cos, sin) pair never changes in the last bit; the free
        # arms feel only the KKT solve's round-off (no force acts on them at rest): < 1e-14
        assert np.all(out["q"][:, 4:6] == q0[4:6]) and np.all(out["v"][:, 2] == 0.0)
        assert np.abs(out["q"] - q0).max() < 1e-14 and np.abs(out["v"]).max() < 1e-14
    else:
        assert p[-1, 2] > 0.3
        err = np.abs(out["energy"] - out["energy"][0] - out["work_friction"]).max()
        assert err < 1e-9 * abs(out["work_friction"][-1]) + 1e-12
        assert out["work_friction"][-1] == pytest.approx(-mu * (p[-1, 2] - q3), rel=1e-8)


def test_exact_coulomb_bad_use():
    with pytest.raises(ZooError, match="needs the adaptive integrator"):
        simulate(_block(0.0, 1.0, "exact"), np.zeros(1), np.zeros(1), 0.1, integrator="rk4")
    with pytest.raises(UnknownNameError, match="Coulomb friction model 'tanh'"):
        Plant(G.rail_block(), coulomb="tanh")
