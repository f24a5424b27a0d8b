"""Velocity constraints A(q) v = 0 (lagrangian_zoo.constraints, Plant) on a knife-edge skate, the
Chaplygin sleigh (tests/models/skate.urdf, skate_body.urdf), and on the free-flyer toy model.

Hand derivation (the classical Chaplygin sleigh): blade at the yaw axis, no lateral velocity; the
centre of mass a ahead of it; mass m, inertia I_c about the centre of mass. With u the forward
speed of the blade and w the yaw rate, the COM velocity in the body frame is (u, a w); Newton in
the rotating body frame, m (u' - a w^2, a w' + u w) = (0, F) with F the lateral blade force, and
Euler about the COM, I_c w' = -a F, give
    m (u' - a w^2) = 0,     (I_c + m a^2) w' = -m a u w,
and x' = u cos(th), y' = u sin(th), th' = w. T = m u^2 / 2 + (I_c + m a^2) w^2 / 2 is conserved.
"""
import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import _generic_models as G
from lagrangian_zoo import dynamics
from lagrangian_zoo.constraints import FunctionConstraint, LinearVelocityConstraint, constrained_acceleration
from lagrangian_zoo.errors import StateError
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

M_SLEIGH, A_COM, I_COM = 1.0, 0.15, 0.01  # tests/models/skate.urdf


def knife_edge_matrix(model, q):
    """No lateral velocity of the blade: -sin(th) x' + cos(th) y' = 0 (q = (x, y, th))."""
    return np.array([[-np.sin(q[2]), np.cos(q[2]), 0.0]])


def knife_edge_drift(model, q, v):
    """Adot v = -th' (cos(th) x' + sin(th) y')."""
    return np.array([-v[2] * (np.cos(q[2]) * v[0] + np.sin(q[2]) * v[1])])


def skate_plant(**kwargs):
    return Plant(G.skate(), friction=False,
                 constraints=[FunctionConstraint(knife_edge_matrix, drift_fn=knife_edge_drift)], **kwargs)


def nullspace_acceleration(M, rhs, A, drift):
    """Projected (reduced) dynamics, independent of the KKT solve: a = a_p + N s with N an
    orthonormal null-space basis of A (scipy), a_p the minimum-norm solution of A a = -drift, and
    N^T (M a - rhs) = 0 (d'Alembert: constraint forces do no work on admissible motions)."""
    N = scipy.linalg.null_space(A)
    a_p = np.linalg.lstsq(A, -drift, rcond=None)[0]
    s = np.linalg.solve(N.T @ M @ N, N.T @ (rhs - M @ a_p))
    return a_p + N @ s


def _random_admissible(plant, rng, q):
    return plant.project_velocity(q, rng.normal(size=plant.nv) * 2)


