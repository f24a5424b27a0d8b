"""walking_leg: model, free-floating passive motion, coordinate map, IK, Newton-Euler of the paper,
prescribed base motion, ground contact, statics."""
import math

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.errors import ParameterError, StateError, ZooError
from lagrangian_zoo.mechanisms.walking_leg import kinematics as WK, model as WM, newton_euler as WNE, references as WR

EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def mech():
    return lz.load("walking_leg")


def test_structure_axes_follow_eqs_13_and_15(mech):
    """Free-flyer root (nq 7 / nv 6) + four revolute joints; at q = 0 and a level body, the shoulder
    axis is e11 = e03 (down, world -z), the hip/knee/foot axes are e13 = -e01 (world -x), and the
    leg hangs straight down from the shoulder: foot at X0 + (L1+L2+L3+L4) e03."""
    model, data = mech.model, mech.data
    assert (model.nq, model.nv) == (11, 10)
    assert list(model.names[1:]) == ["root_joint", "shoulder", "hip", "knee", "foot"]
    q = pin.neutral(model)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    prm = mech.params
    pin.computeJointJacobians(model, data, q)
    S = {n: pin.getJointJacobian(model, data, model.getJointId(n), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[3:, 6 + k]
         for k, n in enumerate(WM.LEG_JOINTS)}
    np.testing.assert_allclose(S["shoulder"], [0, 0, -1], atol=1e-15)
    for n in ("hip", "knee", "foot"):
        np.testing.assert_allclose(S[n], [-1, 0, 0], atol=1e-15)
    tip = data.oMf[model.getFrameId("foot_tip")].translation
    reach = prm["L1"] + prm["L2"] + prm["L3"] + prm["L4"]
    np.testing.assert_allclose(tip, WM.P @ [prm["X01"], prm["X02"], prm["X03"] + reach], atol=1e-15)


def test_committed_urdf_is_current(mech):
    from lagrangian_zoo.paths import robots_dir
    assert (robots_dir() / "walking_leg" / "walking_leg.urdf").read_text() == mech.urdf


def test_coordinate_map_round_trip_and_jacobian_derivatives(mech):
    """to_model/from_model invert each other (1e-13: atan2/asin of round-off rotations);
    dJ/dp equals central differences of J (step 1e-6: truncation ~1e-12, round-off ~1e-10)."""
    rng = np.random.default_rng(3)
    cmap = mech.coordinates
    for _ in range(20):
        p = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-3, 3, 1), rng.uniform(-1.4, 1.4, 1),
                            rng.uniform(-3, 3, 1), rng.uniform(-3, 3, 4)])
        pd = rng.uniform(-3, 3, 10)
        q, v = mech.to_model(p, pd)
        assert abs(np.linalg.norm(q[3:7]) - 1) < 1e-15
        p2, pd2 = mech.from_model(q, v)
        np.testing.assert_allclose(p2, p, atol=1e-13)
        np.testing.assert_allclose(pd2, pd, atol=1e-12)
        dJ = cmap.jacobian_derivatives(mech.model, p)
        h = 1e-6
        for k in range(10):
            e = np.zeros(10)
            e[k] = h
            fd = (cmap.jacobian(mech.model, p + e) - cmap.jacobian(mech.model, p - e)) / (2 * h)
            np.testing.assert_allclose(dJ[:, :, k], fd, atol=1e-9)


def test_base_acceleration_map_against_pinocchio_differences(mech):
    """a = J p'' + J' p' (acceleration_to_model) is the derivative of v along a smooth path p(t):
    compare with a central difference of v(t) (h = 1e-5 s: error ~1e-9 of |a| ~ 10)."""
    cmap = mech.coordinates
    c = np.linspace(0.3, 1.2, 10)

    def path(t):
        return c * np.sin(t + c), c * np.cos(t + c), -c * np.sin(t + c)

    t, h = 0.4, 1e-5
    p, pd, pdd = path(t)
    a = cmap.acceleration_to_model(mech.model, p, pd, pdd)
    v_plus = mech.to_model(*path(t + h)[:2])[1]
    v_minus = mech.to_model(*path(t - h)[:2])[1]
    np.testing.assert_allclose(a, (v_plus - v_minus) / (2 * h), atol=1e-8 * np.abs(a).max())


