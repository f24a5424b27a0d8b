"""Coulomb + viscous joint friction (dynamics.joint_friction, -b v - mu tanh(v/v_eps)) and
prismatic joint limits, on a 2 kg block on a rail (tests/models/rail_block.urdf).

Hand solutions. Sliding, Coulomb only: v = v0 - (mu/m) t until t_s = m v0 / mu, distance
m v0^2 / (2 mu). With viscous b: v = (v0 + mu/b) exp(-b t/m) - mu/b, t_s = (m/b) ln(1 + b v0/mu).
The regularised ODE m v' = -mu tanh(v/v_eps) is solved exactly by
sinh(v/v_eps) = sinh(v0/v_eps) exp(-t/tau), tau = m v_eps / mu, which bounds its departure from
true Coulomb friction: |v - v_coulomb| <= asinh(1/2) v_eps = 0.481 v_eps, reached at t_s; the
block goes below v_eps 0.855 tau before t_s; it travels (pi^2/12) v_eps tau further in all.
Sticking, applied force F < mu: true Coulomb keeps the block at rest; the regularised one creeps
at v* = v_eps artanh(F/mu) (b = 0), so over T it moves at most v* T.
"""
import numpy as np
import pytest

import _generic_models as G
from lagrangian_zoo import dynamics
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.coordinates import joint_limit_violations
from lagrangian_zoo.inputs import PiecewiseConstant
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

M_BLOCK = 2.0  # kg, tests/models/rail_block.urdf
V_EPS = dynamics.COULOMB_V_EPS


def _block(b, mu):
    model = G.rail_block()
    assert model.inertias[1].mass == M_BLOCK
    model.damping[:] = b
    model.friction[:] = mu
    return model


def test_urdf_friction_and_limits_reach_the_model():
    model = G.rail_block()
    # the values typed in tests/models/rail_block.urdf
    assert model.damping.tolist() == [0.5] and model.friction.tolist() == [1.0]
    assert model.lowerPositionLimit.tolist() == [-0.5] and model.upperPositionLimit.tolist() == [0.5]
    ff = G.free_flyer()
    j = ff.joints[ff.getJointId("slider_joint")]
    assert (ff.lowerPositionLimit[j.idx_q], ff.upperPositionLimit[j.idx_q]) == (-0.1, 0.15)
    assert (ff.damping[j.idx_v], ff.friction[j.idx_v]) == (0.1, 0.05)


def test_friction_law_values():
    """Far from v = 0 the regularised law is Coulomb + viscous to tanh's 2 exp(-2|v|/v_eps)."""
    model = _block(0.5, 1.0)
    for v in (-0.3, -0.05, 0.05, 0.3):
        assert dynamics.joint_friction(model, np.array([v]))[0] == pytest.approx(-np.sign(v) * 1.0 - 0.5 * v, abs=1e-15)
    assert dynamics.joint_friction(model, np.zeros(1))[0] == 0.0
    # odd and bounded by mu + b|v|: it never pushes the block
    vs = np.linspace(-5e-3, 5e-3, 101)
    f = np.array([dynamics.joint_friction(model, np.array([v]))[0] for v in vs])
    assert np.all(f * vs <= 0) and np.allclose(f, -f[::-1], rtol=0, atol=1e-15)


@pytest.mark.parametrize("b", [0.0, 0.5])
def test_sliding_block_decelerates_and_stops_as_coulomb(b):
    mu, v0, x0 = 1.0, 0.5, -0.3
    model = _block(b, mu)
    out = simulate(Plant(model), np.array([x0]), np.array([v0]), 1.1, dt=2e-4, integrator="adaptive")
    t, x, v = out["t"], out["q"][:, 0] - x0, out["v"][:, 0]
    tau = M_BLOCK * V_EPS / mu  # 2 ms: width in time of the regularised stop
    if b == 0:
        v_hand = np.maximum(v0 - mu / M_BLOCK * t, 0.0)
        t_s, x_s = M_BLOCK * v0 / mu, M_BLOCK * v0**2 / (2 * mu)
        # the regularised ODE's exact solution, in log form (sinh(v0/v_eps) overflows): integrator accuracy
        v_reg = V_EPS * np.arcsinh(np.exp(v0 / V_EPS - np.log(2) - t / tau))
        np.testing.assert_allclose(v, v_reg, rtol=0, atol=1e-9)  # measured 2.5e-11 m/s
    else:
        v_hand = np.maximum((v0 + mu / b) * np.exp(-b * t / M_BLOCK) - mu / b, 0.0)
        t_s = M_BLOCK / b * np.log(1 + b * v0 / mu)
        x_s = M_BLOCK / b * (v0 - mu / b * np.log(1 + b * v0 / mu))
    # deceleration while sliding fast (v > 20 v_eps): mu/m (+ b v/m) to tanh's exp(-40) and the integrator
    fast = v_hand > 20 * V_EPS
    accel = np.gradient(v, t)[fast][1:-1]
    np.testing.assert_allclose(accel, -(mu + b * v[fast][1:-1]) / M_BLOCK, rtol=1e-6)
    # the whole velocity history within asinh(1/2) v_eps of true Coulomb (measured 0.4812 / 0.4753 v_eps)
    assert np.abs(v - v_hand).max() <= np.arcsinh(0.5) * V_EPS * (1 + 1e-6)
    # stopping time (first sample below v_eps) within tau of t_s (theory: 0.855 tau early)
    t_stop = t[np.argmax(v < V_EPS)]
    assert abs(t_stop - t_s) < tau
    # distance: Coulomb's plus (pi^2/12) v_eps tau = 1.6e-6 m for the regularised law (viscous: the same
    # to b v_eps / mu = 5e-4); at the end the block is at rest to the integrator's atol (1e-12)
    assert x[-1] - x_s == pytest.approx(np.pi**2 / 12 * V_EPS * tau, rel=2e-3)
    assert abs(v[-1]) < 1e-10


