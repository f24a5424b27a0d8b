"""Foundation checks on the rotary pendulum: model, dynamics identities, conservation, balance.
(The committed URDF, xacro defaults and model card are checked by tests/test_zoo_conformance.py.)"""
import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo import dynamics
from lagrangian_zoo.simulate import simulate

# Table 1 of the paper (shared/seeds/003_ca2ebd83a38c0c12.txt), typed from the paper, not the code.
TABLE1 = dict(g=9.81, b1=0.0002, b2=0.00017, b3=0.00027, L1=0.1318, L2=0.09312, L3=0.49,
              m1=0.059, m2=0.03946, m3=0.041, J1=1.076e-4, J2=3.0381e-5, J3=9.9561e-4)


def test_defaults_are_table1(rotary):
    for k, v in TABLE1.items():
        assert rotary.params[k] == v, k
    for short, full in (("l1", "L1"), ("l2", "L2"), ("l3", "L3")):
        assert rotary.params[short] == TABLE1[full] / 2
    masses = [rotary.model.inertias[rotary.model.getJointId(j)].mass for j in ("joint1", "joint2", "joint3")]
    np.testing.assert_allclose(masses, [TABLE1["m1"], TABLE1["m2"], TABLE1["m3"]], rtol=0, atol=0)
    np.testing.assert_allclose(rotary.model.damping, [TABLE1["b1"], TABLE1["b2"], TABLE1["b3"]], rtol=0, atol=0)
    np.testing.assert_allclose(rotary.model.gravity.linear, [0, 0, -9.81], rtol=0, atol=0)


def test_override_reaches_model_and_derived_defaults_follow():
    mech = lz.load("rotary_pendulum", m3=0.05, L3=0.4)
    pend = mech.model.inertias[mech.model.getJointId("joint3")]
    assert pend.mass == 0.05
    assert pend.lever[2] == pytest.approx(0.2, abs=1e-15)  # l3 = L3/2 when only L3 is set


def test_model_dimensions(rotary):
    # continuous joints: (cos, sin) per joint
    assert (rotary.model.nq, rotary.model.nv) == (6, 3)
    assert rotary.joint_names == ["joint1", "joint2", "joint3"]


def test_aba_inverts_rnea_and_crba_spd(rotary):
    model, data = rotary.model, rotary.data
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = pin.randomConfiguration(model)
        v = rng.normal(size=model.nv) * 3
        a = rng.normal(size=model.nv) * 10
        tau = pin.rnea(model, data, q, v, a)
        # round-off: ABA and RNEA are O(n) sweeps; the mass matrix condition number here ~1e2,
        # so 1e-10 relative to |a| is a round-off bound with margin
        np.testing.assert_allclose(pin.aba(model, data, q, v, tau), a, rtol=0, atol=1e-10 * max(1, np.abs(a).max()))
        M = dynamics.mass_matrix(model, data, q)
        assert np.abs(M - M.T).max() == 0.0
        assert np.linalg.eigvalsh(M).min() > 0


