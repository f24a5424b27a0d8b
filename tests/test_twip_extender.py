"""twip_extender (Goher and Tokhi): coordinate map, dynamics against an independent sympy
derivation, the paper's constants, its printed terms, end stops, scenarios and bad input.

Independent references: ``symbolic_model`` / ``exact_reduced_eom`` derive the energies and the
constrained equations of motion with sympy from the parts' kinematics (no Pinocchio); Pinocchio
computes them from the URDF with the generic rolling constraint (constraints.RollingWheel, KKT).
"""
import math

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo import dynamics
from lagrangian_zoo.errors import ParameterError, UnknownNameError, ZooError
from lagrangian_zoo.mechanisms.twip_extender import (control, derivation, linearization, model, paper, paper_terms,
                                                     studies, term_check, terms_file)

PARAMS = [p.name for p in model.PARAMETERS]


@pytest.fixture(scope="module")
def mech():
    return lz.load("twip_extender")


def _random_states(mech, n, seed=0):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        p = rng.uniform(-0.8, 0.8, 5)
        p[:2] = rng.uniform(-10, 10, 2)
        p[4] = rng.uniform(mech.params["Qmin"], mech.params["Qmax"])
        out.append((p, rng.uniform(-2, 2, 5), rng.uniform(-5, 5, 5)))
    return out


def test_coordinate_map_round_trip_and_rolling_jacobian(mech):
    """p -> (q, v) -> p is the identity (wheel angles modulo 2 pi); v = J p'; the root's velocity the
    map assigns satisfies the generic rolling constraint: A(q) J = 0 (A from RollingWheel)."""
    plant = mech.plant()
    J = mech.coordinates.jacobian(mech.model)
    for p, pd, _ in _random_states(mech, 10):
        q, v = mech.to_model(p, pd)
        p2, pd2 = mech.from_model(q, v)
        wrapped = (p[:2] + np.pi) % (2 * np.pi) - np.pi
        np.testing.assert_allclose(p2, np.r_[wrapped, p[2:]], rtol=0, atol=1e-12)
        np.testing.assert_allclose(pd2, pd, rtol=0, atol=1e-12)
        np.testing.assert_allclose(v, J @ pd, rtol=0, atol=1e-12)
        assert np.abs(plant.constraint_matrix(q) @ J).max() < 1e-12
    # link2_joint is the relative angle theta2 - theta1
    q, _ = mech.to_model([0, 0, 0.3, -0.2, 0.1])
    j = mech.model.joints[mech.model.getJointId("link2_joint")]
    assert q[j.idx_q] == pytest.approx(-0.5, abs=1e-15)


def test_mass_matrix_by_the_map_equals_the_symbolic_derivation(mech):
    """J^T M(q) J (Pinocchio CRBA, the map's Jacobian) = M(p) of the sympy derivation in paper
    coordinates (3D kinematics of every part, yaw included), to round-off (1e-12 relative)."""
    J = mech.coordinates.jacobian(mech.model)
    for p, _, _ in _random_states(mech, 20):
        q, _ = mech.to_model(p)
        Mp = J.T @ dynamics.mass_matrix(mech.model, mech.data, q) @ J
        Ms = derivation.symbolic_mass_matrix(mech.params, p)
        assert np.abs(Mp - Ms).max() < 1e-12 * np.abs(Ms).max()
        assert np.abs(Ms - Ms.T).max() == 0.0


