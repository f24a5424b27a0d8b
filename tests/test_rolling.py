"""Rolling without slipping (constraints.RollingWheel) and the null-space route (nullspace.py),
on two toys: a two-wheeled cart on a planar root (tests/models/two_wheel_cart.urdf) and a thin disc
on a free-flyer (tests/models/disc.urdf).

Hand derivation for the cart (planar root at the axle midpoint, body-frame velocity (vx, vy, wz),
wheel rates wl, wr; track 2b = 0.3 m, radius R = 0.05 m; chassis m_c = 2 kg with COM a = 0.1 m
ahead of the axle, izz 0.03; wheels m_w = 0.2 kg, axle inertia I_a = 2.5e-4, diametral I_d =
1.3166666667e-4). The wheel centre of the left wheel (y = +b) moves at (vx - b wz, vy) in the body
frame, its angular velocity is (0, wl, wz), the contact point is R below the centre, so the
material point there moves at (vx - b wz - R wl, vy, 0) (right wheel: +b, wr). Rolling:
vy = 0, wl = (vx - b wz)/R, wr = (vx + b wz)/R; nu = (vx, wz). Kinetic energy
    T = 1/2 m_c (vx^2 + a^2 wz^2) + 1/2 izz wz^2 + sum_wheels [1/2 m_w (vx -+ b wz)^2 + 1/2 I_a w^2 + 1/2 I_d wz^2]
so M_r = diag(m_c + 2 m_w + 2 I_a/R^2, m_c a^2 + izz + 2 m_w b^2 + 2 I_a b^2/R^2 + 2 I_d). The
chassis COM off the axle adds the Chaplygin-sleigh terms (tests/test_constraints.py): the lateral
momentum m_c a wz enters as b_r = (-m_c a wz^2, m_c a vx wz). Wheel torques tl, tr do power
tl wl + tr wr, so f_r = ((tl + tr)/R, b (tr - tl)/R). Together M_r nu' + b_r = f_r.
"""
import numpy as np
import pinocchio as pin
import pytest

import _generic_models as G
import lagrangian_zoo as lz
from lagrangian_zoo import dynamics
from lagrangian_zoo.constraints import RollingWheel, constrained_acceleration
from lagrangian_zoo.errors import ParameterError, StateError, UnknownNameError
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.nullspace import (PartitionBasis, max_contact_slip, reduced_acceleration, reduced_terms,
                                    simulate_reduced)
from lagrangian_zoo.simulate import simulate

R, B_HALF, M_C, A_COM, IZZ, M_W, I_A, I_D = 0.05, 0.15, 2.0, 0.1, 0.03, 0.2, 2.5e-4, 1.3166666667e-4
RHO = 0.1  # disc radius


def cart_plant(friction=False):
    model = pin.buildModelFromXML(G.urdf_text("two_wheel_cart"), pin.JointModelPlanar())
    B = np.zeros((model.nv, 2))
    B[model.joints[model.getJointId("wheel_left_joint")].idx_v, 0] = 1.0
    B[model.joints[model.getJointId("wheel_right_joint")].idx_v, 1] = 1.0
    wheels = [RollingWheel("wheel_left_joint", R), RollingWheel("wheel_right_joint", R)]
    return Plant(model, B=B, friction=friction, constraints=wheels)


def cart_basis(plant):
    return PartitionBasis.from_joints(plant.model, [("root_joint", 0), ("root_joint", 2)], names=("v", "omega"))


def disc_plant():
    model = pin.buildModelFromXML(G.urdf_text("disc"), pin.JointModelFreeFlyer())
    return Plant(model, B=np.zeros((model.nv, 0)), friction=False,
                 constraints=[RollingWheel("root_joint", RHO, axis=(0, 1, 0), normal_row=True)])


def _cart_state(rng):
    th = rng.uniform(-np.pi, np.pi)
    q = np.array([*rng.normal(size=2), np.cos(th), np.sin(th), *_angle(rng), *_angle(rng)])
    return q, th


def _angle(rng):
    a = rng.uniform(-np.pi, np.pi)
    return np.cos(a), np.sin(a)


