"""Control core: linearisation, controllability, LQR, swing-up and balance, PID, bad input.

Independent references: central finite differences of Plant.acceleration (ABA), a hand-derived
spring term, the free-arm pendulum's eigenvalue lam^2 = m3 g l3 / (Schur complement of the arms
in M), textbook LQR of the double integrator, exact zero-order-hold recursions for the PID loops,
and fixed points of the anti-windup laws derived by hand.
"""
import math

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo import control
from lagrangian_zoo.cli import main
from lagrangian_zoo.control import metrics as control_metrics
from lagrangian_zoo.control.linearize import Linearization, acceleration_jacobians
from lagrangian_zoo.errors import UnknownNameError, ZooError
from lagrangian_zoo.forces import JointSpring, SpringDamper
from lagrangian_zoo.inputs import Continuous, ZeroOrderHold
from lagrangian_zoo.mechanisms.rotary_pendulum.scenarios import swing_up_and_balance_scenario
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

FD_H = 1e-6          # central differences: truncation ~h^2 |a'''| ~ 1e-10, round-off ~eps |a| / h ~ 1e-9
FD_RTOL = 1e-6       # the bound, relative to the largest entry of the Jacobian
TORQUES = (0.15, 0.13)   # paper section 4, the default limits
ANGLE_TOL = 0.05     # |pendulum angle from upright| that counts as balanced [rad] (the issue's)


def fd_jacobians(plant, q, v, u, h=FD_H):
    """Central differences of plant.acceleration in the tangent space (pin.integrate), and in u."""
    nv = plant.nv
    Jq, Jv, Ju = np.zeros((nv, nv)), np.zeros((nv, nv)), np.zeros((nv, plant.nu))
    for k in range(nv):
        e = np.zeros(nv)
        e[k] = h
        Jq[:, k] = (plant.acceleration(pin.integrate(plant.model, q, e), v, u)
                    - plant.acceleration(pin.integrate(plant.model, q, -e), v, u)) / (2 * h)
        Jv[:, k] = (plant.acceleration(q, v + e, u) - plant.acceleration(q, v - e, u)) / (2 * h)
    for k in range(plant.nu):
        e = np.zeros(plant.nu)
        e[k] = h
        Ju[:, k] = (plant.acceleration(q, v, u + e) - plant.acceleration(q, v, u - e)) / (2 * h)
    return Jq, Jv, Ju


def assert_rel_close(actual, expected, rtol, what):
    err = np.max(np.abs(actual - expected)) / np.max(np.abs(expected))
    assert err < rtol, f"{what}: relative error {err:.2e} >= {rtol:.0e}"