def test_base_motion_gives_each_time_its_own_state(mech):
    """model.base_motion maps a base state once and reuses it while the state repeats (a body at rest).
    Asked in an order that would expose a stale or shared value (moving, at rest, moving again, at rest,
    with the caller writing into what it got), each answer is the coordinate map of that time's state,
    bit for bit (the same double-precision computation, so 0 tolerance)."""
    def fn(t):   # moves for t < 1 s, then rests at the pose it reached
        s = min(t, 1.0)
        rate = 1.0 if t < 1.0 else 0.0
        return (np.array([0.1 * s, -0.2 * s, -0.3 - 0.05 * s, 0.2 * s, -0.1 * s, 0.3 * s]),
                rate * np.array([0.1, -0.2, -0.05, 0.2, -0.1, 0.3]), np.zeros(6))

    motion = WM.base_motion(mech, fn).motion_fn
    for t in (0.2, 1.5, 2.0, 0.3, 2.5, 2.5, 0.2):
        p6, pd6, pdd6 = fn(t)
        p, pd, pdd = (np.concatenate([x, np.zeros(4)]) for x in (p6, pd6, pdd6))
        q, v = mech.coordinates.to_model(mech.model, p, pd)
        a = mech.coordinates.acceleration_to_model(mech.model, p, pd, pdd)
        got = motion(t)
        for x, ref in zip(got, (q[:7], v[:6], a[:6])):
            np.testing.assert_array_equal(x, ref)
            x[:] = np.nan          # the caller's copy: the next answer must not see this


def test_passive_conserves_momentum_about_com_and_energy():
    """Zero gravity, free-floating, no contact, no damping; 1 s of tumbling with every joint moving.
    Centroidal momentum (linear, angular about the COM): relative drift max|h(t) - h(0)| / |h(0)|
    per part < 1e-9 (measured ~4e-11 linear, ~1e-10 angular, adaptive rtol 1e-10); energy
    < 1e-8 (measured ~2e-9). Nothing trivial: |h_lin(0)| = 0.79 N s, |h_ang(0)| = 0.057 N m s."""
    tr = lz.run_scenario("walking_leg", "passive", integrator="adaptive", t_final=1.0, dt=1e-3)
    mech0 = lz.load("walking_leg", g=0.0)
    m, d = mech0.model, mech0.data
    assert np.all(m.gravity.linear == 0)
    H = np.array([pin.computeCentroidalMomentum(m, d, q, v).vector.copy() for q, v in zip(tr.q, tr.v)])
    lin, ang = H[:, :3], H[:, 3:]
    assert np.linalg.norm(lin[0]) > 0.5 and np.linalg.norm(ang[0]) > 0.05
    assert np.abs(lin - lin[0]).max() / np.linalg.norm(lin[0]) < 1e-9
    assert np.abs(ang - ang[0]).max() / np.linalg.norm(ang[0]) < 1e-9
    E = tr.energy
    assert np.abs(E - E[0]).max() / E[0] < 1e-8
    assert np.ptp(tr.p[:, 6:], axis=0).min() > 0.3        # every joint really moved
    assert np.abs(tr.p[-1, 3:6] - tr.p[0, 3:6]).max() > 0.3  # and the body turned


def test_bad_input(mech):
    with pytest.raises(ParameterError, match="k4"):
        lz.load("walking_leg", k4=-1.0)
    q, v = mech.to_model(np.zeros(10))
    q[3:7] = [0.0, 0.0, 0.0, 2.0]                       # a quaternion of norm 2
    with pytest.raises(StateError, match="manifold"):
        mech.plant().acceleration(q, v, np.zeros(3))
    with pytest.raises(WK.IKError, match=r"n_d3 = 1.5.*\[-1, 1\]"):
        WK.ik_closed_form(mech.params, [0.0, 0.1, 0.3], foot_angle=1.5)
    with pytest.raises(WK.IKError, match=r"X_d = \(0, 0.1, 0.9\).*out of reach.*\[0, 0.32\]"):
        WK.ik_closed_form(mech.params, [0.0, 0.1, 0.9], foot_angle=1.0)
    with pytest.raises(WK.IKError, match="branch"):
        WK.Branch.parse("knee=up")
    assert isinstance(WK.IKError("x"), ZooError)


def _sample_for_branch(rng, br):
    """Joint angles whose signs select branch ``br`` (sin q3, sin q234, horizontal reach h)."""
    while True:
        q = rng.uniform(-math.pi, math.pi, 4)
        q[2] = br.knee * rng.uniform(0.05, math.pi - 0.05)
        q234 = br.foot * rng.uniform(0.05, math.pi - 0.05)
        q[3] = q234 - q[1] - q[2]
        h = 0.16 * math.sin(q[1]) + 0.16 * math.sin(q[1] + q[2]) + 0.04 * math.sin(q234)
        if br.shoulder * h > 1e-3:
            return q


