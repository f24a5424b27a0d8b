"""twip: the two-wheeled self-balancing robot (lagrangian_zoo/mechanisms/twip/).

Hand values (NXTway-GS defaults; r = 0.04, d = 0.14, Mw = 0.03, Iw = 2.4e-5, M = 0.05, m = 0.6,
l = 0.072, IM = m l^2/3, Jyaw = 1.06e-3, wheel diametral inertia Mw (3 r^2 + w^2)/12, w = 0.02):
the upright, linearised sagittal dynamics are the cart-pendulum
    m_t v' + m l alpha'' = F,      m l v' + J alpha'' - m g l alpha = Q_alpha,
with m_t = M + 2 Mw + m + 2 (Iw + Jm)/r^2, J = m l^2 + IM, F = (tau_r + tau_l)/r and Q_alpha = 0 (slides:
torques between wheel and platform) or -(tau_r + tau_l) (body_motors: the motors react on the body);
open-loop poles +-sqrt(m_t m g l / (m_t J - (m l)^2)). The yaw is decoupled at upright:
I_z omega' = d/2 (tau_r - tau_l)/r, I_z = Ip + 2 (Mw + (Iw + Jm)/r^2)(d/2)^2 + 2 Mw (3 r^2 + w^2)/12 + Jyaw.
Jm = 1e-5 kg m^2 is NXTway-GS's motor rotor (gear ratio 1): stator in the body, rotor turning at the
wheel's rate relative to the body, so at the wheel's absolute rate: it adds to Iw.
"""
import math

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.control.reduced_linearization import linearize_reduced
from lagrangian_zoo.errors import ParameterError, StateError, UnknownNameError
from lagrangian_zoo.mechanisms.twip import control as twip_control
from lagrangian_zoo.mechanisms.twip import model as twip_model
from lagrangian_zoo.nullspace import max_contact_slip, reduced_acceleration, simulate_reduced
from lagrangian_zoo.simulate import simulate

P = dict(r=0.04, d=0.14, w=0.02, Mw=0.03, Iw=2.4e-5, M=0.05, m=0.6, l=0.072, IM=0.6 * 0.072**2 / 3, Jyaw=1.06e-3,
         g=9.81, Jm=1e-5)
P["Ip"] = P["M"] * P["d"] ** 2 / 12
M_T0 = P["M"] + 2 * P["Mw"] + P["m"] + 2 * P["Iw"] / P["r"] ** 2     # without the rotors
M_T = M_T0 + 2 * P["Jm"] / P["r"] ** 2
J_P = P["m"] * P["l"] ** 2 + P["IM"]
DET = M_T * J_P - (P["m"] * P["l"]) ** 2
I_Z = (P["Ip"] + 2 * (P["Mw"] + (P["Iw"] + P["Jm"]) / P["r"] ** 2) * (P["d"] / 2) ** 2
       + 2 * P["Mw"] * (3 * P["r"] ** 2 + P["w"] ** 2) / 12 + P["Jyaw"])


@pytest.fixture(scope="module")
def mechs():
    return {v: lz.load("twip", variant=v) for v in ("slides", "body_motors")}


def _random_state(mech, rng):
    p, pd = twip_model.paper_state(mech, *rng.uniform(-1, 1, 2), rng.uniform(-3, 3), rng.uniform(-1, 1),
                             *rng.normal(size=3), *rng.uniform(-3, 3, 2))
    return mech.to_model(p, pd)


def test_bad_input():
    for key in ("r", "d"):
        for bad in (0.0, -0.1):
            with pytest.raises(ParameterError, match=rf"'{key}' = {bad} m is not physical; allowed: > 0"):
                lz.load("twip", **{key: bad})
    with pytest.raises(ParameterError, match="w < d"):
        lz.load("twip", d=0.015)
    with pytest.raises(ParameterError, match=r"'Jm' = -1e-05 kg m\^2 is not physical; allowed: >= 0"):
        lz.load("twip", Jm=-1e-5)
    with pytest.raises(UnknownNameError,
                       match=r"unknown variant .* 'paper'.*allowed: body_motors, consistent, no_rotor, slides"):
        lz.load("twip", variant="paper")
    mech = lz.load("twip")
    p, pd = twip_model.paper_state(mech, v=0.3)
    pd[1] = 0.2  # sideways at heading 0: the wheels would slip
    with pytest.raises(StateError, match="violates rolling without slipping"):
        mech.spec.scenario("passive", mech, p0=p, pd0=pd)
    q, v = mech.to_model(p, pd)
    with pytest.raises(StateError, match="violates the plant's velocity constraints"):
        simulate(mech.plant(), q, v, 0.1)