@pytest.mark.slow
def test_constrained_dynamics_equals_lagrange_dalembert(mech):
    """The Plant's acceleration (ABA terms + KKT with the rolling constraint) satisfies the symbolic
    Lagrange-d'Alembert equations (exact_reduced_eom, chassis included): EOM(p, p', p'') =
    J^T (B u + friction), to 1e-10 relative; and J^T (M J p'' + h) = EOM at arbitrary p''."""
    import sympy as sp
    sm = derivation.symbolic_model()
    qdd = sp.symbols("dddeltaL dddeltaR ddtheta1 ddtheta2 ddQ", real=True)
    args = list(sm["q"]) + list(sm["qd"]) + list(qdd) + [sm["P"][n] for n in PARAMS]
    eom = sp.lambdify(args, derivation.exact_reduced_eom(chassis=True), "numpy")
    par = [mech.params[n] for n in PARAMS]
    plant = mech.plant()
    J = mech.coordinates.jacobian(mech.model)
    rng = np.random.default_rng(3)
    for p, pd, pdd in _random_states(mech, 8, seed=1):
        q, v = mech.to_model(p, pd)
        Mq = dynamics.mass_matrix(mech.model, mech.data, q)
        h = dynamics.nonlinear_effects(mech.model, mech.data, q, v)
        ref = J.T @ (Mq @ J @ pdd + h)
        got = np.array(eom(*p, *pd, *pdd, *par), dtype=float)
        assert np.abs(got - ref).max() < 1e-12 * np.abs(ref).max()
        u = rng.uniform(-2, 2, 4)
        a = plant.acceleration(q, v, u)
        pdd_plant = np.linalg.lstsq(J, a, rcond=None)[0]
        np.testing.assert_allclose(J @ pdd_plant, a, rtol=0, atol=1e-10 * np.abs(a).max())
        # the wheel bearings' friction (RelativeJointFriction on delta' - theta1') is a plant element
        # now, not URDF joint friction; the end stops are inactive inside the stroke (zero)
        rhs = J.T @ (mech.input_matrix() @ u + plant.friction_force(v) + plant.element_force(q, v))
        lhs = np.array(eom(*p, *pd, *pdd_plant, *par), dtype=float)
        np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-10 * max(1.0, np.abs(rhs).max()))


def test_constants_inferred_from_the_component_energies():
    """Hand values (eqs. 5-22): with the printed energies C8 is demanded twice (eq. 21's Q'^2 and
    Q^2 theta2'^2: M2u + M; eq. 22's Q g cos theta2 with the doubled L_2u(t), L_M(t) of eqs. 17-18:
    2 (M2u + M)); the corrected energies give one C8, C15 = C10 (eq. 22 = eq. 45's moment) and
    leave the payload's Q' cross terms, which eq. 21 has no place for."""
    import sympy as sp
    P = {n: sp.Symbol(n, real=True) for n in PARAMS + ["JIB"]}
    meq = P["M1"] + P["Mm"] + P["M2l"] + P["Ma"] + P["M2u"] + P["M"]
    pr = paper.infer_constants(corrected=False)
    assert set(pr["conflicts"]) == {"C8"}
    c8 = pr["conflicts"]["C8"]
    assert [sp.simplify(v - e) for v, e in zip(c8, (P["M2u"] + P["M"], 2 * (P["M2u"] + P["M"])))] == [0, 0]
    assert sp.simplify(pr["values"]["C21"] - (P["MW"] * P["RW"]**2 + P["JW"] + P["RW"]**2 * meq / 8)) == 0
    assert sp.simplify(pr["values"]["C22"] - P["RW"]**2 * meq / 4) == 0
    assert sp.simplify(pr["values"]["C16"] - (2 * P["JW"] + P["JIB"])) == 0
    co = paper.infer_constants(corrected=True)
    v = {k: sp.sympify(x, locals=P) for k, x in co["values"].items()}
    assert co["conflicts"] == {}
    assert sp.simplify(v["C8"] - (P["M2u"] + P["M"])) == 0
    assert sp.simplify(v["C3"] - P["L1"] * v["C9"]) == 0 and sp.simplify(v["C13"] - v["C3"]) == 0
    assert sp.simplify(v["C15"] - v["C10"]) == 0 and sp.simplify(v["C14"] - v["C10"]) == 0
    assert sp.simplify(v["C21"] - ((P["MW"] * P["RW"]**2 + P["JW"]) / 2 + P["RW"]**2 * meq / 8)) == 0
    a2u, aM = 2 * P["L2l"] + P["L2u"], 2 * P["L2l"] + 2 * P["L2u"]
    assert sp.simplify(v["C12"] - 2 * (P["M2u"] * a2u + P["M"] * aM)) == 0
    assert sp.simplify(v["C20"] - (P["M2l"] * P["L2l"]**2 + 4 * P["Ma"] * P["L2l"]**2 + P["M2u"] * a2u**2
                                   + P["M"] * aM**2 + P["J2l"] + P["Ja"] + P["J2u"] + P["JM"])) == 0
    assert len(co["unmatched"]) == 4 and all(m.has(sp.Symbol("dQ", real=True)) for m in co["unmatched"])
    assert paper_terms.UNUSED_CONSTANTS == ("C11", "C17", "C19")