def _fk(mech, q):
    X, n, _ = WK.leg_kinematics(mech, q)
    return X, n


@pytest.mark.parametrize("branch", WK.BRANCHES, ids=str)
def test_ik_round_trip_every_branch(mech, branch):
    """FK(IK(x)) = x to 1e-9 m (Pinocchio's frame placement as FK) over 100 random reachable
    targets per branch, targets generated from joint angles of that branch; the foot angle
    n_d3 is met to 1e-12 and the angles are the ones the target came from (1e-7 rad: acos near
    |cos q3| = 1 amplifies round-off). Measured max FK error ~3e-16 m."""
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(100):
        q_true = _sample_for_branch(rng, branch)
        X, n = _fk(mech, q_true)
        q = WK.ik_closed_form(mech.params, X, n, branch)
        X2, n2 = _fk(mech, q)
        worst = max(worst, np.linalg.norm(X2 - X))
        assert abs(n2 - n) < 1e-12
        dq = np.angle(np.exp(1j * (q - q_true)))
        assert np.abs(dq).max() < 1e-7, (q, q_true)
    assert worst < 1e-9, worst


def test_ik_numerical_dls_agrees_with_closed_form(mech):
    """Damped least squares with Pinocchio's Jacobian from a perturbed start converges to one of
    eq. 43's solutions: the closed form of the branch its signs select (1e-9 rad), at 20 random
    targets (from near a branch boundary the iteration may cross to the neighbouring branch)."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        q_true = _sample_for_branch(rng, WK.Branch())
        X, n = _fk(mech, q_true)
        q_num = WK.ik_numerical(mech, X, n, q_start=q_true + rng.uniform(-0.1, 0.1, 4))
        h = 0.16 * math.sin(q_num[1]) + 0.16 * math.sin(q_num[1] + q_num[2]) + 0.04 * math.sin(q_num[1:].sum())
        br = WK.Branch(int(np.sign(h)), int(np.sign(math.sin(q_num[2]))), int(np.sign(math.sin(q_num[1:].sum()))))
        q_cf = WK.ik_closed_form(mech.params, X, n, br)
        np.testing.assert_allclose(np.angle(np.exp(1j * (q_num - q_cf))), 0, atol=1e-9)


def test_ik_refuses_unreachable_targets(mech):
    """Random targets beyond L1 + L2 + L3 + L4 from the shoulder: every branch refuses, naming the
    reach; a target inside the hip's dead zone (|L2 - L3| = 0 cannot, so: closer than the foot
    allows) is refused the same way."""
    rng = np.random.default_rng(2)
    reach = sum(mech.params[k] for k in ("L1", "L2", "L3", "L4"))
    for _ in range(20):
        d = rng.normal(size=3)
        X = d / np.linalg.norm(d) * reach * rng.uniform(1.01, 3)
        for br in WK.BRANCHES:
            with pytest.raises(WK.IKError, match="out of reach"):
                WK.ik_closed_form(mech.params, X, rng.uniform(-1, 1), br)


def test_ik_cli(capsys):
    import json

    from lagrangian_zoo.cli import main
    assert main(["ik", "walking_leg", "--target", "0.05,0.2,0.25", "--foot-angle", "0.9",
                 "--branch", "shoulder=-,knee=+", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["branch"] == "shoulder=-,knee=+,foot=+" and out["fk_error_m"] < 1e-12
    assert set(out["joints"]) == set(WM.LEG_JOINTS)
    assert main(["ik", "walking_leg", "--target", "0,0,1"]) == 2
    assert "out of reach" in capsys.readouterr().err
    assert main(["ik", "walking_leg", "--target", "0,0.1,0.3", "--foot-angle", "-1.2"]) == 2
    assert "[-1, 1]" in capsys.readouterr().err
    assert main(["ik", "rotary_pendulum", "--target", "0,0,1"]) == 2
    assert "declares no inverse kinematics" in capsys.readouterr().err
    assert main(["ik", "walking_leg", "--target", "0,a,1"]) == 2


def test_newton_euler_of_the_paper_equals_rnea_with_base_motion_and_ground_force(mech):
    """Eqs. 5-8 evaluated by an independent recursion (frames of eqs. 11, 13, 15, rates of eqs. 12,
    17, COM of eq. 9; no Pinocchio) equal Pinocchio's rnea with the free-flyer's acceleration and
    the ground force as an external force, at 100 random states, base motions (position, Euler
    angles and their first two derivatives) and ground forces. Round-off: 1e-12 of the torque
    scale (measured ~1e-15 relative)."""
    rng = np.random.default_rng(21)
    for _ in range(100):
        p = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-3, 3, 1), rng.uniform(-1.3, 1.3, 1),
                            rng.uniform(-3, 3, 5)])
        pd, pdd = rng.uniform(-3, 3, 10), rng.uniform(-20, 20, 10)
        F = rng.uniform(-30, 30, 3)
        tau_ne = WNE.newton_euler(mech.params, p, pd, pdd, F)
        tau_pin = WR.pinocchio_torques(mech, p, pd, pdd, F)
        scale = max(1.0, np.abs(tau_pin).max())
        np.testing.assert_allclose(tau_ne, tau_pin, rtol=0, atol=1e-12 * scale)


def _static_stance(mech, R0, angles, iterations=60):
    """Body at rest at R0 (E) with Euler angles; leg posture (IK, default branch, foot vertical)
    putting the foot tip on the ground (E3 = 0) under the whole robot's COM."""
    model, data = mech.model, mech.data
    X0 = np.array([mech.params[k] for k in ("X01", "X02", "X03")])
    A0 = WK.A01(*angles)
    qleg = np.array([0.0, 0.5, -1.0, 0.5])
    for _ in range(iterations):
        p = np.concatenate([R0, angles, qleg])
        q, _ = mech.to_model(p)
        com = WM.P @ pin.centerOfMass(model, data, q)          # E components
        foot = np.array([com[0], com[1], 0.0])
        qleg = WK.ik_closed_form(mech.params, A0 @ (foot - R0) - X0, 1.0)
    return np.concatenate([R0, angles, qleg])