def test_null_space_basis_is_the_slides_S_and_kkt_equals_null_space(mechs):
    """A S = 0, S of full column rank 3, S nu = the slides' rolling relations with d the full track
    (r theta_r' = v + d/2 omega); the KKT and null-space accelerations agree at 30 random states with
    random torques (1e-10 relative: round-off of 6 x 6 solves)."""
    rng = np.random.default_rng(0)
    for mech in mechs.values():
        plant, basis = mech.plant(), mech.reduced_basis()
        for _ in range(30):
            q, v = _random_state(mech, rng)
            S = basis.matrix(plant, q)
            assert np.abs(plant.constraint_matrix(q) @ S).max() < 1e-15
            assert np.linalg.matrix_rank(S) == 3
            nu = basis.reduce(v)
            p, pd = mech.from_model(q, S @ nu)
            vv, om = nu[0], nu[1]
            np.testing.assert_allclose(pd[3:5], [(vv + P["d"] / 2 * om) / P["r"], (vv - P["d"] / 2 * om) / P["r"]],
                                       atol=1e-13)
            np.testing.assert_allclose(pd[:2], [vv * math.cos(p[2]), vv * math.sin(p[2])], atol=1e-14)
            u = rng.normal(size=2) * 0.3
            a_kkt = plant.acceleration(q, v, u)
            _, a_null = reduced_acceleration(plant, basis, q, nu, u)
            np.testing.assert_allclose(a_kkt, a_null, rtol=0, atol=1e-10 * max(1.0, np.abs(a_kkt).max()))


def test_upright_linearisation_matches_the_hand_cart_pendulum(mechs):
    """Open-loop poles +-15.944 1/s for both variants (A is the same; only B differs) and the input
    columns of both variants against the hand model (central differences: 1e-7 relative)."""
    pole = math.sqrt(M_T * P["m"] * P["g"] * P["l"] / DET)
    assert pole == pytest.approx(15.9437, abs=1e-4)
    r = P["r"]
    ml = P["m"] * P["l"]
    hand_B = {"slides": (J_P / (r * DET), -ml / (r * DET)),
              "body_motors": ((J_P / r + ml) / DET, -(ml / r + M_T) / DET)}
    coords = twip_control.lqr_coordinates(mechs["slides"])
    for name, mech in mechs.items():
        lin = linearize_reduced(mech, "upright", coordinates=coords)
        assert lin.state_names == ("s", "theta", "alpha", "v", "omega", "alpha_dot")
        poles = lin.poles()
        np.testing.assert_allclose([poles[0].real, poles[-1].real], [-pole, pole], rtol=1e-7)
        assert np.abs(poles[1:-1]).max() < 1e-6   # four zero poles: s, theta, v, omega free
        bv, ba = hand_B[name]
        np.testing.assert_allclose(lin.B[3], [bv, bv], rtol=1e-7)
        np.testing.assert_allclose(lin.B[5], [ba, ba], rtol=1e-7)
        np.testing.assert_allclose(lin.B[4], np.array([1, -1]) * P["d"] / 2 / (r * I_Z), rtol=1e-7)
        assert lin.controllability_rank() == 6


def test_linear_controllability_loses_lateral_motion_and_the_wheel_invariants(mechs):
    """With all six paper coordinates and nu (9 states) the linearisation at upright has rank 6; the
    three functionals no input moves are y (lateral: the nonholonomic direction), x - r (theta_r +
    theta_l)/2 and theta - r (theta_r - theta_l)/d (hand: the rolling relations integrated at
    heading 0)."""
    r, d = P["r"], P["d"]
    for mech in mechs.values():
        lin = linearize_reduced(mech, "upright")
        assert lin.nx == 9 and lin.controllability_rank() == 6
        lost = lin.uncontrollable_directions()
        expected = [{"x": 1.0, "theta_r": -r / 2, "theta_l": -r / 2}, {"y": 1.0},
                    {"theta": 1.0, "theta_r": -r / d, "theta_l": r / d}]
        assert [set(w) for w in lost] == [set(w) for w in expected]
        for w, e in zip(lost, expected):
            for k in e:
                assert w[k] == pytest.approx(e[k], abs=1e-7)