def rel_err(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


# ---------------------------------------------------------------- linearisation -----------------

@pytest.mark.parametrize("at", ["upright", "hanging"])
def test_AB_match_central_differences_at_equilibria(rotary, at):
    """(A, B) from computeABADerivatives (+ analytic damping) vs differences of the full state
    derivative f(x, u) = (v, a(integrate(q_eq, dq), v, u))."""
    plant = rotary.plant()
    lin = control.linearize_mechanism(rotary, at)
    q_eq = lin.q_eq
    nv = plant.nv

    def f(x, u):
        q = pin.integrate(plant.model, q_eq, x[:nv])
        return np.concatenate([x[nv:], plant.acceleration(q, x[nv:], u)])

    A_fd = np.zeros((2 * nv, 2 * nv))
    for k in range(2 * nv):
        e = np.zeros(2 * nv)
        e[k] = FD_H
        A_fd[:, k] = (f(e, lin.u_eq) - f(-e, lin.u_eq)) / (2 * FD_H)
    B_fd = np.column_stack([(f(np.zeros(2 * nv), lin.u_eq + d) - f(np.zeros(2 * nv), lin.u_eq - d)) / (2 * FD_H)
                            for d in np.eye(plant.nu) * FD_H])
    assert_rel_close(lin.A, A_fd, FD_RTOL, f"A at {at}")
    assert_rel_close(lin.B, B_fd, FD_RTOL, f"B at {at}")
    assert lin.A.shape == (6, 6) and lin.B.shape == (6, 2)
    np.testing.assert_array_equal(lin.u_eq, [0.0, 0.0])  # gravity does no work on the level arms


def test_jacobians_at_moving_states_with_coulomb_friction(rotary):
    """Away from equilibrium, with velocities inside the tanh transition of Coulomb friction
    (mu / v_eps dominates d(tau)/dv there), the analytic chain rule still matches differences."""
    model = rotary.model.copy()
    model.friction = np.array([2e-3, 1e-3, 5e-4])  # N m, not the paper's (it has none): exercises the tanh term
    plant = Plant(model, B=rotary.input_matrix(), friction=True)
    rng = np.random.default_rng(4)
    for _ in range(3):
        q, _ = rotary.to_model(rng.uniform(-np.pi, np.pi, 3))
        v = rng.uniform(-1.5, 1.5, 3) * plant.v_eps   # |v| ~ v_eps: the steep part of tanh
        u = rng.uniform(-0.1, 0.1, 2)
        an = acceleration_jacobians(plant, q, v, u)
        fd = fd_jacobians(plant, q, v, u, h=1e-8)       # h << v_eps = 1e-3 so the tanh is resolved
        for a, b, name in zip(an, fd, ("da/dq", "da/dv", "da/du")):
            assert_rel_close(a, b, FD_RTOL, name)


def test_holding_input_balances_a_loaded_spring(rotary):
    """A joint spring on arm 1 with rest angle 0.3 rad exerts +0.3 k at q1 = 0: the motor must hold
    -0.3 k (hand value); the pendulum upright needs nothing."""
    from lagrangian_zoo.control.linearize import holding_input
    k = 0.05
    sprung = Plant(rotary.model, B=rotary.input_matrix(), elements=[JointSpring("joint1", k=k, theta0=0.3)])
    q_eq, _ = rotary.to_model([0.0, 0.0, 0.0])
    np.testing.assert_allclose(holding_input(sprung, q_eq), [-0.3 * k, 0.0], atol=1e-15)


def test_force_elements_enter_the_linearisation(rotary):
    """A joint spring k on the pendulum adds exactly -k M^-1 e3 to A's (dq3) column (hand-derived:
    M a = ... - k (q3 - theta0)); a frame-to-frame spring-damper is checked against differences."""
    k = 0.05
    bare = rotary.plant()
    sprung = Plant(rotary.model, B=rotary.input_matrix(), elements=[JointSpring("joint3", k=k)])
    q_eq, _ = rotary.to_model([0.0, 0.0, 0.0])
    lin0, lin1 = control.linearize(bare, q_eq), control.linearize(sprung, q_eq)
    Minv = np.linalg.inv(pin.crba(rotary.model, rotary.model.createData(), q_eq))
    Minv = np.triu(Minv) + np.triu(Minv, 1).T
    expected = lin0.A.copy()
    expected[3:, 2] += -k * Minv[:, 2]
    np.testing.assert_allclose(lin1.A, expected, rtol=0, atol=1e-8 * np.max(np.abs(expected)))

    spring = SpringDamper("base", "pendulum", k=0.3, c=0.01, l0=0.1)
    sd = Plant(rotary.model, B=rotary.input_matrix(), elements=[spring])
    q, _ = rotary.to_model([0.4, -0.7, 1.1])
    v = np.array([0.3, -0.2, 0.5])
    u = np.array([0.01, -0.02])
    for a, b, name in zip(acceleration_jacobians(sd, q, v, u), fd_jacobians(sd, q, v, u), ("dq", "dv", "du")):
        assert_rel_close(a, b, FD_RTOL, f"spring-damper {name}")


def test_pole_structure_of_the_equilibria(rotary):
    """Upright: exactly ONE unstable pole, the inverted pendulum's (gravity's torque grows with the
    tilt); TWO exact zeros, because arms 1 and 2 turn about vertical axes, so no force depends on
    q1 or q2 (two free rotations: a position integrator each); the other three poles are stable
    (the pendulum's mirror pole and the two damped arm-velocity modes). Hanging: no unstable pole,
    the same two zeros, a lightly damped oscillation. Both are controllable (rank 6)."""
    for at, n_unstable in (("upright", 1), ("hanging", 0)):
        lin = control.linearize_mechanism(rotary, at)
        p = lin.poles()
        assert control.count_unstable(p) == n_unstable, (at, p)
        assert np.sum(np.abs(p) < 1e-9) == 2, (at, p)
        assert lin.controllability_rank() == 6
        print(f"open-loop poles at {at}: {np.round(p, 4)}")
    hanging = control.linearize_mechanism(rotary, "hanging").poles()
    assert np.sum(np.abs(hanging.imag) > 1) == 2  # one oscillatory pair: the pendulum swinging


@pytest.mark.parametrize("at,sign", [("upright", 1.0), ("hanging", -1.0)])
def test_free_arm_pendulum_eigenvalue_by_hand(rotary, at, sign):
    """Without damping and with the arms torque-free, linearising M x'' + dV/dq = 0 with
    V = m3 g l3 cos q3 gives lam^2 = +-m3 g l3 / S, S = M33 - M3a Maa^-1 Ma3 (the pendulum's inertia
    with the arms free to recoil). m3 g l3 comes from the parameters, not from the model."""
    lin = control.linearize_mechanism(rotary, at, friction=False)
    M = pin.crba(rotary.model, rotary.model.createData(), lin.q_eq)
    M = np.triu(M) + np.triu(M, 1).T
    S = M[2, 2] - M[2, :2] @ np.linalg.solve(M[:2, :2], M[:2, 2])
    p = rotary.params
    lam2 = sign * p["m3"] * p["g"] * p["l3"] / S
    p_lin = lin.poles()
    nonzero = p_lin[np.abs(p_lin) > 1e-9]
    np.testing.assert_allclose(np.sort_complex(nonzero ** 2).real, [lam2, lam2], rtol=1e-10)
    assert np.sum(np.abs(p_lin) <= 1e-9) == 4  # undamped: both arm velocities are free too


def test_constrained_plant_linearisation_by_hand(rotary):
    """Constrained plants go through the documented finite-difference fallback. Lock arm 2 to arm 1
    (v2 = 0) without damping: the pendulum with arm 1 free has lam^2 = m3 g l3 / (M33 - M13^2 / M11)."""
    from lagrangian_zoo.constraints import LinearVelocityConstraint
    plant = Plant(rotary.model, B=rotary.input_matrix(), friction=False,
                  constraints=[LinearVelocityConstraint([[0.0, 1.0, 0.0]])])
    q_eq, _ = rotary.to_model([0.0, 0.0, 0.0])
    lin = control.linearize(plant, q_eq)
    M = pin.crba(rotary.model, rotary.model.createData(), q_eq)
    M = np.triu(M) + np.triu(M, 1).T
    p = rotary.params
    lam2 = p["m3"] * p["g"] * p["l3"] / (M[2, 2] - M[0, 2] ** 2 / M[0, 0])
    poles = lin.poles()
    nonzero = poles[np.abs(poles) > 1e-4]   # the FD step (1e-6) leaves ~1e-6 on the exact zeros
    np.testing.assert_allclose(np.sort(nonzero.real ** 2 - nonzero.imag ** 2), [lam2, lam2], rtol=1e-6)
    assert control.count_unstable(poles, tol=1e-4) == 1


def test_controllability_rank_of_known_pairs():
    double_integrator = (np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]))
    assert control.controllability_rank(*double_integrator) == 2
    # two decoupled modes, input on the first only: the second is uncontrollable
    assert control.controllability_rank(np.diag([1.0, 2.0]), np.array([[1.0], [0.0]])) == 1
    # badly scaled but controllable (scaling A is a change of time unit)
    assert control.controllability_rank(np.array([[0.0, 1e4], [-1e4, 0.0]]), np.array([[0.0], [1.0]])) == 2


