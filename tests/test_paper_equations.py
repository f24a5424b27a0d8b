"""Trajectory-level cross-check: the paper's own (typo-corrected) equations of motion, derived by
sympy without Pinocchio and integrated by a plain RK4 written here, reproduce the simulator's run of
the URDF variant that makes the paper's assumptions. Two independent routes to the same motion."""
import numpy as np
import pytest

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


def test_twip_paper_equations_are_the_slides_planar_split():
    """twip (issue 19: paper_equations raised ZooError): the slides' first-order system, corrected,
    against Pinocchio's KKT accelerations of the variant with the slides' energies and motors
    (slides_yaw): the sagittal rows (v', alpha'') at omega = 0, every row at alpha = 0 (where the
    slides' planar split is exact); 1e-9 relative (solves of 3 x 3 and KKT systems)."""
    from lagrangian_zoo.mechanisms.twip import model as twip_model
    mech = lz.load("twip", variant="slides_yaw")
    f = paper_equations(mech)
    plant = mech.plant(friction=False)
    pitch = mech.model.joints[mech.model.getJointId("pitch")].idx_v
    r = mech.params["r"]
    rng = np.random.default_rng(0)
    for k in range(6):
        straight = k % 2 == 0
        p, pd = twip_model.paper_state(mech, x=rng.uniform(-1, 1), theta=rng.uniform(-3, 3),
                                 alpha=rng.uniform(-0.8, 0.8) if straight else 0.0, v=rng.uniform(-1, 1),
                                 omega=0.0 if straight else rng.uniform(-2, 2), alpha_dot=rng.uniform(-2, 2))
        u = rng.uniform(-0.3, 0.3, 2)
        q, v = mech.to_model(p, pd)
        a = plant.acceleration(q, v, u)
        g = f(p, pd, u)
        ours = np.array([(g[3] + g[4]) * r / 2, g[2], g[5]])   # v', omega', alpha''
        ref = np.array([a[0], a[2], a[pitch]])                  # planar root: body-frame v', yaw rate'
        rows = [0, 2] if straight else [0, 1, 2]
        np.testing.assert_allclose(ours[rows], ref[rows], rtol=1e-9, atol=1e-9 * np.abs(ref).max())
        # and the kinematics of the paper coordinates: x'' = v' cos(theta) - v omega sin(theta)
        th, vv, w = p[2], pd[0] * np.cos(p[2]) + pd[1] * np.sin(p[2]), pd[2]
        assert g[0] == pytest.approx((g[3] + g[4]) * r / 2 * np.cos(th) - vv * w * np.sin(th), rel=1e-12, abs=1e-12)


def test_twip_extender_paper_equations_are_the_paper_variant():
    """twip_extender (issue 19: paper_equations raised ZooError): eqs. 40-44 corrected with eq. 25's
    forces as printed (Q3 = 0) against Pinocchio's KKT accelerations of the variant `paper` (every
    stator on the level chassis) with the chassis's inertia removed (the paper's energy has none),
    friction off; 1e-9 relative."""
    import pinocchio as pin

    from lagrangian_zoo.plant import Plant
    mech = lz.load("twip_extender", variant="paper")
    f = paper_equations(mech)
    model = pin.Model(mech.model)
    model.inertias[model.getJointId("root_joint")] = pin.Inertia.Zero()
    plant = Plant(model, B=mech.input_matrix(), friction=False,
                  constraints=mech.spec.plant_extras(mech)["constraints"])
    J = mech.coordinates.jacobian(mech.model)     # constant: a = J p''
    rng = np.random.default_rng(1)
    for _ in range(4):
        p = np.array([*rng.uniform(-3, 3, 2), *rng.uniform(-0.6, 0.6, 2), rng.uniform(0.0, 0.2)])
        pd, u = rng.uniform(-1, 1, 5), rng.uniform(-3, 3, 4)
        q, v = mech.to_model(p, pd)
        a = plant.acceleration(q, v, u)
        ref = np.linalg.lstsq(J, a, rcond=None)[0]
        np.testing.assert_allclose(J @ ref, a, atol=1e-9 * np.abs(a).max())
        np.testing.assert_allclose(f(p, pd, u), ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_walking_leg_paper_equations_with_a_prescribed_body():
    """walking_leg: the paper's Newton-Euler equations (eqs. 5-8, eq. 6 corrected) assume the body's
    motion is prescribed; the leg's accelerations against Pinocchio's joint-space dynamics written
    here: M_ll a_l = tau - h_l - M_lb a_b (crba, nonLinearEffects on the free-flyer model, the foot
    spring -k4 (q4 - q40) on the foot row, no ground force, friction off), at random states, body
    rates and body accelerations; 1e-9 relative (4 x 4 solves)."""
    import pinocchio as pin
    mech = lz.load("walking_leg")
    f = paper_equations(mech)
    model, data = mech.model, mech.model.createData()
    co, k4, q40 = mech.coordinates, mech.params["k4"], mech.params["q40"]
    rng = np.random.default_rng(3)
    for _ in range(4):
        p = np.concatenate([rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.5, 0.5, 3), rng.uniform(-1, 1, 4)])
        pd, body_acc, u = rng.uniform(-1, 1, 10), rng.uniform(-1, 1, 6), rng.uniform(-0.5, 0.5, 3)
        g = f(p, pd, u, body_acc=body_acc)
        np.testing.assert_array_equal(g[:6], body_acc)
        q, v = co.to_model(model, p, pd)
        # the body's model acceleration for the prescribed paper one: the leg's part set to zero first
        a_b = co.acceleration_to_model(model, p, pd, np.concatenate([body_acc, np.zeros(4)]))[:6]
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(model, data, q, v)
        tau = np.array([*u, -k4 * (p[9] - q40)])
        a_l = np.linalg.solve(M[6:, 6:], tau - h[6:] - M[6:, :6] @ a_b)
        # leg joints: paper q1..q4 are the joint angles (joint rates and accelerations coincide)
        np.testing.assert_allclose(g[6:], a_l, rtol=1e-9, atol=1e-9 * np.abs(a_l).max())


# the variant whose assumptions each paper's equations make (the independent values are the tests above)
PAPER_VARIANTS = {"rotary_pendulum": "paper_assumptions", "twip": "slides_yaw", "twip_extender": "paper",
                  "walking_leg": "consistent"}


@pytest.mark.parametrize("name", sorted(lz.list_mechanisms()) if hasattr(lz, "list_mechanisms") else
                         ["rail_vehicle", "rotary_pendulum", "twip", "twip_extender", "walking_leg"])
def test_paper_equations_on_every_mechanism(name):
    """README: paper_equations for every mechanism. Where the paper prints its equations they give
    finite accelerations, one per paper coordinate (their values are checked against Pinocchio above);
    rail_vehicle's paper prints none: one ZooError saying so."""
    from lagrangian_zoo.errors import ZooError
    if name == "rail_vehicle":
        with pytest.raises(ZooError, match="the paper prints no equations of motion"):
            paper_equations(lz.load(name))
        return
    mech = lz.load(name, variant=PAPER_VARIANTS[name])
    n = len(mech.coordinates.names)
    nu = len(mech.spec.printed_terms.inputs)
    g = paper_equations(mech)(np.full(n, 0.1), np.full(n, 0.2), np.full(nu, 0.05))
    assert np.shape(g) == (n,) and np.all(np.isfinite(g))