def test_link_inertias_read_as_yourdfpy_reads_them():
    """The cross-check's link inertias (read with ElementTree when no inertial frame is rotated) are
    yourdfpy's, a second URDF parser, exactly (0 tolerance: the same decimal text, R = I); a rotated
    inertial frame is read through yourdfpy's rpy, R I R^T (hand value: a quarter turn about z swaps
    ixx and iyy)."""
    from lagrangian_zoo.mechanisms.twip_extender import reference
    for m in (lz.load("twip_extender"), lz.load("twip_extender", variant="paper", M=0.7)):
        ours, theirs = reference._urdf_inertias(m.urdf), reference._urdf_inertias_yourdfpy(m.urdf)
        assert list(ours) == list(theirs)
        for link, inertia in ours.items():
            for attr in ("mass", "lever", "inertia"):
                assert np.array_equal(getattr(inertia, attr), getattr(theirs[link], attr)), (link, attr)
    rotated = ('<robot name="r"><link name="a"><inertial><origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>'
               '<mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="3" iyz="0" izz="5"/></inertial></link></robot>')
    a = reference._urdf_inertias(rotated)["a"]
    assert np.allclose(np.diag(a.inertia), [3.0, 1.0, 5.0], atol=1e-12)   # cos(pi/2) ~ 6e-17
    assert np.allclose(a.lever, [0.0, 0.0, 0.5], atol=0)


def test_com_formulas_equal_pinocchio_center_of_mass(mech):
    """Eqs. 45-48 (with the inferred C13, C14, C8) against Pinocchio's centerOfMass of the
    link-1 subtree at random states, to round-off; and that subtree is the intermediate body: with
    the wheels and chassis at the axle it recomposes the whole model's COM."""
    f = {k: term_check._numeric(paper_terms.COM_PRINTED[k][1], "printed") for k in paper_terms.COM_PRINTED}
    data = mech.model.createData()
    rest = 2 * mech.params["MW"] + mech.params["Maxle"]
    for p, _pd, _ in _random_states(mech, 20, seed=5):
        values = {**mech.params, **dict(zip(model.NAMES, p))}
        q, _ = mech.to_model(p)
        pin.centerOfMass(mech.model, data, q, True)
        jid = mech.model.getJointId("link1_joint")
        com_ib = data.oMi[jid].act(data.com[jid])
        axle = data.oMi[jid].translation
        meq = data.mass[jid]
        total = (meq * com_ib + rest * axle) / (meq + rest)
        np.testing.assert_allclose(total, data.com[0], rtol=0, atol=1e-14)
        heading = data.oMi[1].rotation
        rel = heading.T @ (com_ib - axle)
        assert f["LgMeq_sin"](values) == pytest.approx(meq * rel[0], abs=1e-13)
        assert f["LgMeq_cos"](values) == pytest.approx(meq * rel[2], abs=1e-13)
        assert f["Lg"](values) == pytest.approx(np.hypot(rel[0], rel[2]), rel=1e-12)
        assert f["alpha"](values) == pytest.approx(math.atan2(rel[0], rel[2]), abs=1e-13)


def test_cross_check_explains_every_term():
    """`lagrangian-zoo check twip_extender`: every printed term is classified, 0 unexplained; the
    errata the model card lists are where they are expected, and the generic check gives every term
    the status the module's own table (``check_terms``, from ``printed_terms()``) gives it (issue 19:
    T_vphi was a modelling assumption there and a paper typo in `check`)."""
    from lagrangian_zoo import crosscheck
    report = crosscheck.run_check("twip_extender", n_states=15)
    status = {t.term: t.status for t in report.terms}
    assert "unexplained" not in status.values()
    assert {k for k, v in status.items() if v == "agrees"} == {
        "T_1", "T_m", "T_2l", "T_a", "V_1", "V_m", "V_2l", "V_a", "Q1", "Q2", "Q4", "Q5",
        "LgMeq_sin", "LgMeq_cos", "Lg", "alpha"}
    assert status["EOM3"] == status["EOM4"] == "unreadable"
    # one label for the Q' cross terms the model omits (eqs. 11, 12 and, through eq. 39, eq. 44)
    assert {k for k, v in status.items() if v == "modelling assumption"} == {"T_vphi", "T_2u", "T_M", "EOM5", "Q3"}
    for name in ("T_c", "V_2u", "V_M", "T", "V", "L", "EOM1", "EOM2"):
        assert status[name] == "paper typo", name
    module = {r["name"]: r["status"] for r in term_check.check_terms(n_states=8)}
    assert module == status
    q3 = next(t for t in report.terms if t.term == "Q3")
    assert "TL + TR + Tm about the axle" in q3.note   # the moment the paper's Q3 = 0 needs from outside