def test_equilibrium_that_is_not_one(rotary):
    plant = rotary.plant()
    q, _ = rotary.to_model([0.0, 0.0, 0.7])  # tilted pendulum: no arm torque holds it at rest
    with pytest.raises(ZooError, match="not an equilibrium"):
        control.linearize(plant, q)


# ------------------------------------------------------------------------ LQR -------------------

def test_lqr_double_integrator_textbook():
    """x'' = u, Q = I, R = 1: K = [1, sqrt(3)] (solve the 2x2 Riccati equation by hand)."""
    lin = Linearization(A=np.array([[0.0, 1.0], [0.0, 0.0]]), B=np.array([[0.0], [1.0]]),
                        q_eq=np.zeros(1), u_eq=np.zeros(1))
    design = control.lqr(lin, np.eye(2), [[1.0]])
    np.testing.assert_allclose(design.K, [[1.0, math.sqrt(3.0)]], rtol=1e-12)
    # poles of s^2 + sqrt(3) s + 1
    np.testing.assert_allclose(np.sort_complex(design.closed_loop_poles(lin)),
                               np.sort_complex(np.roots([1.0, math.sqrt(3.0), 1.0])), rtol=1e-12)
    # the sampled design tends to the continuous one as the period shrinks (error O(T))
    sampled = control.lqr(lin, np.eye(2), [[1.0]], period=1e-4)
    np.testing.assert_allclose(sampled.K, design.K, rtol=1e-3)