def test_passive_conserves_energy_and_rolls(mechs):
    """passive, adaptive: |E(t) - E(0)| / E(0) < 1e-8 (no friction, no input; rolling forces do no
    work); contact points do not slip (< 1e-9 m/s)."""
    mech = mechs["slides"]
    tr = lz.run_scenario(mech, "passive", integrator="adaptive")
    E = tr.energy
    assert np.abs(E - E[0]).max() < 1e-8 * abs(E[0])
    plant = mech.plant(friction=False)
    assert max_contact_slip(plant, tr.q, tr.v) < 1e-9
    assert abs(tr.p[-1, 5]) > 1.0   # it fell


def test_kkt_and_null_space_trajectories_agree(mechs):
    """0.5 s of the passive fall, RK4 at 2 ms, both routes: S is constant in the planar root's
    body-frame velocities, so the two RK4 runs combine the same derivatives: 1e-11."""
    mech = mechs["body_motors"]
    sc = mech.spec.scenario("passive", mech, t_final=0.5)
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    plant, basis = mech.plant(friction=False), mech.reduced_basis()
    kkt = simulate(plant, q0, v0, 0.5, dt=2e-3)
    red = simulate_reduced(plant, basis, q0, basis.reduce(v0), 0.5, dt=2e-3)
    np.testing.assert_allclose(kkt["q"], red["q"], rtol=0, atol=1e-11)
    np.testing.assert_allclose(kkt["v"], red["v"], rtol=0, atol=1e-11)


def test_balance_recovers_from_a_tilt(mechs):
    """LQR (4 ms, torque limit 0.379 N m) from 0.15 rad at rest, 3 s (RK4 at the control period):
    upright within 1e-3 rad and back near its start (|s| < 5 mm)."""
    for mech in mechs.values():
        tr = lz.run_scenario(mech, "balance", t_final=3.0, dt=0.004)
        assert abs(tr.p[-1, 5]) < 1e-3 and abs(tr.pd[-1, 5]) < 1e-2
        s = mech.params["r"] * (tr.p[-1, 3] + tr.p[-1, 4]) / 2
        assert abs(s) < 5e-3


@pytest.mark.slow
def test_balance_pass_rate_from_seeded_tilts(mechs):
    """20 seeded tilts uniform in +-BALANCE_LIMIT (0.5 rad), both variants: all recover (the
    scenario's criterion: |alpha| < 1e-3 rad after 3 s)."""
    from scripts.twip_balance_pass_rate import pass_rate
    for mech in mechs.values():
        rate, results = pass_rate(mech, n=20, limit=twip_control.BALANCE_LIMIT, seed=0, t_final=3.0)
        assert rate == 1.0, results


@pytest.mark.slow
def test_drive_figure_eight_tracks_and_does_not_slip(mechs):
    """drive, the whole eight (20 s): position error to the reference < 0.03 m, contact-point slip <
    1e-9 m/s (measured ~1e-15: S is constant, so RK4 keeps v in its range), upright within 0.05 rad."""
    for mech in mechs.values():
        sc = mech.spec.scenario("drive", mech)
        tr = lz.run_scenario(mech, "drive", dt=0.004)
        x, y, _ = sc.reference.pose(tr.t)
        err = np.hypot(tr.p[:, 0] - x, tr.p[:, 1] - y)
        assert err.max() < 0.03
        assert max_contact_slip(mech.plant(), tr.q, tr.v) < 1e-9
        assert np.abs(tr.p[:, 5]).max() < 0.05


EXPECTED_STATUS = {
    "agrees": {"C_lateral", "C_right", "C_left", "S11", "S12", "S21", "S22", "S31", "S32", "S42", "S52", "Q_v",
               "y1dot", "y3dot", "y5dot"},
    "unreadable": {"S41", "S51"},
    "paper typo": {"K_w", "K_l", "U", "Q_omega", "EOM_omega", "y2dot", "y4dot", "y6", "y6dot"},
    # Q_alpha = 0: the motors react on the platform the root keeps level (variant slides; issue 19)
    "modelling assumption": {"K_p", "Q_alpha", "EOM_v", "EOM_alpha"},
}