def test_pinocchio_aba_ignores_urdf_damping_so_we_apply_it(rotary):
    """The trap the brief names: same state, ABA without friction equals ABA of a model with no
    damping at all; the plant's acceleration differs by M^-1 (-b v)."""
    q, v = rotary.to_model([0.3, -0.2, 0.1], [1.0, -2.0, 3.0])
    u = np.zeros(2)
    a_plain = pin.aba(rotary.model, rotary.data, q, v, np.zeros(3))
    a_plant = rotary.plant(friction=True).acceleration(q, v, u)
    M = dynamics.mass_matrix(rotary.model, rotary.data, q)
    np.testing.assert_allclose(M @ (a_plant - a_plain), -rotary.model.damping * v, rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("integrator,tol", [("adaptive", 1e-8), ("rk4", 1e-6)])
def test_passive_energy_conserved(rotary, integrator, tol):
    traj = lz.run_scenario(rotary, "passive", integrator=integrator)
    assert traj.t[-1] == pytest.approx(5.0)
    drift = np.abs(traj.energy - traj.energy[0]).max() / abs(traj.energy[0])
    assert drift < tol, drift
    # the pendulum really moved (not a trivially conserved rest state)
    assert np.ptp(traj.p[:, 2]) > 0.5


def test_energy_balance_with_damping_and_inputs(torque_test):
    """E(t) - E(0) = int u.B^T v dt + int tau_friction.v dt along the whole trajectory.

    The work integrals are quadratures carried by the integrator; E is recomputed from the state by
    Pinocchio. RK4 at 1 ms has local error ~dt^5 |f^(5)|; the measured mismatch is ~1e-7 J on a
    1.6 J change, so 1e-6 relative to max|E - E0| bounds it with margin.
    """
    tr = torque_test
    dE = tr.energy - tr.energy[0]
    W = tr.work_input + tr.work_friction
    assert np.abs(dE - W).max() < 1e-6 * np.abs(dE).max()
    assert tr.work_friction[-1] < 0  # damping dissipates
    # input work independently by quadrature of the recorded inputs, within each constant segment
    p_in = np.einsum("ij,ij->i", tr.tau, tr.v)
    seg1 = tr.t <= 1.0 - 1e-9
    w1 = np.trapezoid(p_in[seg1], tr.t[seg1])
    assert w1 == pytest.approx(tr.work_input[np.searchsorted(tr.t, tr.t[seg1][-1])], rel=1e-5)


def test_torque_test_schedule_and_result(torque_test):
    tr = torque_test
    i05, i15 = np.searchsorted(tr.t, 0.5), np.searchsorted(tr.t, 1.5)
    np.testing.assert_array_equal(tr.u[i05], [0.15, 0.0])
    np.testing.assert_array_equal(tr.u[i15], [0.0, 0.13])
    # the pendulum starts upright at rest and must fall (it is pushed off its unstable equilibrium)
    assert tr.p[0, 2] == 0.0
    # falls to the side that the arms' reaction tilts it towards (negative q3 with this convention)
    assert tr.p[:, 2].max() <= 1e-12 and tr.p[:, 2].min() < -2.0


def test_rk4_and_adaptive_agree(rotary):
    """Two independent integrators on the damped, driven test agree (RK4 global error O(dt^4))."""
    a = lz.run_scenario(rotary, "paper_torque_test", integrator="rk4", dt=5e-4)
    b = lz.run_scenario(rotary, "paper_torque_test", integrator="adaptive", dt=5e-4)
    np.testing.assert_allclose(a.p, b.p, atol=1e-6)


def test_simulate_accepts_controller_callback(rotary):
    from lagrangian_zoo.inputs import Continuous

    plant = rotary.plant()
    q0, v0 = rotary.to_model([0, 0, np.pi], [0, 0, 0])
    law = Continuous(lambda t, q, v: -0.01 * v[:2])  # damping injection on the arms
    out = simulate(plant, q0, v0, 0.2, inputs=law, dt=1e-3)
    np.testing.assert_allclose(out["u"], -0.01 * out["v"][:, :2], atol=1e-15)


def test_torque_test_matches_paper_magnitude(torque_test):
    """Paper, section 4: the pendulum reaches 'a radian angle of about 1.57'. Here it is held out near
    the horizontal by the spinning arms: over 1-2 s |q3| stays within 0.27 rad of pi/2 (measured
    -1.82 to -1.31 rad), while hanging straight down would be pi."""
    tr = torque_test
    late = (tr.t >= 1.0) & (tr.t <= 2.0)
    assert np.abs(np.abs(tr.p[late, 2]) - np.pi / 2).max() < 0.27


def test_plant_friction_is_the_dynamics_law():
    """Plant.friction_force and dynamics.joint_friction are one law: both must give the same force."""
    mech = lz.load("rotary_pendulum")
    mech.model.friction[:] = [0.01, 0.0, 0.02]  # Coulomb on, to exercise both branches
    v = np.array([0.3, -2e-4, -5.0])
    np.testing.assert_array_equal(mech.plant().friction_force(v), dynamics.joint_friction(mech.model, v))