def test_lqr_closed_loop_poles_in_left_half_plane(rotary):
    lin = control.linearize_mechanism(rotary, "upright")
    Q, R = control.default_weights(rotary)
    for period in (None, 0.002):
        design = control.lqr(lin, Q, R, period)
        cl = design.closed_loop_poles(lin)
        assert np.all(cl.real < 0), (period, cl)
        print(f"LQR closed-loop poles at upright (period {period}): {np.round(cl, 3)}")
    # and for arbitrary valid weights
    rng = np.random.default_rng(1)
    L = rng.normal(size=(6, 6))
    design = control.lqr(lin, L @ L.T + 1e-3 * np.eye(6), np.diag([3.0, 0.5]))
    assert np.all(design.closed_loop_poles(lin).real < 0)


def test_lqr_balances_continuously_and_under_hold(rotary):
    """The same StateFeedback object runs as a continuous law and under a zero-order hold."""
    plant = rotary.plant()
    for make in (lambda c: Continuous(c), lambda c: ZeroOrderHold(c, 0.002)):
        ctrl, lin, _ = control.balance_controller(rotary, "upright", TORQUES, period=0.002)
        q0, v0 = rotary.to_model([0.3, 0.05, 0.1], [0.0, 0.0, -0.3])
        res = simulate(plant, q0, v0, 4.0, make(ctrl), dt=2e-3)
        dev = np.array([pin.difference(rotary.model, lin.q_eq, q) for q in res["q"]])
        assert np.max(np.abs(dev[-1])) < 0.01 and np.max(np.abs(res["v"][-1])) < 0.05
        assert np.all(np.abs(res["u"]) <= np.array(TORQUES) + 1e-15)


def test_lqr_controller_balances_from_a_tilt_under_tight_limits(rotary):
    """lqr_controller: pendulum tilted 0.05 rad from upright, limits (0.06, 0.02) N m tighter than
    the paper's so that both inputs start saturated (-K x0 = (-0.10, -0.029) N m); sampled design at
    500 Hz under a hold. The pendulum never falls (|dq3| <= 0.05 + 0.05) and after 6 s everything
    is at rest upright: the slowest closed-loop pole, -1.08 1/s (arm 1), leaves ~1.5e-3 of the
    initial 0.14 rad arm excursion, hence 2e-3 rad (and 5e-3 rad/s)."""
    limits, period = np.array([0.06, 0.02]), 0.002
    lin = control.linearize_mechanism(rotary, "upright")
    Q, R = control.default_weights(rotary)
    ctrl, design = control.lqr_controller(rotary.model, lin, Q, R, limits=limits, period=period)
    np.testing.assert_array_equal(design.K, control.lqr(lin, Q, R, period).K)
    q0, v0 = rotary.to_model([0.0, 0.0, 0.05])
    x0 = np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.0])  # (dq, v) by hand: only joint 3 deviates
    unsat = lin.u_eq - design.K @ x0
    assert np.all(np.abs(unsat) > limits)  # the limits bind at the start
    np.testing.assert_allclose(ctrl(0.0, q0, v0), np.sign(unsat) * limits, rtol=0, atol=1e-15)
    res = simulate(rotary.plant(), q0, v0, 6.0, ZeroOrderHold(ctrl, period), dt=period)
    dev = np.array([pin.difference(rotary.model, lin.q_eq, q) for q in res["q"]])
    assert np.all(np.abs(res["u"]) <= limits + 1e-15)
    assert np.max(np.abs(dev[:, 2])) <= 0.1
    assert np.max(np.abs(dev[-1])) < 2e-3 and np.max(np.abs(res["v"][-1])) < 5e-3