@pytest.mark.slow
def test_slides_terms_against_pinocchio():
    """40 random states: every printed term classified as in the model card's errata, none
    unexplained. The d terms: the constraint rows agree with d the full track (wheels at +-d/2);
    the corrected reduced equations and first-order form equal Pinocchio's reduced dynamics in
    the variant slides_planar to round-off (1e-9 relative: double precision through 6 x 6 solves)."""
    from lagrangian_zoo import crosscheck
    rep = crosscheck.run_check("twip", n_states=40, seed=1)
    status = {t.term: t.status for t in rep.terms}
    assert {s: {k for k, v in status.items() if v == s} for s in EXPECTED_STATUS} == EXPECTED_STATUS
    for t in rep.terms:
        if t.term in ("EOM_v", "EOM_omega", "EOM_alpha", "y2dot", "y4dot", "y6dot"):
            assert t.comparisons.variant("slides_planar").corrected.max_rel < 1e-9, t.term
            assert t.comparisons.corrected_urdf.max_rel > 1e-3, t.term   # the consistent model differs
        if t.term in ("C_right", "C_left"):
            assert t.comparisons.printed_urdf.max_rel < 1e-12


def test_replay_traces_the_footprint_on_the_floor():
    """The replay draws the spec's replay_traces: base_footprint's path lies on the floor z = 0 and
    equals the trajectory's (x, y) (independent: the paper coordinates of the run)."""
    import base64

    import umsgpack

    from lagrangian_zoo.replay import replay_html, trace_points
    mech = lz.load("twip")
    tr = lz.run_scenario(mech, "passive", t_final=0.5)
    pts = trace_points(mech.model, tr.q, ("base_footprint",))["base_footprint"]
    np.testing.assert_allclose(pts[:, :2], tr.p[:, :2], atol=1e-14)
    assert np.abs(pts[:, 2]).max() == 0.0
    text = replay_html(tr, fps=20)
    cmds = text.split("var ZOO_COMMANDS = ", 1)[1].split(";\n", 1)[0]
    import json
    paths = [umsgpack.unpackb(base64.b64decode(c)).get("path", "") for c in json.loads(cmds)]
    assert any(p.endswith("trace_base_footprint") for p in paths)
    with pytest.raises(UnknownNameError, match="frame to trace"):
        trace_points(mech.model, tr.q, ("nowhere",))


@pytest.mark.parametrize("variant, tau, moment", [("consistent", (1.0, 0.0), 0.0), ("slides", (1.0, 0.0), 1.0),
                                                  ("slides", (0.1, 0.1), 0.2), ("body_motors", (0.1, 0.1), 0.0)])
def test_sky_hook_by_centroidal_momentum(variant, tau, moment):
    """Issue 19: at rest upright with torques tau at the wheels, the rate of change of the angular
    momentum about the wheel-contact line (pin.computeCentroidalMomentumTimeVariation, transported
    from the COM) is the moment of the external forces about that line. Gravity (COM above the line
    at upright) and the floor forces (on the line) have none: it is the root joint's. The default
    (motors in the body, NXTway-GS) needs none; the slides' motors on the level platform need
    tau_r + tau_l. lagrangian_zoo.supports reports the same moment."""
    import pinocchio as pin

    from lagrangian_zoo import supports
    mech = lz.load("twip", variant=variant)
    q, v = mech.to_model([0.0] * 6)
    a = mech.plant(friction=False).acceleration(q, v, tau)
    model, data = mech.model, mech.model.createData()
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    com = pin.centerOfMass(model, data, q)
    assert abs(com[0]) < 1e-12 and abs(com[1]) < 1e-12   # above the contact line (world y, on the floor)
    dL = data.dhg.angular + np.cross(com, data.dhg.linear)
    # the rotors are armature, not bodies: their angular momentum about the axle (+y), Jm theta_w' each
    # (gear ratio 1: they turn with the wheels), is not in Pinocchio's centroidal momentum
    wheels = [model.joints[model.getJointId(j)].idx_v for j in ("wheel_right_joint", "wheel_left_joint")]
    dL[1] += P["Jm"] * a[wheels].sum()
    assert dL[1] == pytest.approx(moment, abs=1e-12)
    w = supports.root_wrench(mech, q, v, tau, friction=False)
    assert w.residual_moment[1] == pytest.approx(moment, abs=1e-12)
    assert w.representable() == (moment == 0.0)