def _straight_state(mech, rng):
    """A random state driving straight (deltaL' = deltaR': no yaw), as (p, pd, q, v)."""
    p = np.array([*rng.uniform(-3, 3, 2), *rng.uniform(-0.8, 0.8, 2), rng.uniform(0.0, 0.2)])
    pd = rng.uniform(-2, 2, 5)
    pd[1] = pd[0]
    q, v = mech.to_model(p, pd)
    return p, pd, q, v


def _printed_energy(name):
    from lagrangian_zoo.symbolic import parse
    ns = paper_terms.sympy_namespace()
    expr = parse(paper_terms.ENERGY_PRINTED[name][1], ns)
    syms = sorted(expr.free_symbols, key=str)
    import sympy as sp
    f = sp.lambdify(syms, expr, "numpy")
    return lambda values: float(f(*[values[str(x)] for x in syms]))


def _body_energy(mech, q, v, joint):
    """Kinetic energy of the Pinocchio body of ``joint`` (the URDF links it carries, merged) [J]."""
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, q, v)
    j = mech.model.getJointId(joint)
    return 0.5 * float(mech.model.inertias[j].vtiv(data.v[j]))


def test_eq9_read_with_J_outside_the_bracket_agrees_with_pinocchio(mech):
    """The reading kept for eq. 9's unclosed bracket: T_2l (J outside, as eqs. 10-12) + T_a is the
    kinetic energy of Pinocchio's link-2 body (lower part and actuator, merged), straight motion;
    the other reading (J inside M_2l's bracket) is not (it differs by (M_2l - 2)/4 J_2l theta2'^2)."""
    from lagrangian_zoo.symbolic import parse
    rng = np.random.default_rng(3)
    t2l, ta = _printed_energy("T_2l"), _printed_energy("T_a")
    for _ in range(5):
        p, pd, q, v = _straight_state(mech, rng)
        values = {**mech.params, **dict(zip(model.NAMES, p)), **{"d" + n: x for n, x in zip(model.NAMES, pd)}}
        ref = _body_energy(mech, q, v, "link2_joint")
        assert t2l(values) + ta(values) == pytest.approx(ref, rel=1e-12)
        ns = paper_terms.sympy_namespace()
        inside = float(parse(paper_terms.T_2L_INSIDE, ns).subs({ns[k]: x for k, x in values.items() if k in ns}))
        # J inside: M2l J2l theta2'^2 / 4 where J2l theta2'^2 / 2 belongs
        assert inside - t2l(values) == pytest.approx((mech.params["M2l"] - 2) / 4 * mech.params["J2l"] * pd[3] ** 2,
                                                     rel=1e-9)


def test_eqs11_12_lack_exactly_the_payload_cross_terms(mech):
    """T_2u + T_M as printed, plus the hand cross term (M2u + M) Q' (s sin theta2 + 2 L1 theta1'
    sin(theta2 - theta1)) (Q' along link 2: |v|^2 gains 2 Q' (x' sin theta2 + z' cos theta2)), is the
    kinetic energy of Pinocchio's payload-joint body (upper part and payload), straight motion."""
    rng = np.random.default_rng(4)
    t2u, tM = _printed_energy("T_2u"), _printed_energy("T_M")
    P = mech.params
    for _ in range(5):
        p, pd, q, v = _straight_state(mech, rng)
        values = {**P, **dict(zip(model.NAMES, p)), **{"d" + n: x for n, x in zip(model.NAMES, pd)}}
        s = P["RW"] * (pd[0] + pd[1]) / 2
        cross = (P["M2u"] + P["M"]) * pd[4] * (s * math.sin(p[3]) + 2 * P["L1"] * pd[2] * math.sin(p[3] - p[2]))
        ref = _body_energy(mech, q, v, "payload_joint")
        assert t2u(values) + tM(values) + cross == pytest.approx(ref, rel=1e-12)
        assert abs(cross) > 1e-3 * ref   # the states exercise the omission