# ------------------------------------------------------------- swing-up pieces ------------------

def test_passive_energy_by_hand(rotary):
    """E = 1/2 (J3 + m3 l3^2) q3'^2 + m3 g l3 (cos q3 - 1): J3 about the COM + parallel axis."""
    q_up, _ = rotary.to_model([0, 0, 0])
    E = control.PassiveEnergy(rotary.model, "joint3", q_up)
    p = rotary.params
    J = p["J3"] + p["m3"] * p["l3"] ** 2
    for p0, pd0 in (([0.3, -0.2, math.pi], [0, 0, 0]), ([1.0, 0.4, 0.8], [2.0, -1.0, 3.0])):
        q, v = rotary.to_model(p0, pd0)
        expected = 0.5 * J * pd0[2] ** 2 + p["m3"] * p["g"] * p["l3"] * (math.cos(p0[2]) - 1)
        assert E(q, v) == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_collocated_pfl_gives_the_commanded_arm_accelerations(rotary):
    """u from the KKT solve, fed to the plant's ABA, reproduces B^T a = alpha."""
    plant = rotary.plant()
    pfl = control.CollocatedPFL(plant)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, v = rotary.to_model(rng.uniform(-3, 3, 3), rng.uniform(-2, 2, 3))
        alpha = rng.uniform(-30, 30, 2)
        a, u = pfl.solve(q, v, alpha)
        a_plant = plant.acceleration(q, v, u)
        np.testing.assert_allclose(plant.B.T @ a_plant, alpha, rtol=1e-10)
        np.testing.assert_allclose(a_plant, a, rtol=1e-10, atol=1e-10)


def test_swing_up_pumps_energy_towards_the_target(rotary):
    """Åström-Furuta: the commanded accelerations change dE/dt in the sign of E0 - E (computed
    from the plant's ABA, not from the law's own sensitivity)."""
    plant = rotary.plant()
    q_up, _ = rotary.to_model([0, 0, 0])
    law = control.EnergySwingUp(plant, "joint3", q_up, accel_limits=1.0, gain=1e4, limits=10.0)
    pfl, E = law.pfl, law.energy
    idx = E.index
    M = pin.crba(rotary.model, rotary.model.createData(), q_up)[idx, idx]  # constant for this joint
    rng = np.random.default_rng(3)
    for target in (0.0, -0.5):  # below the target (pump) and above it (brake)
        law.E0 = target
        for _ in range(10):
            q, v = rotary.to_model(rng.uniform(-3, 3, 3), rng.uniform(-2, 2, 3))
            u = law(0.0, q, v)
            _, u0 = pfl.solve(q, v, np.zeros(2))
            dEdt_gain = M * v[idx] * (plant.acceleration(q, v, u)[idx] - plant.acceleration(q, v, u0)[idx])
            assert np.sign(dEdt_gain) == np.sign(target - E(q, v)) or abs(dEdt_gain) < 1e-12


# --------------------------------------------------------- swing-up and balance -----------------

def settle_time(t, angle, tol=ANGLE_TOL):
    return control_metrics.settle_time(t, angle, tol)


def test_settle_time_definition():
    t = np.arange(6.0)
    assert settle_time(t, [1, 1, 0.01, 1, 0.0, 0.0]) == 4.0   # after the last excursion
    assert settle_time(t, np.zeros(6)) == 0.0
    assert settle_time(t, [0, 0, 0, 0, 0, 1]) is None          # out of the band at the end


def pendulum_angle(mech, q):
    """Angle from upright in (-pi, pi] (continuous joint, so no unwrapping)."""
    return np.array([mech.from_model(qq)[0][2] for qq in q])