def _hand_upright_poles(rotor="coaxial", Jm=P["Jm"]):
    """Open-loop poles at upright of the planar pitch-drive (sympy, written here): x the distance
    rolled, alpha the pitch; L = 1/2 m_t0 x'^2 + m l cos(alpha) x' alpha' + 1/2 J alpha'^2 - m g l
    cos(alpha) + T_rotors, m_t0 without the rotors, and the two rotors' energy T_rotors read as
      "coaxial":  each rotor's absolute rate alpha' + n (x'/r - alpha') with n = 1 (stator in the body,
                  rotor on the wheel's axis): Jm (x'/r)^2, the rotor turning with its wheel;
      "yamamoto": NXTway-GS's 1/2 n^2 Jm (theta' - psi')^2 per motor, n = 1: Jm (x'/r - alpha')^2;
      "none":     0.
    The yaw (theta, omega) adds two zeros."""
    import sympy as sp
    t = sp.Symbol("t")
    x, al = sp.Function("x")(t), sp.Function("alpha")(t)
    m, l, g, r = P["m"], P["l"], P["g"], P["r"]
    rotor_rate = {"coaxial": al.diff(t) + (x.diff(t) / r - al.diff(t)), "yamamoto": x.diff(t) / r - al.diff(t),
                  "none": 0}[rotor]
    L = (sp.Rational(1, 2) * M_T0 * x.diff(t) ** 2 + m * l * sp.cos(al) * x.diff(t) * al.diff(t)
         + sp.Rational(1, 2) * J_P * al.diff(t) ** 2 - m * g * l * sp.cos(al) + Jm * rotor_rate ** 2)
    eqs = [sp.diff(L.diff(c.diff(t)), t) - L.diff(c) for c in (x, al)]
    qdd = sp.solve(eqs, [x.diff(t, 2), al.diff(t, 2)])
    X = [x, al, x.diff(t), al.diff(t)]
    f = [x.diff(t), al.diff(t), qdd[x.diff(t, 2)], qdd[al.diff(t, 2)]]
    y = sp.symbols("y0:4")
    sub = {X[3]: y[3], X[2]: y[2], X[1]: y[1], X[0]: y[0]}
    A = sp.Matrix([[sp.diff(fi.subs(sub), yj) for yj in y] for fi in f]).subs({yj: 0 for yj in y})
    poles = [complex(e) for e in np.linalg.eigvals(np.array(A, dtype=float))]
    return np.sort_complex(np.array(poles + [0j] * 2))


def test_rotor_inertia_poles_against_the_hand_linearisation():
    """Issue 19: the motor rotors (Jm = 1e-5 kg m^2, n = 1) are the wheel joints' armature. The
    upright poles of the reduced linearisation equal the hand (sympy) model with the coaxial rotor,
    +-15.944 1/s, not NXTway-GS's relative-rate reading (+-15.587) nor the model without rotors
    (+-16.148, also what Jm = 0 and variant no_rotor give). 1e-6 absolute on the poles: central
    differences of the KKT flow; the three readings differ by more than 0.2 1/s."""
    hand = {k: _hand_upright_poles(k)[-1].real for k in ("coaxial", "yamamoto", "none")}
    assert hand["coaxial"] == pytest.approx(15.9437, abs=1e-4)
    assert hand["yamamoto"] == pytest.approx(15.5875, abs=1e-4)
    assert hand["none"] == pytest.approx(16.1479, abs=1e-4)
    coords = twip_control.lqr_coordinates(lz.load("twip"))
    for kwargs, reading in (({}, "coaxial"), ({"variant": "slides"}, "coaxial"), ({"Jm": 0.0}, "none"),
                            ({"variant": "no_rotor"}, "none")):
        mech = lz.load("twip", **kwargs)
        poles = np.sort_complex(linearize_reduced(mech, "upright", coordinates=coords, friction=False).poles())
        np.testing.assert_allclose(poles.real, _hand_upright_poles(reading).real, atol=1e-6, err_msg=str(kwargs))
        np.testing.assert_allclose(poles.imag, 0.0, atol=1e-6)