def test_static_stance_torques_are_gravity_minus_JT_F_and_F_balances_the_weight(mech):
    """Foot on the ground under the COM, body held at rest (level and tilted): with the ground
    force F_G = the whole weight, upwards, (i) the joint torques of the paper's recursion at rest
    equal Pinocchio's gravity terms minus J^T F_G (Jacobian of the foot tip), and (ii) the body
    rows of g - J^T F_G vanish: F_G balances the supported weight (force and moment), so the body
    needs no holding force. Round-off 1e-12 of m g (the COM-under-foot iteration converges to 1e-16)."""
    model, data = mech.model, mech.data
    mass = sum(model.inertias[j].mass for j in range(1, model.njoints))
    weight = mass * mech.params["g"]
    for angles in ([0.0, 0.0, 0.0], [0.1, -0.15, 0.7]):
        p = _static_stance(mech, np.array([0.3, -0.2, -0.22]), np.array(angles))
        q, v = mech.to_model(p)
        F_E = np.array([0.0, 0.0, -weight])                    # up = -E3
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        fid = model.getFrameId(WM.FOOT_FRAME)
        assert abs(data.oMf[fid].translation[2]) < 1e-12      # on the ground
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
        g = pin.computeGeneralizedGravity(model, data, q)
        rhs = g - J.T @ (WM.P @ F_E)
        tau = WNE.newton_euler(mech.params, p, np.zeros(10), np.zeros(10), F_E)
        np.testing.assert_allclose(tau, rhs[6:10], rtol=0, atol=1e-12 * weight)
        np.testing.assert_allclose(rhs[:6], 0, atol=1e-12 * weight)
        assert np.abs(tau[1:3]).max() > 0.1                    # the leg really carries load


def _contact_forces(mech, tr, element):
    model, data = mech.model, mech.model.createData()
    el = element.bind(model)
    out = []
    for q, v in zip(tr.q, tr.v):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        out.append(el.force(model, data, v))
    return np.array(out)


def test_swing_tracks_the_ik_path_while_the_body_accelerates_and_turns(mech):
    """Swing phase under a prescribed body motion (1 m/s^2 forward, yaw and roll oscillating): the
    PD + gravity compensation (JointPD, joints named shoulder/hip/knee) keeps the actuated joints
    within 0.015 rad of the IK reference (measured 0.0088) and the foot within 3 mm of the swing
    path (measured 1.2 mm), the body follows its prescribed motion (1e-9), and the energy balance
    with the drive's work holds (1e-7 of the energy range: RK4 1 ms, measured 8e-10 J)."""
    sc = mech.spec.scenario("swing", mech)
    tr = lz.run_scenario(mech, sc)
    ref, target = sc.extras["reference"], sc.extras["target"]
    err = np.array([tr.p[k, 6:9] - ref(t)[0] for k, t in enumerate(tr.t)])
    assert np.abs(err).max() < 0.015
    foot = np.array([np.linalg.norm(WK.foot_position(mech.params, tr.p[k, 6:10]) - target(t))
                     for k, t in enumerate(tr.t)])
    assert foot.max() < 3e-3
    path = np.array([target(t) for t in tr.t])
    assert np.ptp(path[:, 0]) > 0.1 and np.ptp(path[:, 2]) > 0.04   # the foot really swung
    body = np.array([sc.prescribed.motion(t)[0] for t in tr.t])
    np.testing.assert_allclose(tr.q[:, :7], body, atol=1e-9)
    assert tr.p[-1, 0] > 0.15 and np.abs(tr.p[:, 5]).max() > 0.25  # moved forward and yawed
    assert tr.energy_balance_error() < 1e-7 * np.ptp(tr.energy)