SWING_UP_BY = 4.0   # [s] from hanging at rest (measured 2.39 s with the defaults)


def test_swing_up_and_balance_from_hanging(rotary):
    """The scenario with its defaults: hanging at rest -> |q3| < 0.05 rad by 4 s and held to 10 s,
    through the push at 5 s; torques within the paper's 0.15 / 0.13 N m."""
    traj = lz.run_scenario(rotary, "swing_up_and_balance")
    angle = pendulum_angle(rotary, traj.q)
    t_settle = settle_time(traj.t, angle)
    peak = np.max(np.abs(traj.u), axis=0)
    print(f"swing-up from hanging: settled at {t_settle} s; peak |u| = {peak} N m; "
          f"max |q3| after the push at 5 s: {np.max(np.abs(angle[traj.t >= 5])):.4f} rad")
    assert t_settle is not None and t_settle <= SWING_UP_BY
    assert traj.t[-1] - t_settle >= 5.0
    assert np.all(peak <= np.array(TORQUES) + 1e-15)
    assert np.max(np.abs(angle[traj.t >= 5.0])) > 0.01  # the push did move the pendulum
    # energy bookkeeping holds with the controller and the push (RK4 at 1 ms: ~1e-7 J measured)
    dE = traj.energy - traj.energy[0]
    assert np.abs(dE - traj.work()).max() < 1e-5 * np.abs(dE).max()
    assert traj.work_external[-1] != 0.0  # the push's work is booked as external work


def test_swing_up_and_balance_from_random_starts(rotary):
    """20 seeded random starts (q1 ~ U(-pi, pi), q2 ~ U(-0.5, 0.5), q3 ~ U(-pi, pi), each velocity
    ~ U(-1, 1) rad/s), no push, RK4 at 2 ms, 500 Hz control, 12 s: settled within 9 s and held to
    the end (>= 3 s), torques within limits. Required: all 20. Most settle in 1-4 s; a start whose
    first catch fails falls back to the swing-up (release at 0.6 rad) and settles later (one of
    these 20 at ~7.4 s), which is why the bound is 9 s, not 4 s."""
    rng = np.random.default_rng(20261213)
    passed, times, recatches = 0, [], 0
    for _ in range(20):
        p0 = [rng.uniform(-np.pi, np.pi), rng.uniform(-0.5, 0.5), rng.uniform(-np.pi, np.pi)]
        pd0 = list(rng.uniform(-1.0, 1.0, 3))
        sc = swing_up_and_balance_scenario(rotary, p0=p0, pd0=pd0, push_torque=0.0, dt=2e-3, t_final=12.0)
        q0, v0 = rotary.to_model(sc.p0, sc.pd0)
        res = simulate(rotary.plant(), q0, v0, sc.t_final, sc.inputs, dt=sc.dt)
        t_settle = settle_time(res["t"], pendulum_angle(rotary, res["q"]))
        within = np.all(np.abs(res["u"]) <= np.array(TORQUES) + 1e-15)
        ok = t_settle is not None and t_settle <= 9.0 and within
        passed += ok
        times.append(t_settle)
        recatches += len(sc.inputs.controller.switch_times) > 1
    print(f"random starts: {passed}/20 passed; {recatches} needed more than one catch; settle times [s]: "
          f"{[None if t is None else round(float(t), 2) for t in times]}")
    assert passed == 20