@pytest.mark.parametrize("b,direction", [(0.0, 1.0), (0.5, -1.0)])
def test_block_sticks_below_breakaway_force(b, direction):
    mu, T = 1.0, 1.0
    F = 0.5 * mu * direction
    model = _block(b, mu)
    inputs = PiecewiseConstant([(0.0, T, [F])])
    out = simulate(Plant(model), np.zeros(1), np.zeros(1), T, inputs=inputs, dt=1e-3, integrator="rk4")
    x = out["q"][-1, 0] * direction
    v_creep = V_EPS * np.arctanh(abs(F) / mu)  # b = 0; viscous friction only slows the creep
    # transient time constant of the creep: m v_eps / (mu (1 - (F/mu)^2)) = 2.7 ms
    tau_s = M_BLOCK * V_EPS / (mu * (1 - (F / mu) ** 2))
    assert v_creep * (T - 5 * tau_s) < x <= v_creep * T  # measured 0.998 / 0.997 v* T = 0.55 mm
    assert x < 1e-2 * abs(F) * T**2 / (2 * M_BLOCK)  # frictionless, it would travel 0.125 m


def test_rk4_step_bound_for_coulomb_stiffness():
    """friction_stiffness gives the RK4 step bound: below it a sliding block comes to rest; at
    twice the bound RK4 chatters around v = 0 at amplitude ~v_eps (never diverges: tanh saturates)."""
    rest = []
    for mu in (4.0, 16.0):
        model = _block(0.0, mu)
        rate = dynamics.friction_stiffness(model, model.createData(), np.zeros(1))
        assert rate == pytest.approx(mu / (V_EPS * M_BLOCK), rel=1e-12)  # hand: 1/tau
        if 1e-3 * rate > dynamics.RK4_STABILITY:  # simulate refuses such a step unless told not to
            with pytest.raises(ZooError, match="beyond RK4's stability limit"):
                simulate(Plant(model), np.zeros(1), np.array([0.2]), 0.3, dt=1e-3, integrator="rk4")
        out = simulate(Plant(model), np.zeros(1), np.array([0.2]), 0.3, dt=1e-3, integrator="rk4",
                       check_stiffness=False, check_balance=False)  # the chatter breaks the energy balance
        rest.append((1e-3 * rate / dynamics.RK4_STABILITY, np.abs(out["v"][-50:, 0]).max()))
    (ratio_ok, v_ok), (ratio_bad, v_bad) = rest
    assert ratio_ok < 1 and v_ok < 1e-12
    assert ratio_bad > 2 and 0.1 * V_EPS < v_bad < 10 * V_EPS


def test_prismatic_limits_are_reported_not_enforced():
    """A 2 N push on the frictionless block: x = F t^2 / (2 m) reaches the 0.5 m limit at t = 1 s
    and keeps going (the simulator does not enforce limits); joint_limit_violations says where."""
    model = _block(0.0, 0.0)
    out = simulate(Plant(model), np.zeros(1), np.zeros(1), 1.5, inputs=PiecewiseConstant([(0.0, 1.5, [2.0])]), dt=1e-3)
    x = out["q"][:, 0]
    np.testing.assert_allclose(x, 2.0 * out["t"] ** 2 / (2 * M_BLOCK), rtol=0, atol=1e-12)
    (viol,) = joint_limit_violations(model, out["q"])
    assert (viol["joint"], viol["side"], viol["limit"]) == ("rail", "upper", 0.5)
    assert out["t"][viol["first"]] == pytest.approx(1.001, abs=1e-9)  # first sample past t = 1 s
    assert viol["worst"] == pytest.approx(1.125, abs=1e-12)
    assert joint_limit_violations(model, out["q"], tol=0.7) == []
    assert joint_limit_violations(model, np.array([-0.6])) == [
        {"joint": "rail", "side": "lower", "limit": -0.5, "worst": -0.6, "first": 0}]


def test_plant_friction_jacobian_is_the_derivative_and_never_overflows():
    """Plant.friction_jacobian = d friction_force / dv, against (1) central differences inside the
    tanh transition (h = 1e-8 << v_eps: truncation ~h^2 mu/v_eps^3 ~ 1e-7 of mu/v_eps = 1e3, hence
    rtol 1e-6), (2) the closed form -(b + mu/v_eps / cosh^2(v/v_eps)) where cosh is finite (round-off,
    1e-12), (3) |v|/v_eps up to 1e6, where cosh overflows (beyond ~710): -b, with no warning."""
    plant = Plant(_block(0.5, 1.0), friction=True)
    h = 1e-8
    for v in (-2.0 * V_EPS, -0.3 * V_EPS, 0.0, 0.7 * V_EPS, 3.0 * V_EPS):
        fd = (plant.friction_force(np.array([v + h])) - plant.friction_force(np.array([v - h]))) / (2 * h)
        J = plant.friction_jacobian(np.array([v]))
        assert J.shape == (1, 1)
        assert J[0, 0] == pytest.approx(fd[0], rel=1e-6)
        assert J[0, 0] == pytest.approx(-(0.5 + 1.0 / V_EPS / np.cosh(v / V_EPS) ** 2), rel=1e-12)
    for v in (-1e3, -1.0, 1.0, 1e3):  # e^(-2|v|/v_eps) may underflow to 0: that is sech^2's value
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            J = plant.friction_jacobian(np.array([v]))
        assert J[0, 0] == -0.5
    assert np.array_equal(Plant(_block(0.5, 1.0), friction=False).friction_jacobian(np.array([0.0])), [[0.0]])