@pytest.mark.parametrize("variant, moment", [("consistent", 0.0), ("paper", 1.0)])
def test_sky_hook_by_centroidal_momentum(variant, moment):
    """Issue 19: at rest upright, 1 N m at the left wheel. The rate of change of the angular momentum
    about the wheel-contact line (pin.computeCentroidalMomentumTimeVariation, transported from the
    COM to the contact line) equals the moment of the external forces about it; gravity (COM above
    the line at upright) and the floor forces (on the line) have none, so it is the root joint's.
    Default (motors on link 1): 0; the paper's arrangement (stators on the level chassis): 1 N m.
    lagrangian_zoo.supports must report the same moment."""
    from lagrangian_zoo import supports
    mech = lz.load("twip_extender", variant=variant)
    plant = mech.plant(friction=False)
    q, v = mech.to_model([0.0, 0.0, 0.0, 0.0, 0.1])
    u = np.array([1.0, 0.0, 0.0, (mech.params["M2u"] + mech.params["M"]) * mech.params["g"]])  # Fa holds the load
    a = plant.acceleration(q, v, u)
    model, data = mech.model, mech.model.createData()
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    com = pin.centerOfMass(model, data, q)
    line = np.zeros(3)                 # the contact line: world y through the origin, on the floor
    dL = data.dhg.angular + np.cross(com - line, data.dhg.linear)
    assert abs(com[0]) < 1e-12         # COM above the line: gravity has no moment about it
    assert dL[1] == pytest.approx(moment, abs=1e-12)
    w = supports.root_wrench(mech, q, v, u, friction=False)
    assert w.residual_moment[1] == pytest.approx(moment, abs=1e-12)
    assert w.representable() == (moment == 0.0)


@pytest.mark.parametrize("variant, moment", [("consistent", 0.0), ("paper", 1.0)])
def test_wheel_friction_sky_hook_by_centroidal_momentum(variant, moment):
    """The wheel bearings' friction, no input: at rest upright with the left wheel turning at
    1 rad/s relative to the chassis (link 1 at rest, so also relative to link 1; the other joints
    at rest: a turn about the right wheel), viscous only
    (cv = 1 N m s/rad, cc = 0). The friction torque on the wheel is -cv * 1 = -1 N m. Default (the
    bearing on link 1: the reaction +1 N m on link 1, internal): the momentum about the contact line
    changes by 0; paper (eqs. 30-33, the reaction on the level chassis): by -1 N m, from the root.
    Independent of lagrangian_zoo.supports (Pinocchio's centroidal dynamics), and supports agrees."""
    from lagrangian_zoo import supports
    mech = lz.load("twip_extender", variant=variant, cv=1.0, cc=0.0)
    plant = mech.plant(friction=True)
    q, v = mech.to_model([0.0, 0.0, 0.0, 0.0, 0.1])
    # an admissible velocity with the left wheel at 1 rad/s relative to the chassis, link 1 at rest
    iw = mech.model.joints[mech.model.getJointId("wheel_left_joint")].idx_v
    import scipy.linalg
    N = scipy.linalg.null_space(plant.constraint_matrix(q))
    il1 = mech.model.joints[mech.model.getJointId("link1_joint")].idx_v
    il2 = mech.model.joints[mech.model.getJointId("link2_joint")].idx_v
    ip = mech.model.joints[mech.model.getJointId("payload_joint")].idx_v
    ir = mech.model.joints[mech.model.getJointId("wheel_right_joint")].idx_v
    # rows: left wheel rate 1; right wheel, link 1, link 2 and payload at rest (a turn about the right wheel)
    E = np.zeros((5, mech.model.nv))
    E[0, iw], E[1, ir], E[2, il1], E[3, il2], E[4, ip] = 1, 1, 1, 1, 1
    c, *_ = np.linalg.lstsq(E @ N, [1.0, 0, 0, 0, 0], rcond=None)
    v = N @ c
    np.testing.assert_allclose(E @ v, [1.0, 0, 0, 0, 0], atol=1e-12)
    u = np.array([0.0, 0.0, 0.0, (mech.params["M2u"] + mech.params["M"]) * mech.params["g"]])  # Fa holds the load
    a = plant.acceleration(q, v, u)
    model, data = mech.model, mech.model.createData()
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    com = pin.centerOfMass(model, data, q)
    dL = data.dhg.angular + np.cross(com, data.dhg.linear)   # about the contact line (world y at the origin)
    assert abs(com[0]) < 1e-12
    # about a fixed line the rate of angular momentum is the external moment, whatever the motion;
    # gravity (COM above the line) and the floor (on the line) give none: it is the root's
    assert dL[1] == pytest.approx(-moment, abs=1e-12)
    w = supports.root_wrench(mech, q, v, u, friction=True)
    assert w.residual_moment[1] == pytest.approx(-moment, abs=1e-12)
    assert w.representable() == (moment == 0.0)