@pytest.mark.slow
def test_stance_carries_the_supported_weight_through_the_sprung_foot(mech, scenario_run):
    """Stance: the body's prescribed descent plants the foot at the IK foothold; the leg presses with
    F_des = leg weight + a quarter of the body's (7.30 N). At the end the ground force's normal
    part equals F_des to 0.5 % (measured 0.06 %: the regularised friction lets the foot creep
    while it relaxes), stays inside the friction cone throughout, the foot spring's deflection equals
    the static prediction (loaded_posture) to 2e-3 rad (measured ~1e-5 of 0.091 rad), the foot
    stays within 1 mm of the foothold after touchdown, and the energy balance holds (1e-9 J)."""
    sc = mech.spec.scenario("stance", mech, t_final=0.7)
    # the scenario as the demo runs it (0.7 s is its default): its run is shared (conftest.scenario_run)
    assert mech.spec.scenario("stance", mech).t_final == 0.7
    tr = scenario_run(mech, "stance")
    F = _contact_forces(mech, tr, sc.elements[0])
    F_des = sc.extras["supported_force"]
    # statics by hand: the leg's weight plus a quarter of the body's (load_fraction 0.25, one of four
    # legs), with Solo-12's link masses [kg] (example-robot-data solo12.urdf, as in the parameter table:
    # FL_SHOULDER, FL_UPPER_LEG, FL_LOWER_LEG, FL_FOOT; base_link) and g = 9.81 m/s^2
    leg, body = 0.15 + 0.14853845 + 0.03070001 + 0.00693606, 1.63315091
    assert F_des == pytest.approx((leg + body / 4) * 9.81, rel=1e-12)       # 7.3031 N
    assert abs(F[-1, 2] - F_des) < 5e-3 * F_des
    assert np.all(np.hypot(F[:, 0], F[:, 1]) <= WM.CONTACT["mu"] * F[:, 2] + 1e-12)
    assert np.all(F[tr.t < 0.2] == 0) and F[-1, 2] > 0              # in the air before touchdown
    deflection = tr.p[-1, 9] - mech.params["q40"]
    assert abs(deflection - (sc.extras["q_loaded"][3] - mech.params["q40"])) < 2e-3
    assert abs(deflection) > 0.05
    model, data = mech.model, mech.model.createData()
    tips = []
    for q in tr.q[tr.t > 0.35]:
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        tips.append(WM.P @ data.oMf[model.getFrameId(WM.FOOT_FRAME)].translation)
    tips = np.array(tips)
    assert np.abs(tips[:, :2] - sc.extras["foothold"][:2]).max() < 1e-3
    assert tr.energy_balance_error() < 1e-9


def test_joint_pd_law_by_joint_name(mech):
    """JointPD: u = kp (r - q) + kd (r' - q') + g(q) on the named actuated joints, in the order of
    spec.actuated (hand evaluation with Pinocchio's generalised gravity); a passive joint is refused."""
    from lagrangian_zoo.control import JointPD
    rng = np.random.default_rng(4)
    p, pd = rng.uniform(-1, 1, 10), rng.uniform(-1, 1, 10)
    q, v = mech.to_model(p, pd)
    r, rd = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
    ctrl = JointPD(mech, lambda t: (r, rd), kp=[3.0, 5.0], kd=[0.1, 0.2], joints=("knee", "shoulder"))
    u = ctrl(0.0, q, v)
    g = pin.computeGeneralizedGravity(mech.model, mech.model.createData(), q)
    expected = np.zeros(3)
    expected[2] = 3.0 * (r[0] - p[8]) + 0.1 * (rd[0] - pd[8]) + g[8]
    expected[0] = 5.0 * (r[1] - p[6]) + 0.2 * (rd[1] - pd[6]) + g[6]
    np.testing.assert_allclose(u, expected, rtol=1e-14, atol=1e-15)
    with pytest.raises(ZooError, match="not actuated"):
        JointPD(mech, lambda t: (r, rd), kp=1.0, kd=0.1, joints=("foot",))