@pytest.mark.parametrize("case", ["skate", "free_flyer"])
def test_kkt_equals_nullspace_projected_dynamics(case):
    """At 30 random states with random forces: Plant.acceleration (KKT) = the projected dynamics,
    A a = -Adot v, and M a = tau - h + A^T lam. Round-off: the KKT matrix of these models has
    condition ~1e3, so 1e-10 relative to |a| is a round-off bound."""
    rng = np.random.default_rng(11)
    if case == "skate":
        plant = skate_plant(B=np.eye(3))
    else:  # two constant couplings of the free-flyer's velocities (e.g. gears, a locked rolling contact)
        model = G.free_flyer()
        plant = Plant(model, friction=True, constraints=[LinearVelocityConstraint(rng.normal(size=(2, model.nv)))])
    model, data = plant.model, plant.model.createData()
    for _ in range(30):
        q = G.random_configuration(model, rng)
        v = _random_admissible(plant, rng, q)
        u = rng.normal(size=plant.nu)
        A = plant.constraint_matrix(q)
        drift = np.concatenate([c.drift(model, data, q, v) for c in plant.constraints])
        M = dynamics.mass_matrix(model, data, q)
        tau = plant.B @ u + plant.friction_force(v)
        rhs = tau - dynamics.nonlinear_effects(model, data, q, v)
        a = plant.acceleration(q, v, u)
        scale = max(1.0, np.abs(a).max())
        np.testing.assert_allclose(a, nullspace_acceleration(M, rhs, A, drift), rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(A @ a, -drift, rtol=0, atol=1e-10 * scale)
        a2, lam = constrained_acceleration(M, rhs, A, drift)
        np.testing.assert_allclose(M @ a2 - rhs, A.T @ lam, rtol=0, atol=1e-10 * max(1.0, np.abs(rhs).max()))


def test_finite_difference_drift_matches_analytic():
    """FunctionConstraint's central-difference Adot v (step 1e-6: error ~1e-12 h^2-terms and
    eps/h ~ 1e-10 round-off) against the analytic drift."""
    model = G.skate()
    fd = FunctionConstraint(knife_edge_matrix).bind(model)
    rng = np.random.default_rng(2)
    for _ in range(20):
        q, v = rng.normal(size=3), rng.normal(size=3) * 3
        np.testing.assert_allclose(fd.drift(model, None, q, v), knife_edge_drift(model, q, v), rtol=0, atol=1e-8)


def _hand_sleigh(state0, t):
    """The hand-derived Chaplygin sleigh equations, integrated by scipy (rtol 1e-12)."""
    def f(_, s):
        x, y, th, u, w = s
        w_dot = -M_SLEIGH * A_COM * u * w / (I_COM + M_SLEIGH * A_COM**2)
        return [u * np.cos(th), u * np.sin(th), w, A_COM * w**2, w_dot]
    sol = scipy.integrate.solve_ivp(f, (t[0], t[-1]), state0, method="DOP853", t_eval=t, rtol=1e-12, atol=1e-12)
    return sol.y.T


@pytest.mark.parametrize("integrator", ["rk4", "adaptive"])
def test_chaplygin_sleigh_matches_hand_equations(integrator):
    """3 s from th0 = 0.3 rad, u0 = 0.5 m/s, w0 = 4 rad/s: the skate (prismatic x, y + yaw, KKT)
    follows the hand equations (max error measured 1e-11 RK4, 1e-10 adaptive); the constraint
    stays satisfied (|A v| measured 3e-12 RK4, 1.2e-11 adaptive; bound 1e-9: there is no
    stabilisation, so this is the integrator's error only); energy is conserved (constraint forces
    do no work; measured 3e-12 / 3e-11 relative) and equals the hand value T0 = 0.385 J."""
    plant = skate_plant()
    th0, u0, w0 = 0.3, 0.5, 4.0
    q0 = np.array([0.1, -0.2, th0])
    v0 = np.array([u0 * np.cos(th0), u0 * np.sin(th0), w0])
    out = simulate(plant, q0, v0, 3.0, dt=1e-3, integrator=integrator)
    q, v = out["q"], out["v"]
    u = np.cos(q[:, 2]) * v[:, 0] + np.sin(q[:, 2]) * v[:, 1]
    hand = _hand_sleigh([*q0, u0, w0], out["t"])
    # the sleigh really turns and speeds up: w decays, u grows (T is traded from yaw to forward motion)
    assert hand[-1, 4] < 0.2 * w0 and hand[-1, 3] > 1.5 * u0
    # RK4 global error O(dt^4), the adaptive one at its rtol 1e-10: 1e-9 bounds both
    np.testing.assert_allclose(np.column_stack([q, u, v[:, 2]]), hand, rtol=0, atol=1e-9)
    residual = np.abs(v[:, 1] * np.cos(q[:, 2]) - v[:, 0] * np.sin(q[:, 2])).max()
    assert residual < 1e-9, residual
    T0 = 0.5 * M_SLEIGH * u0**2 + 0.5 * (I_COM + M_SLEIGH * A_COM**2) * w0**2
    E = out["energy"] - dynamics.potential_energy(plant.model, plant.data, q0)  # V constant on the plane
    np.testing.assert_allclose(E, T0, rtol=1e-9)
    assert out["work_friction"][-1] == 0.0


def test_planar_root_knife_edge_matches_prismatic_chain():
    """The same sleigh on a planar root joint (nq = 4, nv = 3, body-frame velocity): the knife edge
    is the constant row w_lateral = 0. Its world trajectory (x, y, th) equals the chain model's:
    the chart path of simulate/ and the constraint machinery agree across parametrisations."""
    model = G.skate_planar()
    plant = Plant(model, friction=False, constraints=[LinearVelocityConstraint([[0.0, 1.0, 0.0]])])
    th0, u0, w0 = 0.3, 0.5, 4.0
    q0 = np.array([0.1, -0.2, np.cos(th0), np.sin(th0)])
    out = simulate(plant, q0, np.array([u0, 0.0, w0]), 3.0, dt=1e-3, integrator="adaptive")
    th = np.unwrap(np.arctan2(out["q"][:, 3], out["q"][:, 2]))
    hand = _hand_sleigh([0.1, -0.2, th0, u0, w0], out["t"])
    np.testing.assert_allclose(np.column_stack([out["q"][:, :2], th, out["v"][:, 0], out["v"][:, 2]]), hand,
                               rtol=0, atol=1e-9)
    assert np.abs(out["v"][:, 1]).max() < 1e-9
    assert np.abs(np.hypot(out["q"][:, 2], out["q"][:, 3]) - 1).max() < 1e-14


def test_project_velocity_is_the_kinetic_metric_projection():
    """project_velocity = N (N^T M N)^-1 N^T M v (null-space form) and satisfies A v = 0."""
    plant = skate_plant()
    rng = np.random.default_rng(4)
    for _ in range(10):
        q, v = rng.normal(size=3), rng.normal(size=3)
        M = dynamics.mass_matrix(plant.model, plant.data, q)
        N = scipy.linalg.null_space(plant.constraint_matrix(q))
        vp = plant.project_velocity(q, v)
        np.testing.assert_allclose(vp, N @ np.linalg.solve(N.T @ M @ N, N.T @ M @ v), rtol=0, atol=1e-12)
        assert abs(plant.constraint_matrix(q) @ vp)[0] < 1e-14


def test_simulate_rejects_initial_velocity_violating_constraints():
    plant = skate_plant()
    q0 = np.array([0.0, 0.0, 0.0])
    with pytest.raises(StateError, match="violates the plant's velocity constraints"):
        simulate(plant, q0, np.array([0.0, 0.3, 0.0]), 0.1)  # sideways on a knife edge
    out = simulate(plant, q0, plant.project_velocity(q0, np.array([0.5, 0.3, 1.0])), 0.1)
    assert out["t"][-1] == pytest.approx(0.1)