def test_relative_joint_friction_law_by_hand():
    """forces.RelativeJointFriction against a hand value: w = v_a - v_b = 0.3 - (-0.2) = 0.5 rad/s,
    b = 0.1, mu = 0.02, v_eps = 1e-3: tau = -0.05 - 0.02 tanh(500) = -0.07 (tanh(500) = 1 to
    round-off) on a, +0.07 on b; power tau w = -0.035 W. Sticking: at w = 1e-4 rad/s (inside the
    regularised band) |tau| = 0.1e-4 + 0.02 tanh(0.1) = 2.0034e-3 < mu (it holds, not slides);
    sliding the other way flips the sign. Equal rates give no torque (a rigid pair)."""
    from lagrangian_zoo.forces import RelativeJointFriction
    mech = lz.load("twip_extender")
    e = RelativeJointFriction("wheel_left_joint", "link1_joint", b=0.1, mu=0.02).bind(mech.model)
    ia, ib = e._iv, e._ir
    v = np.zeros(mech.model.nv)
    v[ia], v[ib] = 0.3, -0.2
    f = e.generalized_force(mech.model, None, None, v, 0.0)
    assert f[ia] == pytest.approx(-0.07, abs=1e-12) and f[ib] == pytest.approx(0.07, abs=1e-12)
    assert np.count_nonzero(f) == 2
    assert f @ v == pytest.approx(-0.035, abs=1e-12)
    v[ia], v[ib] = 1e-4, 0.0
    assert e.torque(v) == pytest.approx(-(0.1e-4 + 0.02 * np.tanh(0.1)), abs=1e-15)
    v[ia] = -0.3
    assert e.torque(v) == pytest.approx(0.1 * 0.3 + 0.02, abs=1e-12)
    v[ia] = v[ib] = 0.7
    assert e.torque(v) == 0.0


def test_generalised_forces_by_virtual_power(mech):
    """B of both arrangements against the hand virtual power: default (wheel motors and the link-2
    motor on link 1) TL (dL' - th1') + TR (dR' - th1') + Tm (th2' - th1') + Fa Q', i.e.
    Q = (TL, TR, -(TL + TR + Tm), Tm, Fa); paper (eq. 25, every stator on the level chassis)
    Q = (TL, TR, 0, Tm, Fa)."""
    rng = np.random.default_rng(5)
    J = mech.coordinates.jacobian(mech.model)
    paper = lz.load("twip_extender", variant="paper")
    for _ in range(3):
        TL, TR, Tm, Fa = u = rng.uniform(-5, 5, 4)
        np.testing.assert_allclose(J.T @ mech.input_matrix() @ u, [TL, TR, -(TL + TR + Tm), Tm, Fa], atol=1e-12)
        np.testing.assert_allclose(J.T @ paper.input_matrix() @ u, [TL, TR, 0.0, Tm, Fa], atol=1e-12)


@pytest.mark.slow
def test_printed_terms_file_is_current(tmp_path):
    """robots/twip_extender/printed_terms.json is what generate_printed_terms gives now (~30 s)."""
    out = tmp_path / "terms.json"
    terms_file.write_printed_terms(out)
    assert out.read_text() == terms_file.TERMS_FILE.read_text()


def test_passive_conserves_energy(mech):
    for integrator, tol in (("adaptive", 1e-8), ("rk4", 1e-6)):
        tr = lz.run_scenario(mech, "passive", integrator=integrator)
        drift = np.abs(tr.energy - tr.energy[0]).max() / np.abs(tr.energy).max()
        assert drift < tol   # measured 6e-12 (adaptive), 1.6e-12 (RK4 at 1 ms)
        lo, hi = mech.params["Qmin"], mech.params["Qmax"]
        assert lo < tr.p[:, 4].min() and tr.p[:, 4].max() < hi   # the stops are never touched