def test_passive_with_rotors_conserves_the_hand_energy():
    """Passive run with the rotors (no friction, no input): the energy written here, the bodies'
    1/2 v_i^T I_i v_i (Pinocchio's spatial inertias, no armature) + 1/2 Jm (theta_r'^2 + theta_l'^2)
    + the potential, is conserved only if the integrators use ABA with the armature (without the
    rotor term the same runs drift by 3.8 % of E0 = 0.73 J: the wheels spin up as the body falls).
    Adaptive (Python ABA): 1e-8 relative, as the plain passive test (measured 2.6e-10); RK4 at 1 ms,
    single run and batch (both the compiled kernel): 1e-6 relative (measured 4.9e-8, RK4's truncation
    error over the fall)."""
    import pinocchio as pin

    from lagrangian_zoo.batch import simulate_batch
    mech = lz.load("twip", variant="body_motors")
    model, data = mech.model, mech.model.createData()
    wheels = [model.joints[model.getJointId(j)].idx_v for j in ("wheel_right_joint", "wheel_left_joint")]

    def energy(q, v):
        pin.forwardKinematics(model, data, q, v)
        bodies = sum(0.5 * model.inertias[i].vtiv(data.v[i]) for i in range(1, model.njoints))
        return bodies + 0.5 * P["Jm"] * float(v[wheels] @ v[wheels]) + pin.computePotentialEnergy(model, data, q)

    sc = mech.spec.scenario("passive", mech, t_final=1.0)
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    plant = mech.plant(friction=False)
    runs = {"adaptive": simulate(plant, q0, v0, 1.0, dt=1e-3, integrator="adaptive"),
            "rk4": simulate(plant, q0, v0, 1.0, dt=1e-3)}
    batch = simulate_batch(plant, q0, v0, 1.0, dt=1e-3)
    runs["batch"] = {"q": batch.q[:, 0], "v": batch.v[:, 0]}
    assert runs["rk4"]["path"].startswith("compiled") and batch.info["paths"].startswith("compiled")
    E0 = energy(q0, v0)
    assert 0.5 * P["Jm"] * float(v0[wheels] @ v0[wheels]) > 1e-4 * abs(E0)
    for name, res in runs.items():
        E = np.array([energy(q, v) for q, v in zip(res["q"], res["v"])])
        tol = 1e-8 if name == "adaptive" else 1e-6
        assert np.abs(E - E0).max() < tol * abs(E0), name


def test_cli_linearize_twip_in_reduced_coordinates(capsys):
    """`lagrangian-zoo linearize twip --json` (issue 19: it failed with 'not stabilisable (rank 6 of
    12)'): the constrained plant is linearised in its reduced state, the LQR is designed on it, and the
    open-loop poles ([re, im] pairs) are the hand model's +-15.944 1/s (with the coaxial rotors) and four
    zeros (1e-6: central differences of the KKT flow)."""
    import json

    from lagrangian_zoo.cli import main
    assert main(["linearize", "twip", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["state"] == ["s", "theta", "alpha", "v", "omega", "alpha_dot"]
    assert r["controllability_rank"] == 6 and r["unstable_poles"] == 1
    ol = np.sort_complex(np.array([complex(a, b) for a, b in r["open_loop_poles"]]))
    hand = _hand_upright_poles("coaxial")
    assert hand[-1].real == pytest.approx(15.9437, abs=1e-4)
    np.testing.assert_allclose(ol.real, hand.real, atol=1e-6)
    np.testing.assert_allclose(ol.imag, 0.0, atol=1e-6)
    assert max(z[0] for z in r["lqr_closed_loop_poles"]) < 0


def test_armature_hook_rejects_bad_values():
    """MechanismSpec.armature: one clear error naming the joint and what is allowed."""
    import dataclasses

    from lagrangian_zoo.errors import ModelError
    spec = lz.load("twip").spec
    with pytest.raises(UnknownNameError, match=r"unknown joint 'axle'"):
        lz.load(dataclasses.replace(spec, armature=lambda mech: {"axle": 1e-5}))
    for bad in (-1e-5, float("nan"), "a lot"):
        with pytest.raises(ModelError, match=r"armature of joint 'wheel_left_joint' = .*allowed: a finite number >= 0"):
            lz.load(dataclasses.replace(spec, armature=lambda mech, b=bad: {"wheel_left_joint": b}))
    with pytest.raises(ModelError, match=r"'root_joint' .* is not a 1-dof joint; a joint armature needs"):
        lz.load(dataclasses.replace(spec, armature=lambda mech: {"root_joint": 1e-5}))