def test_scenario_options_are_honoured(rotary):
    sc = swing_up_and_balance_scenario(rotary, torque_limits=(0.12, 0.1), rate=250.0, t_final=6.0,
                                       push_torque=0.0, dt=2e-3)
    assert sc.inputs.period == pytest.approx(1 / 250.0)
    q0, v0 = rotary.to_model(sc.p0, sc.pd0)
    res = simulate(rotary.plant(), q0, v0, sc.t_final, sc.inputs, dt=sc.dt)
    peak = np.max(np.abs(res["u"]), axis=0)
    assert np.all(peak <= np.array([0.12, 0.1]) + 1e-15) and np.any(peak > 0.09)  # the limits bind
    # held input: constant within every 4 ms control period (2 samples of 2 ms), and it does change
    u = res["u"][: (len(res["u"]) // 2) * 2].reshape(-1, 2, 2)
    np.testing.assert_array_equal(u[:, 0], u[:, 1])
    assert np.any(np.abs(np.diff(u[:, 0], axis=0)) > 0)


# --------------------------------------------------------------------------- PID ----------------

def slider(m=2.0, b=0.5):
    """A mass m [kg] on a prismatic joint with viscous damping b [N s/m]: m x'' = u - b x'."""
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "slider")
    model.appendBodyToJoint(jid, pin.Inertia(m, np.zeros(3), np.eye(3) * 1e-3), pin.SE3.Identity())
    model.damping = np.array([b])
    return model


def test_pid_matches_the_exact_sampled_closed_loop():
    """PI velocity loop on m v' = -b v + u under a 10 ms hold. Over one period the plant maps
    v_k -> phi v_k + gamma u_k exactly (phi = exp(-b T/m), gamma = (1 - phi)/b); the PI law of
    pid.py (integral by forward Euler) then gives a recursion computed here by hand. The RK4
    simulation (1 ms steps) must follow it to integration error (~1e-10)."""
    m, b, kp, ki, r, T = 2.0, 0.5, 3.0, 4.0, 1.5, 0.01
    model = slider(m, b)
    loop = control.PIDLoop(control.PID(kp, ki, anti_windup="none"),
                           control.pid.JointError(model, "slider", setpoint=r, quantity="velocity"))
    res = simulate(Plant(model), pin.neutral(model), np.zeros(1), 8.0, ZeroOrderHold(loop, T), dt=1e-3)
    phi, gamma = math.exp(-b * T / m), (1 - math.exp(-b * T / m)) / b
    v, integral, expected = 0.0, 0.0, [0.0]
    for _ in range(800):
        u = kp * (r - v) + integral
        integral += T * ki * (r - v)
        v = phi * v + gamma * u
        expected.append(v)
    sampled = res["v"][::10, 0]
    np.testing.assert_allclose(sampled, expected, rtol=0, atol=1e-9)
    # integral action removes the steady-state error: the error decays as exp(-(b + kp) t / 2m) = e^-7 by 8 s
    assert abs(sampled[-1] - r) < 5e-3


def test_p_loop_steady_state_by_hand():
    """P only: v_ss = kp r / (b + kp) for the sampled loop too (fixed point of the recursion)."""
    m, b, kp, r = 1.0, 0.8, 5.0, 2.0
    model = slider(m, b)
    loop = control.PIDLoop(control.PID(kp), control.pid.JointError(model, "slider", r, quantity="velocity"))
    res = simulate(Plant(model), pin.neutral(model), np.zeros(1), 5.0, ZeroOrderHold(loop, 0.002), dt=1e-3)
    assert res["v"][-1, 0] == pytest.approx(kp * r / (b + kp), rel=1e-9)


def test_back_calculation_integral_fixed_point():
    """Saturated output, constant error e: I' = ki e + (umax - kp e - I)/Tt has the fixed point
    I* = umax - kp e + Tt ki e (bounded), which the discrete law reaches as (1 - h/Tt)^k -> 0."""
    kp, ki, umax, e, h = 2.0, 5.0, 1.0, 3.0, 0.01
    pid = control.PID(kp, ki, limits=umax, anti_windup="back_calculation")
    Tt = kp / ki  # the documented default for a PI: Ti
    for k in range(2000):
        u = pid.step(k * h, e)
    assert u[0] == umax
    assert pid.integral[0] == pytest.approx(umax - kp * e + Tt * ki * e, rel=1e-9)


def test_clamping_freezes_the_integral_and_none_winds_up():
    kp, ki, umax, h = 0.1, 2.0, 1.0, 0.01
    e = 1.0   # kp e = 0.1 < umax: saturation comes from the integral
    clamped = control.PID(kp, ki, limits=umax, anti_windup="clamping")
    free = control.PID(kp, ki, limits=umax, anti_windup="none")
    for k in range(1000):
        clamped.step(k * h, e)
        free.step(k * h, e)
    # clamping stops integrating in the step after w first exceeds umax: I <= umax - kp e + h ki e
    assert clamped.integral[0] <= umax - kp * e + h * ki * e + 1e-12
    assert clamped.integral[0] >= umax - kp * e - 1e-12
    assert free.integral[0] == pytest.approx(ki * e * 999 * h, rel=1e-12)  # ki e t, unbounded


def test_anti_windup_shortens_the_overshoot_after_saturation():
    """Position PID on the slider with a force limit: without anti-windup the integral built up
    while saturated makes the mass overshoot far more."""
    model = slider(1.0, 0.1)
    overshoot = {}
    for scheme in ("none", "back_calculation", "clamping"):
        pid = control.PID(20.0, 20.0, 5.0, limits=2.0, anti_windup=scheme)
        loop = control.PIDLoop(pid, control.pid.JointError(model, "slider", setpoint=1.0))
        res = simulate(Plant(model), pin.neutral(model), np.zeros(1), 8.0, ZeroOrderHold(loop, 0.005), dt=5e-3)
        overshoot[scheme] = float(np.max(res["q"][:, 0]) - 1.0)
        assert np.all(np.abs(res["u"]) <= 2.0 + 1e-15)
    print(f"overshoot with limit 2 N: {overshoot}")
    assert overshoot["back_calculation"] < 0.5 * overshoot["none"]
    assert overshoot["clamping"] < 0.5 * overshoot["none"]


def test_pid_refuses_time_going_backwards():
    pid = control.PID(1.0, 1.0)
    pid.step(1.0, 0.5)
    with pytest.raises(ZooError, match="reset"):
        pid.step(0.5, 0.5)


# --------------------------------------------------------------------- bad input ----------------

@pytest.fixture(scope="module")
def upright(rotary):
    return control.linearize_mechanism(rotary, "upright")


@pytest.mark.parametrize("Q,R,pattern", [
    (np.ones((6, 5)), np.eye(2), "square"),
    (np.eye(5), np.eye(2), "5 x 5; expected 6 x 6"),
    (np.eye(6), np.eye(3), "R is 3 x 3; expected 2 x 2"),
    (np.triu(np.ones((6, 6))), np.eye(2), "not symmetric"),
    (-np.eye(6), np.eye(2), "positive semidefinite"),
    (np.eye(6), np.diag([1.0, 0.0]), "R must be positive definite"),
    (np.eye(6), np.diag([1.0, -2.0]), "R must be positive definite"),
    (np.eye(6), [[np.nan, 0], [0, 1]], "non-finite"),
])
def test_bad_weights(upright, Q, R, pattern):
    with pytest.raises(ZooError, match=pattern):
        control.lqr(upright, Q, R)


def test_unknown_equilibrium_lists_the_allowed(rotary):
    with pytest.raises(UnknownNameError, match="unknown equilibrium of rotary_pendulum 'sideways'; "
                                               "allowed: hanging, upright"):
        control.linearize_mechanism(rotary, "sideways")


@pytest.mark.parametrize("limits", [(0.15, 0.0), (-0.1, 0.13), (0.15, float("nan")), (0.1, 0.1, 0.1)])
def test_bad_torque_limits(rotary, limits):
    with pytest.raises(ZooError, match="limit"):
        swing_up_and_balance_scenario(rotary, torque_limits=limits)


def test_bad_rate_and_pid_options(rotary):
    with pytest.raises(ZooError, match="rate"):
        swing_up_and_balance_scenario(rotary, rate=0.0)
    with pytest.raises(UnknownNameError, match="anti-windup"):
        control.PID(1.0, 1.0, anti_windup="integrator_reset")
    with pytest.raises(ZooError, match="limit"):
        control.PID(1.0, 1.0, limits=-1.0)


def test_cli_linearize(capsys):
    assert main(["linearize", "rotary_pendulum", "--at", "upright"]) == 0
    out = capsys.readouterr().out
    assert "controllability rank 6 of 6" in out and "1 unstable, 2 at zero" in out
    assert main(["linearize", "rotary_pendulum", "--at", "sideways"]) == 2
    err = capsys.readouterr().err
    assert "unknown equilibrium of rotary_pendulum 'sideways'; allowed: hanging, upright" in err
    assert err.count("\n") == 1