def test_payload_thrown_past_its_stroke_stops_at_the_end_stop(mech):
    """From mid-stroke at Q' = 3 m/s, no friction: the upper stop (k = 1e5 N/m) stops it within
    v sqrt(m / k) = 9.9 mm (m = M2u + M bounds the slider's effective mass: 1 / (e^T M^-1 e) <= M_ii;
    stated bound 12 mm for gravity and the body's motion); the energy balance closes with the
    stop's storage in E and its damper's loss in work_external."""
    from lagrangian_zoo.simulate import simulate
    plant = mech.plant(friction=False)
    q0, v0 = mech.to_model([0, 0, 0.0, 0.0, 0.1], [0, 0, 0, 0, 3.0])
    out = simulate(plant, q0, v0, 0.15, dt=1e-3, integrator="adaptive")
    p, _ = mech.coordinates.from_trajectory(mech.model, out["q"], out["v"], out["t"])
    m = mech.params["M2u"] + mech.params["M"]
    assert p[:, 4].max() - mech.params["Qmax"] < 0.012
    assert p[:, 4].max() > mech.params["Qmax"]   # it did reach the stop
    assert 3.0 * math.sqrt(m / model.STOP_K) < 0.012
    assert out["work_external"][-1] < -0.5        # the stop's damper took most of the 4.95 J
    err = np.abs(out["energy"] - out["energy"][0] - out["work_external"]).max()
    assert err < 1e-8 * 0.5 * m * 9.0


def _hand_five_loop_feedback(g):
    """The five loops of FiveLoopPID's docstring in linear form, by hand: u - u_ff = -F x with
    x = (p - p_ref, p' - p_ref'). Wheels: kpw (-e_w) ... ; link 1 (reversed, to both wheels):
    kp1 (theta1 + kc mean + kcv mean') + kd1 (theta1' + kc mean'); link 2: kp2, kd2; payload kpQ, kdQ."""
    F = np.zeros((4, 10))
    for w in (0, 1):
        F[w, w] += g["kpw"]
        F[w, 5 + w] += g["kdw"]
        F[w, 2] -= g["kp1"]
        F[w, 7] -= g["kd1"]
        for k in (0, 1):
            F[w, k] -= g["kp1"] * g["kc"] / 2
            F[w, 5 + k] -= (g["kp1"] * g["kcv"] + g["kd1"] * g["kc"]) / 2
    F[2, 3], F[2, 8] = g["kp2"], g["kd2"]
    F[3, 4], F[3, 9] = g["kpQ"], g["kdQ"]
    return F