def test_cart_constraint_matrix_is_the_hand_formula():
    """A(q) from the Pinocchio frame Jacobians of the contact points = the hand rows (world x, y
    components of the contact-point velocity), to round-off, at 20 random states."""
    plant = cart_plant()
    rng = np.random.default_rng(1)
    iv_l = plant.model.joints[plant.model.getJointId("wheel_left_joint")].idx_v
    iv_r = plant.model.joints[plant.model.getJointId("wheel_right_joint")].idx_v
    for _ in range(20):
        q, th = _cart_state(rng)
        rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        body = np.zeros((4, plant.nv))   # body-frame (longitudinal, lateral) slip of left, right
        body[0, [0, 2, iv_l]] = [1.0, -B_HALF, -R]
        body[1, 1] = 1.0
        body[2, [0, 2, iv_r]] = [1.0, B_HALF, -R]
        body[3, 1] = 1.0
        hand = np.vstack([rot @ body[:2], rot @ body[2:]])
        np.testing.assert_allclose(plant.constraint_matrix(q), hand, rtol=0, atol=1e-14)
        # the contact points lie R below the wheel centres, on z = -R
        for c in plant.constraints:
            assert abs(c.contact_point(plant.model, plant.data, q)[2] + R) < 1e-15


def test_cart_null_space_basis_and_reduced_dynamics_match_hand_derivation():
    """S: A S = 0, rank 2, S = hand rolling relations; M_r, b_r, f_r = the hand values (module
    docstring); KKT acceleration = null-space acceleration = hand nu' (relative 1e-12: both
    solve 5 x 5 or 2 x 2 systems of condition ~1e3)."""
    plant = cart_plant()
    basis = cart_basis(plant)
    rng = np.random.default_rng(2)
    Mr_hand = np.diag([M_C + 2 * M_W + 2 * I_A / R**2,
                       M_C * A_COM**2 + IZZ + 2 * M_W * B_HALF**2 + 2 * I_A * B_HALF**2 / R**2 + 2 * I_D])
    for _ in range(20):
        q, _ = _cart_state(rng)
        nu = rng.normal(size=2) * 2
        u = rng.normal(size=2)
        S = basis.matrix(plant, q)
        A = plant.constraint_matrix(q)
        assert np.abs(A @ S).max() < 1e-15
        assert np.linalg.matrix_rank(S) == 2 and np.linalg.matrix_rank(A) == 3  # two lateral rows coincide
        vx, wz = nu
        np.testing.assert_allclose(S @ nu, [vx, 0, wz, (vx - B_HALF * wz) / R, (vx + B_HALF * wz) / R], atol=1e-14)
        r = reduced_terms(plant, basis, q, nu, u)
        np.testing.assert_allclose(r["M_r"], Mr_hand, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(r["b_r"], [-M_C * A_COM * wz**2, M_C * A_COM * vx * wz], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(r["f_r"], [(u[0] + u[1]) / R, B_HALF * (u[1] - u[0]) / R], rtol=1e-13)
        nu_hand = np.linalg.solve(Mr_hand, r["f_r"] - np.array([-M_C * A_COM * wz**2, M_C * A_COM * vx * wz]))
        nu_dot, a_null = reduced_acceleration(plant, basis, q, nu, u)
        a_kkt = plant.acceleration(q, S @ nu, u)
        np.testing.assert_allclose(nu_dot, nu_hand, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(a_kkt, a_null, rtol=0, atol=1e-12 * max(1.0, np.abs(a_kkt).max()))


def test_redundant_rows_give_minimum_norm_multipliers():
    """With the two equal lateral rows, constrained_acceleration still returns M a = rhs + A^T lam
    and A a = -drift (the multipliers' split between the wheels is not unique)."""
    plant = cart_plant()
    rng = np.random.default_rng(3)
    q, _ = _cart_state(rng)
    v = plant.project_velocity(q, rng.normal(size=plant.nv))
    A = plant.constraint_matrix(q)
    assert np.abs(A @ v).max() < 1e-14
    M = dynamics.mass_matrix(plant.model, plant.data, q)
    rhs = plant.B @ rng.normal(size=2) - dynamics.nonlinear_effects(plant.model, plant.data, q, v)
    drift = np.concatenate([c.drift(plant.model, plant.data, q, v) for c in plant.constraints])
    a, lam = constrained_acceleration(M, rhs, A, drift)
    np.testing.assert_allclose(M @ a - rhs, A.T @ lam, atol=1e-12)
    np.testing.assert_allclose(A @ a, -drift, atol=1e-12)


def test_cart_kkt_and_null_space_trajectories_agree_to_round_off():
    """1 s of RK4 (dt 2e-3) under sinusoidal wheel torques, both routes: S is constant for the
    planar root's body-frame velocities, so RK4 in (q, v) and in (q, nu) are the same linear
    combination of the same derivatives; they agree to 1e-12 (round-off of 500 steps). The
    contact points do not slip (measured ~1e-16 m/s; bound 1e-12)."""
    plant = cart_plant()
    basis = cart_basis(plant)
    q0 = np.array([0.2, -0.1, np.cos(0.4), np.sin(0.4), 1.0, 0.0, 1.0, 0.0])
    nu0 = np.array([0.5, 1.5])
    v0 = basis.matrix(plant, q0) @ nu0

    def torques(t, q, v):
        return np.array([0.05 * np.sin(3 * t), 0.04 * np.cos(2 * t)])
    kkt = simulate(plant, q0, v0, 1.0, inputs=torques, dt=2e-3)
    red = simulate_reduced(plant, basis, q0, nu0, 1.0, inputs=torques, dt=2e-3)
    np.testing.assert_allclose(kkt["q"], red["q"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(kkt["v"], red["v"], rtol=0, atol=1e-12)
    assert np.ptp(kkt["v"][:, 2]) > 0.2  # it really turns and speeds up and down
    assert max_contact_slip(plant, kkt["q"], kkt["v"]) < 1e-12


def _disc_state(rng, tilt):
    """Disc centre at the height of its contact geometry, tilted by `tilt` about its heading."""
    yaw = rng.uniform(-np.pi, np.pi)
    rot = pin.utils.rpyToMatrix(tilt, 0.0, yaw)
    a = rot @ np.array([0.0, 1.0, 0.0])
    height = RHO * np.sqrt(1 - a[2] ** 2)  # centre above the contact point
    q = np.concatenate([[*rng.normal(size=2), height], pin.Quaternion(rot).coeffs()])
    return q, rot


def _hand_disc_matrix(q, v):
    """Contact-point velocity of the disc by hand geometry (no Jacobian): v_c = R (v_b + w_b x r_b)."""
    rot = pin.Quaternion(q[3:7]).toRotationMatrix()
    a = rot @ np.array([0.0, 1.0, 0.0])
    z = np.array([0.0, 0.0, 1.0])
    u = z - (z @ a) * a
    u /= np.linalg.norm(u)
    r_b = rot.T @ (-RHO * u)
    return rot @ (v[:3] + np.cross(v[3:], r_b))


def test_disc_matrix_and_drift():
    """3D disc, tilted up to 0.6 rad: A v = the hand contact velocity (rows world x, y, z), and the
    drift Adot v = d/dt (A(q(t))) v along q' = v by a central difference (step 1e-5: truncation
    ~1e-10, round-off ~1e-11; bound 1e-7 relative to |A| |v|^2)."""
    plant = disc_plant()
    model, data = plant.model, plant.data
    c = plant.constraints[0]
    rng = np.random.default_rng(5)
    h = 1e-5
    for _ in range(15):
        q, _ = _disc_state(rng, rng.uniform(-0.6, 0.6))
        v = rng.normal(size=6)
        np.testing.assert_allclose(c.matrix(model, data, q) @ v, _hand_disc_matrix(q, v), atol=1e-14)
        fd = (c.matrix(model, data, pin.integrate(model, q, v * h))
              - c.matrix(model, data, pin.integrate(model, q, -v * h))) / (2 * h) @ v
        np.testing.assert_allclose(c.drift(model, data, q, v), fd, rtol=0, atol=1e-7 * np.abs(v).max() ** 2)


def test_disc_rolls_kkt_equals_null_space_energy_conserved():
    """A tilted disc rolling and spinning for 1 s (adaptive, rtol 1e-11): the KKT route and the
    null-space route (nu = body angular velocity, S(q) varies with q) agree to 1e-8 (two
    integrations of a different state, each at rtol 1e-11); energy is conserved (rolling contact
    forces do no work: drift measured ~1e-11 relative, bound 1e-9); the contact point does not
    slip (bound 1e-9 m/s) and stays on the ground (height bound 1e-9 m)."""
    plant = disc_plant()
    basis = PartitionBasis.from_joints(plant.model, [("root_joint", 3), ("root_joint", 4), ("root_joint", 5)])
    q0, rot = _disc_state(np.random.default_rng(7), 0.25)
    w_world = rot @ np.array([0.0, -12.0, 0.0]) + np.array([0.0, 0.0, 1.5])  # spin about the axle + turning
    nu0 = rot.T @ w_world
    v0 = basis.matrix(plant, q0) @ nu0
    assert np.abs(plant.constraint_matrix(q0) @ v0).max() < 1e-14
    kkt = simulate(plant, q0, v0, 1.0, dt=1e-2, integrator="adaptive", rtol=1e-11, atol=1e-13)
    red = simulate_reduced(plant, basis, q0, nu0, 1.0, dt=1e-2, integrator="adaptive", rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(kkt["q"], red["q"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(kkt["v"], red["v"], rtol=0, atol=1e-8)
    E = kkt["energy"]
    assert np.abs(E - E[0]).max() < 1e-9 * abs(E[0])
    assert np.ptp(kkt["q"][:, 0]) > 0.1   # it really rolls
    assert max_contact_slip(plant, kkt["q"], kkt["v"]) < 1e-9
    heights = [plant.constraints[0].contact_point(plant.model, plant.data, q)[2] for q in kkt["q"]]
    assert np.abs(heights).max() < 1e-9


def test_rolling_wheel_bad_input():
    for bad in (0.0, -0.05, float("nan"), "r"):
        with pytest.raises(ParameterError, match="wheel radius"):
            RollingWheel("wheel_left_joint", bad)
    with pytest.raises(ParameterError, match="ground normal"):
        RollingWheel("wheel_left_joint", 0.05, normal=(0, 0, 0))
    model = pin.buildModelFromXML(G.urdf_text("two_wheel_cart"), pin.JointModelPlanar())
    with pytest.raises(UnknownNameError, match="wheel_middle_joint"):
        Plant(model, constraints=[RollingWheel("wheel_middle_joint", 0.05)])
    plant = cart_plant()
    q0 = pin.neutral(plant.model)
    with pytest.raises(StateError, match="violates the plant's velocity constraints"):
        simulate(plant, q0, np.array([0.0, 0.1, 0, 0, 0]), 0.1)   # sideways slip
    disc = disc_plant()
    q_flat = np.array([0, 0, 0, *pin.Quaternion(pin.utils.rpyToMatrix(np.pi / 2, 0, 0)).coeffs()])
    with pytest.raises(StateError, match="lies flat"):
        disc.constraint_matrix(q_flat)


def test_planar_base_coordinate_map_round_trip_and_jacobian():
    """(x, y, theta, wheel angles) <-> Pinocchio's (x, y, cos, sin) and body-frame velocity: round
    trip to round-off; J p' = v; dJ/dtheta by a central difference (step 1e-6, bound 1e-9)."""
    from lagrangian_zoo.coordinates import JointCoordinateMap, PlanarBaseCoordinateMap
    plant = cart_plant()
    model = plant.model
    cmap = PlanarBaseCoordinateMap(JointCoordinateMap(("phi_l", "phi_r"), ("wheel_left_joint", "wheel_right_joint")))
    rng = np.random.default_rng(9)
    for _ in range(10):
        p = rng.uniform(-3, 3, size=5)
        pd = rng.normal(size=5)
        q, v = cmap.to_model(model, p, pd)
        p2, pd2 = cmap.from_model(model, q, v)
        np.testing.assert_allclose(p2, p, atol=1e-14)
        np.testing.assert_allclose(pd2, pd, atol=1e-14)
        np.testing.assert_allclose(cmap.jacobian(model, p) @ pd, v, atol=1e-14)
        # world velocity of the base origin = (x', y')
        pin.forwardKinematics(model, plant.data, q, v)
        vw = plant.data.oMi[1].rotation @ plant.data.v[1].linear
        np.testing.assert_allclose(vw[:2], pd[:2], atol=1e-14)
        e = np.zeros(5)
        e[2] = 1e-6
        fd = (cmap.jacobian(model, p + e) - cmap.jacobian(model, p - e)) / 2e-6
        np.testing.assert_allclose(cmap.jacobian_derivatives(model, p)[:, :, 2], fd, atol=1e-9)


@pytest.mark.parametrize("name", ["twip", "twip_extender"])
def test_wheeled_drift_turning_while_pitching(name):
    """The wheeled mechanisms' rolling drift Adot v in states that turn while they roll and pitch
    (yaw rate, wheel rates and pitch rate all ~1-10 rad/s), against a central difference of A(q(t)) v
    along q' = v (step 1e-5: truncation ~1e-10 |v|^2, round-off ~1e-11; bound 1e-7 |v|^2 as for the
    disc). In Pinocchio's planar velocities (body axes) these A(q) are constant, so the true drift is
    0; the analytic drift reaches it only by cancellation: the axle's centripetal acceleration
    (checked here to be >= 0.005 r |v|^2, measured >= 0.014 r |v|^2: the states are not special)
    against the wheel's gyroscopic term w' x r. A dropped or mis-signed term shows at that size."""
    mech = lz.load(name)
    plant = mech.plant()
    model, data = plant.model, plant.data
    rng = np.random.default_rng(11)
    n = mech.coordinates.size
    h = 1e-5
    for _ in range(8):
        p = rng.uniform(-0.4, 0.4, n)
        pd = rng.uniform(-8.0, 8.0, n)
        q, v = mech.to_model(p, pd)
        v = plant.project_velocity(q, v)
        drift = np.concatenate([c.drift(model, data, q, v) for c in plant.constraints])
        fd = (plant.constraint_matrix(pin.integrate(model, q, v * h))
              - plant.constraint_matrix(pin.integrate(model, q, -v * h))) / (2 * h) @ v
        scale = np.abs(v).max() ** 2
        np.testing.assert_allclose(drift, fd, rtol=0, atol=1e-7 * scale)
        # the axle's classical acceleration at a = 0 (world axes): what the gyroscopic term cancels
        c = plant.constraints[0]
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        fid = model.addFrame(pin.Frame("axle_probe", c.joint_id, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME)) \
            if not model.existFrame("axle_probe") else model.getFrameId("axle_probe")
        data = model.createData() if fid >= len(data.oMf) else data
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        centripetal = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
        assert np.linalg.norm(centripetal[:2]) >= 0.005 * c.radius * scale, "a special state: nothing to cancel"


# ---- the Python KKT solve with a non-zero drift ------------------------------------------------
# The cart's A(q) is constant in Pinocchio's body-frame planar velocities (its drift is 0), and the
# disc runs above go through the compiled kernel's own KKT solve: neither exercises the sign of the
# drift in constraints._range_space. The tests below do, on the disc (drift ~ rho w^2 ~ 10 m/s^2).

def _disc_lambda(plant, q, v):
    """(a, lam) of the Python KKT solve (constraints.constrained_acceleration) for the free disc."""
    model, data = plant.model, plant.data
    M = dynamics.mass_matrix(model, data, q)
    h = dynamics.nonlinear_effects(model, data, q, v)
    drift = np.concatenate([c.drift(model, data, q, v) for c in plant.constraints])
    return constrained_acceleration(M, -h, plant.constraint_matrix(q), drift)


def test_upright_disc_rolling_straight_hand_acceleration_and_contact_force():
    """An upright disc (mass 1 kg, radius rho) rolling straight at spin w about its axle, any heading:
    steady rolling is exact, so the centre moves at rho w along the heading with no acceleration and
    the ground pushes with the weight only: contact force (world x, y, z) = (0, 0, m g). In
    Pinocchio's body-frame velocities: v = (rho w, 0, 0, 0, w, 0), and a = d/dt (R^T v_world) =
    -w_b x v_b = (0, 0, rho w^2, 0, 0, 0). The drift here is rho w^2 along the normal (the rim
    point's centripetal acceleration), so a drift with the wrong sign moves a_z and the normal
    force by 2 rho w^2 (up to 40 m/s^2). Bound 1e-12 relative to the largest hand value (round-off
    of a 6 x 6 Cholesky solve of condition ~1e3)."""
    plant = disc_plant()
    m = sum(inertia.mass for inertia in plant.model.inertias)
    g = np.linalg.norm(plant.model.gravity.linear)
    assert m == 1.0 and abs(g - 9.81) < 1e-12   # tests/models/disc.urdf; Pinocchio's default gravity
    rng = np.random.default_rng(21)
    for w in (-20.0, -3.0, 0.5, 7.0, 20.0):
        yaw = rng.uniform(-np.pi, np.pi)
        rot = pin.utils.rpyToMatrix(0.0, 0.0, yaw)
        q = np.concatenate([[*rng.normal(size=2), RHO], pin.Quaternion(rot).coeffs()])
        v = np.array([RHO * w, 0.0, 0.0, 0.0, w, 0.0])
        assert np.abs(plant.constraint_matrix(q) @ v).max() < 1e-15   # it rolls
        a, lam = _disc_lambda(plant, q, v)
        scale = max(m * g, RHO * w ** 2)
        np.testing.assert_allclose(a, [0, 0, RHO * w ** 2, 0, 0, 0], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(lam, [0, 0, m * g], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(plant.acceleration(q, v, np.zeros(0)), a, rtol=0, atol=1e-12 * scale)


def test_disc_kkt_acceleration_keeps_the_contact_rolling():
    """Tilted, turning, spinning disc at random rolling states (drift ~1-10 m/s^2): the Python KKT
    acceleration keeps the contact velocity A(q) v at zero to first order, checked without the
    analytic drift: d/dt (A(q(t)) v(t)) by a central difference along q' = v, v' = a (step 1e-5:
    truncation ~1e-10 |v|^2, round-off ~1e-11 |v|^2; bound 1e-7 |v|^2, as in
    test_disc_matrix_and_drift; measured 5.8e-10 |v|^2). A drift of the wrong sign leaves 2 Adot v
    there (the drift is >= 0.043 |v|^2 at these states, asserted >= 0.01 |v|^2)."""
    plant = disc_plant()
    model = plant.model
    basis = PartitionBasis.from_joints(model, [("root_joint", 3), ("root_joint", 4), ("root_joint", 5)])
    rng = np.random.default_rng(22)
    h = 1e-5
    for _ in range(10):
        q, rot = _disc_state(rng, rng.uniform(-0.6, 0.6))
        w_world = rot @ np.array([0.0, rng.uniform(-15, 15), 0.0]) + np.array([0.0, 0.0, rng.uniform(-3, 3)])
        v = basis.matrix(plant, q) @ (rot.T @ w_world)
        a = plant.acceleration(q, v, np.zeros(0))
        rate = (plant.constraint_matrix(pin.integrate(model, q, h * v)) @ (v + h * a)
                - plant.constraint_matrix(pin.integrate(model, q, -h * v)) @ (v - h * a)) / (2 * h)
        scale = np.abs(v).max() ** 2
        drift = plant.constraints[0].drift(model, plant.data, q, v)
        assert np.abs(drift).max() > 0.01 * scale   # not a special state: the drift's sign matters here
        np.testing.assert_allclose(rate, 0.0, rtol=0, atol=1e-7 * scale)


def test_disc_rolls_on_the_python_path(monkeypatch):
    """The disc run of test_disc_rolls_kkt_equals_null_space_energy_conserved on the Python right-hand
    side (LAGRANGIAN_ZOO_KERNEL=off; the path is asserted), 0.5 s: energy conserved (bound 1e-9
    relative, measured 6e-12), no slip (1e-9 m/s, measured 1.6e-11), contact on the ground (1e-9 m,
    measured 2.7e-12): the bounds of the kernel run above. Without Baumgarte stabilisation
    (constraints.py) A v only keeps its initial value, so a wrong acceleration-level constraint shows
    as slip growing at ~2 Adot v t (~1 m/s here)."""
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "off")
    plant = disc_plant()
    basis = PartitionBasis.from_joints(plant.model, [("root_joint", 3), ("root_joint", 4), ("root_joint", 5)])
    q0, rot = _disc_state(np.random.default_rng(7), 0.25)
    w_world = rot @ np.array([0.0, -12.0, 0.0]) + np.array([0.0, 0.0, 1.5])
    v0 = basis.matrix(plant, q0) @ (rot.T @ w_world)
    out = simulate(plant, q0, v0, 0.5, dt=1e-2, integrator="adaptive", rtol=1e-11, atol=1e-13, check_balance=False)
    assert out["path"].startswith("Python DOP853 (") and "compiled" not in out["path"]
    E = out["energy"]
    assert np.abs(E - E[0]).max() < 1e-9 * abs(E[0])
    assert max_contact_slip(plant, out["q"], out["v"]) < 1e-9
    heights = [plant.constraints[0].contact_point(plant.model, plant.data, q)[2] for q in out["q"]]
    assert np.abs(heights).max() < 1e-9