def test_five_loop_pid_is_the_papers_wiring(mech):
    """The five loops' cascade (control.five_loops on the core PIDCascade) against the hand-written
    linear form: its feedback matrix (round-off of products of gains: 1e-12), and the controller's
    first sample (no integral yet, no saturation) at a state off the lift_and_hold reference at
    t = 0.5 s: u = (0, 0, 0, (M2u + M) g) - F x (the reading of (q, v) back to paper coordinates
    rounds ~1e-15 rad, times gains up to 170: 1e-10)."""
    g = control.PID_GAINS
    F = _hand_five_loop_feedback(g)
    assert control.pid_feedback_matrix(g) == pytest.approx(F, abs=1e-12)
    ref = control.LiftAndHoldReference(mech)
    pr, pdr = ref(0.5)
    x = np.array([0.01, -0.02, 0.005, -0.003, 0.004, 0.05, -0.1, 0.02, 0.03, -0.01])
    q, v = mech.to_model(pr + x[:5], pdr + x[5:])
    u = control.FiveLoopPID(mech, ref)(0.5, q, v)
    ff = (mech.params["M2u"] + mech.params["M"]) * mech.params["g"]
    assert u == pytest.approx(np.array([0.0, 0.0, 0.0, ff]) - F @ x, abs=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pid", "lqr"])
def test_lift_and_hold(mech, controller):
    """Balance, drive 1 m, lift the payload from 0.02 to 0.18 m, hold it through a 10 N x 0.1 s push
    at 6.5 s. Bands: |theta1| < 0.25 rad, |theta2| < 0.05 rad throughout; the payload within 5 mm of
    0.18 m from 6 s on and inside the stroke (+1 mm: the end stop's penetration); |F_a| within its
    50 N limit; the drive ends within 2 cm of 1 m; the energy balance closes."""
    tr = lz.run_scenario(mech, "lift_and_hold", options={"controller": controller})
    P, t = tr.p, tr.t
    assert np.abs(P[:, 2]).max() < 0.25 and np.abs(P[:, 3]).max() < 0.05
    after = t >= 6.0
    assert np.abs(P[after, 4] - 0.18).max() < 5e-3
    assert P[:, 4].min() > mech.params["Qmin"] - 1e-3 and P[:, 4].max() < mech.params["Qmax"] + 1e-3
    limits = np.array(control.INPUT_LIMITS)
    assert np.all(np.abs(tr.u) <= limits + 1e-12)
    x_end = 0.5 * (P[-1, 0] + P[-1, 1]) * mech.params["RW"]
    assert abs(x_end - 1.0) < 0.02
    assert tr.energy_balance_error() < 1e-4


def test_bad_input(mech):
    with pytest.raises(ZooError, match="payload start Q_start = 0.3 m is outside the actuator's stroke"):
        lz.run_scenario(mech, "lift_and_hold", options={"Q_start": 0.3})
    with pytest.raises(ZooError, match="commanded payload height Q_target = 0.5 m is outside"):
        mech.spec.scenario("lift_and_hold", mech, Q_target=0.5)
    with pytest.raises(ParameterError, match="'cv' = -0.1"):
        lz.load("twip_extender", cv=-0.1)
    with pytest.raises(ParameterError, match="'cc' = -1"):
        lz.load("twip_extender", cc=-1)
    with pytest.raises(UnknownNameError, match="unknown parameter of twip_extender 'C8'"):
        lz.load("twip_extender", C8=1.0)
    with pytest.raises(ParameterError, match="Qmin < Qmax"):
        lz.load("twip_extender", Qmin=0.3)
    with pytest.raises(UnknownNameError, match="controller of lift_and_hold 'pd'"):
        mech.spec.scenario("lift_and_hold", mech, controller="pd")
    with pytest.raises(UnknownNameError, match="Coulomb friction model 'tanh'"):
        mech.spec.scenario("balance_recovery", mech, coulomb="tanh")
    sc = mech.spec.scenario("balance_recovery", mech, coulomb="exact", t_final=0.05)
    with pytest.raises(ZooError, match="needs the adaptive integrator"):
        lz.run_scenario(mech, sc)


@pytest.mark.slow
def test_damping_study_linear_part():
    """The upright equilibrium's spectrum against c_v. Without damping the linearised system is
    Hamiltonian: its spectrum is symmetric (lambda, -lambda) to round-off of the differences (1e-6
    relative). With damping the dominant eigenvalue drops but stays positive for every c_v
    (Kelvin-Tait-Chetaev: dissipation cannot stabilise a maximum of the potential energy); the
    same items on two processes (sweep.run_many) give the same numbers."""
    import lagrangian_zoo as lz
    lin = linearization.linearize_paper(lz.load("twip_extender", cv=0.0, cc=0.0))
    ev = np.linalg.eigvals(lin.A)
    ev = ev[np.abs(ev) > studies.STRUCTURAL_ZERO]
    mirrored = np.sort_complex(-ev)
    np.testing.assert_allclose(np.sort_complex(ev), mirrored, rtol=0, atol=1e-6 * np.abs(ev).max())
    study = studies.damping_study(cv_values=(0.0, 0.1, 0.5, 2.0), simulate=False)
    ol = [r["open_loop"].real for r in study["cv"]]
    assert all(x > 0 for x in ol) and all(a > b for a, b in zip(ol, ol[1:]))
    assert study["cv"][1]["pid"].real < 0           # the five loops stabilise it at the default c_v
    from lagrangian_zoo.sweep import run_many
    items = [{"cv": 0.1}, {"cv": 0.5}]
    assert run_many(studies.damping_study_item, items, workers=2) == [studies.damping_study_item(i) for i in items]


@pytest.mark.slow
def test_exact_stick_slip_on_the_vehicle(mech):
    """balance_recovery with exact Coulomb friction at the four joints (adaptive, events; several
    joints coupled through the KKT rolling constraint): it switches modes, a stuck joint's velocity
    is exactly zero while stuck, and the energy balance closes (friction work -mu |v| while
    sliding, none while stuck): |E - E0 - W| < 1e-9 J (measured 3e-14 over 2 s)."""
    sc = mech.spec.scenario("balance_recovery", mech, coulomb="exact", t_final=1.0)
    tr = lz.run_scenario(mech, sc, integrator="adaptive", dt=5e-3)
    assert tr.energy_balance_error() < 1e-9
    iv = [mech.model.joints[mech.model.getJointId(j)].idx_v for j in ("link2_joint", "payload_joint")]
    assert (tr.v[1:, iv] == 0.0).any()          # some joint was held exactly at rest
    assert np.abs(tr.p[-1, 2]) < 0.05           # and it still balances
