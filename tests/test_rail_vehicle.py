"""rail_vehicle: suspension force elements, static equilibrium, wheel-rail contact (Hertz, Kalker),
kinematic wavelength of a free wheelset, hunting below/above the critical speed, energy, replay
scene, bad input.

Tolerances: finite differences of step 1e-6 on forces of ~1e5 N: round-off ~eps |F| / h ~ 2e-5 N,
truncation ~h^2 |F'''| negligible: 1e-6 relative to the force scale. Virtual links (28 g in all,
6e-7 of the vehicle; 9 g of them hang from the track frame's y joints, not from the z joints, and
are carried by the track directly) bound the weight balance: 1e-6 relative.
"""
import math

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo import modes as M
from lagrangian_zoo.cli import main
from lagrangian_zoo.errors import ParameterError, ZooError
from lagrangian_zoo.forces import Bushing
from lagrangian_zoo.mechanisms.rail_vehicle import studies
from lagrangian_zoo.mechanisms.rail_vehicle.contact import hertz_ellipse, kalker
from lagrangian_zoo.mechanisms.rail_vehicle.model import contact_elements, index, suspension_elements
from lagrangian_zoo.mechanisms.rail_vehicle.scenarios import V_ABOVE, V_BELOW
from lagrangian_zoo.plant import Plant


@pytest.fixture(scope="module")
def mech():
    return lz.load("rail_vehicle")


@pytest.fixture(scope="module")
def q_static(mech):
    return M.static_equilibrium(mech.plant(), pin.neutral(mech.model))


def _random_q(model, rng, scale=0.05):
    return pin.integrate(model, pin.neutral(model), rng.uniform(-scale, scale, model.nv))


def test_bushing_forces_are_virtual_work_of_its_energy_and_dissipation(mech):
    """Q_spring = -dV/dq and Q_damper = -dD/dv (central differences) for every suspension element,
    the secondary's rotational (anti-roll) part included, at random configurations and rates."""
    model, data = mech.model, mech.model.createData()
    rng = np.random.default_rng(1)
    els = [e.bind(model) for e in suspension_elements({**mech.params, "cz_cb": 3e4, "cy_cb": 2e4})]
    h = 1e-6
    for _ in range(2):
        q = _random_q(model, rng)
        v = rng.uniform(-0.5, 0.5, model.nv)

        def V(qq):
            pin.forwardKinematics(model, data, qq)
            pin.updateFramePlacements(model, data)
            return sum(e.potential_energy(model, data, qq) for e in els)

        def D(qq, vv):
            pin.computeJointJacobians(model, data, qq)
            pin.updateFramePlacements(model, data)
            return sum(e.dissipation(model, data, qq, vv) for e in els)

        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        total = sum(e.generalized_forces(model, data, q, v, 0.0)[0] for e in els)
        spring = sum(e.generalized_forces(model, data, q, v, 0.0)[1] for e in els)
        gradV = np.array([(V(pin.integrate(model, q, h * e)) - V(pin.integrate(model, q, -h * e))) / (2 * h)
                          for e in np.eye(model.nv)])
        gradD = np.array([(D(q, v + h * e) - D(q, v - h * e)) / (2 * h) for e in np.eye(model.nv)])
        scale = np.max(np.abs(spring))
        np.testing.assert_allclose(spring, -gradV, atol=1e-6 * scale)
        np.testing.assert_allclose(total - spring, -gradD, atol=1e-6 * np.max(np.abs(total - spring)))
        # the damper's power is -2 D (Rayleigh)
        assert float((total - spring) @ v) == pytest.approx(-2 * D(q, v), rel=1e-9)


def test_bushing_rejects_negative_coefficients(mech):
    with pytest.raises(ParameterError, match="k = "):
        Bushing("cb2_L_a", "cb2_L_b", k=(1.0, -2.0, 0.0)).bind(mech.model)


def test_static_equilibrium_wheel_loads_sum_to_the_weight(mech, q_static):
    model, data = mech.model, mech.model.createData()
    pin.computeJointJacobians(model, data, q_static)
    pin.updateFramePlacements(model, data)
    contacts = [e.bind(model) for e in contact_elements(mech.params)]
    Fz = np.array([e.forces(model, data, np.zeros(model.nv), 0.0)[0][2] for e in contacts])
    p = mech.params
    weight = p["g"] * (p["m_c"] + 2 * p["m_b"] + 2 * p["m_bf"] + 4 * p["m_w"])
    assert Fz.sum() == pytest.approx(weight, rel=1e-6)
    assert np.all(Fz > 0)
    # symmetric vehicle: the eight wheel loads are equal (N0 each), to the same tolerance
    np.testing.assert_allclose(Fz, p["N0"], rtol=1e-6)
    # sag by hand: the car body and bolsters sink through 4 secondary and 8 primary springs in series
    # (plus the side bearings and the Hertz springs, the springs being linear along z)
    z1 = lz.load("rail_vehicle").from_model(q_static)[0][index("z1")]
    W_top = p["g"] * (p["m_c"] + 2 * p["m_b"])
    W_bogie = W_top + 2 * p["g"] * p["m_bf"]
    W_car = p["g"] * p["m_c"]   # only the car body's weight passes the side bearings
    sag = (W_top / (4 * p["kz_s"]) + W_car / (4 * p["kz_cb"]) + W_bogie / (8 * p["kz_p"])
           + weight / (8 * p["kc"]))
    assert -z1 == pytest.approx(sag, rel=1e-6)


def test_hertz_circle_limit_and_kalker_table():
    """Equal curvatures: Hertz's closed form for a sphere on a plane, a^3 = 3 N R / (4 E*),
    delta = a^2 / R, E* = E / (2 (1 - nu^2)) (Johnson 1985, eqs. 4.22-4.23)."""
    N, R, E, nu = 5e4, 0.4, 2.1e11, 0.25
    h = hertz_ellipse(N, 1 / (2 * R), 1 / (2 * R), E, nu)
    a = (3 * N * R / (4 * E / (2 * (1 - nu ** 2)))) ** (1 / 3)
    assert h["a"] == pytest.approx(a, rel=1e-12) and h["b"] == pytest.approx(a, rel=1e-12)
    assert h["delta"] == pytest.approx(a * a / R, rel=1e-12)
    # nearly equal curvatures: continuous with the circle (the elliptic branch), to first order
    h2 = hertz_ellipse(N, 1 / (2 * R), 1.001 / (2 * R), E, nu)
    assert h2["a"] > h2["b"] and h2["a"] * h2["b"] == pytest.approx(a * a, rel=2e-3)
    # benchmark wheel: Kalker's C at a/b ~ 1.33 lies between the table's 1.25 and 1.43 columns
    k = kalker(lz.load("rail_vehicle").params)
    assert 1.25 < k["a_over_b"] < 1.43 and 4.36 < k["C11"] < 4.54 and 3.99 < k["C22"] < 4.21


WHEELSET_URDF = """<robot name="wheelset"><link name="track"/>
  <link name="ly"><inertial><mass value="1e-3"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/>
  </inertial></link>
  <link name="lz"><inertial><mass value="1e-3"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/>
  </inertial></link>
  <link name="lyaw"><inertial><mass value="1e-3"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/>
  </inertial></link>
  <link name="ws"><inertial><mass value="{m}"/><inertia ixx="{I}" iyy="112" izz="{I}" ixy="0" ixz="0" iyz="0"/>
  </inertial></link>
  <link name="wheelset6_contact_L"/><link name="wheelset6_contact_R"/>
  <joint name="y" type="prismatic"><parent link="track"/><child link="ly"/><origin xyz="0 0 {r0}"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="ly"/><child link="lz"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="yaw" type="revolute"><parent link="lz"/><child link="lyaw"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="roll" type="revolute"><parent link="lyaw"/><child link="ws"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="cl" type="fixed"><parent link="ws"/><child link="wheelset6_contact_L"/>
    <origin xyz="0 {l0} -{r0}"/></joint>
  <joint name="cr" type="fixed"><parent link="ws"/><child link="wheelset6_contact_R"/>
    <origin xyz="0 -{l0} -{r0}"/></joint>
</robot>"""


def test_free_wheelset_kinematic_wavelength():
    """Klingel (1883): a free coned wheelset rolling at V sways with wavelength 2 pi sqrt(r0 l0 / lam),
    i.e. angular frequency V sqrt(lam / (r0 l0)); the creep forces' inertial correction is of order
    (m V / f22 * w)^2 ~ 1e-7 at V = 5 m/s, so 1e-4 relative."""
    p = lz.load("rail_vehicle").params
    model = pin.buildModelFromXML(WHEELSET_URDF.format(m=p["m_w"], I=p["Izz_w"], r0=p["r0"], l0=p["l0"]))
    for lam, V in ((0.1, 5.0), (0.2, 3.0)):
        els = [e for e in contact_elements({**p, "lam": lam, "V": V}) if e.frame.startswith("wheelset6")]
        plant = Plant(model, B=np.zeros((model.nv, 0)), elements=els)
        q = M.static_equilibrium(plant, pin.neutral(model))
        s = M.second_order(plant, q).eigenvalues()
        w_kin = V * math.sqrt(lam / (p["r0"] * p["l0"]))
        low = s[(np.abs(s.imag) > 0) & (np.abs(s) < 10 * w_kin)]
        assert np.min(np.abs(np.abs(low.imag) - w_kin)) < 1e-4 * w_kin


CRITICAL_SPEED_REGRESSION = 82.30     # [m/s] at lam = 0.15, default parameters (regression value, see below)


@pytest.mark.slow
def test_critical_speed_cli_and_lateral_kick_bracket(tmp_path, capsys):
    """The critical speed on a coarse grid with the CLI; the scenarios' speeds lie below and above it."""
    plot = tmp_path / "damping.png"
    assert main(["critical-speed", "rail_vehicle", "--conicity", "0.15", "--speeds", "76:90:2",
                 "--plot", str(plot), "--json"]) == 0
    import json
    out = json.loads(capsys.readouterr().out)
    vc = out["critical_speed"]
    assert V_BELOW < vc < V_ABOVE and plot.stat().st_size > 1000
    # a regression value, not an independent one: what this model gave when the scenarios' speeds
    # were set (model card, 2026); it guards against unnoticed changes of the linearisation
    assert vc == pytest.approx(CRITICAL_SPEED_REGRESSION, abs=0.5)
    d = [r["min_damping_ratio"] for r in out["sweep"]]
    assert d[0] > 0 > d[-1]
    # the independent check beside it: the mode that loses its damping at vc is kinematic hunting.
    # A wheelset guided by its bogie cannot sway faster than a free one (Klingel 1883: angular
    # frequency V sqrt(lam / (r0 l0))) and, the bogie frame being nearly rigid in yaw (2 kx_p b1^2 =
    # 63 MN m/rad), no slower than a rigid bogie of semi-wheelbase a (Wickens, "Fundamentals of Rail
    # Vehicle Dynamics", 2003: V sqrt(lam / (r0 l0 (1 + a^2 / l0^2)))). Creep forces and inertia move
    # the frequency between these bounds, not outside them.
    mech = lz.load("rail_vehicle", lam=0.15)
    p = mech.params
    row = M.stability_sweep(mech, "V", [1.001 * vc])[0]
    s = row["eigenvalues"]
    f_hunt = abs(s[np.argmax(s.real)].imag) / (2 * math.pi)
    f_free = vc * math.sqrt(0.15 / (p["r0"] * p["l0"])) / (2 * math.pi)
    f_bogie = f_free / math.sqrt(1 + p["a"] ** 2 / p["l0"] ** 2)
    assert row["max_real"] > 0 and f_bogie < f_hunt < f_free, (f_bogie, f_hunt, f_free)


def test_studies_critical_speed_and_hunting_frequency():
    """studies.critical_speed bisected between the lateral_kick scenarios' speeds finds the sign change
    inside (the slow test below shows by simulation that the kick decays at V_BELOW and grows at
    V_ABOVE), and studies.hunting_frequency just above it lies between the two textbook bounds of
    kinematic hunting: Wickens' rigid bogie V sqrt(lam / (r0 l0 (1 + a^2 / l0^2))) and Klingel's
    free wheelset V sqrt(lam / (r0 l0)) (divided by 2 pi; measured 4.37 < 4.86 < 8.64 Hz)."""
    mech = lz.load("rail_vehicle", lam=0.15)
    p = mech.params
    vc, _ = studies.critical_speed(mech, [V_BELOW, V_ABOVE])
    assert vc is not None and V_BELOW < vc < V_ABOVE
    f_hunt = studies.hunting_frequency(mech, 1.001 * vc)
    f_free = 1.001 * vc * math.sqrt(0.15 / (p["r0"] * p["l0"])) / (2 * math.pi)
    f_bogie = f_free / math.sqrt(1 + p["a"] ** 2 / p["l0"] ** 2)
    assert f_bogie < f_hunt < f_free, (f_bogie, f_hunt, f_free)


@pytest.mark.slow
def test_lateral_kick_decays_below_and_grows_above_critical_speed(mech, scenario_run):
    y6 = index("y6")
    below = lz.run_scenario(mech, "lateral_kick_below")
    above = scenario_run(mech, "lateral_kick_above")   # a demo scenario: its run is shared (conftest)
    n = len(below.t) // 5
    d_below = np.abs(below.p[-n:, y6] - below.p[0, y6] + 0.002).max()
    assert np.abs(below.p[-n:, y6]).max() < 0.1 * 0.002
    assert np.abs(above.p[-n:, y6]).max() > 5 * 0.002
    assert d_below > 0


@pytest.mark.slow
def test_static_scenario_settles_to_the_equilibrium(mech, q_static):
    """Dropped from the unloaded position, the vehicle settles: after 8 s the car body is within 1 mm
    of the static solution and the wheel loads sum to the weight within 1 % (the remaining bounce,
    decayed by exp(-zeta w t) ~ 1e-3 of the 0.23 m drop, accounts for ~6e-4)."""
    tr = lz.run_scenario(mech, "static")
    q = tr.q[-1]
    model, data = mech.model, mech.model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Fz = sum(e.bind(model).forces(model, data, np.zeros(model.nv), 0.0)[0][2]
             for e in contact_elements(mech.params))
    p = mech.params
    assert Fz == pytest.approx(p["g"] * (p["m_c"] + 2 * p["m_b"] + 2 * p["m_bf"] + 4 * p["m_w"]), rel=1e-2)
    z1 = index("z1")
    assert tr.p[-1, z1] == pytest.approx(mech.from_model(q_static)[0][z1], abs=1e-3)


def test_passive_conserves_energy(mech):
    tr = lz.run_scenario(mech, "passive", t_final=0.05, integrator="adaptive")
    E = tr.energy
    assert np.max(np.abs(E - E[0])) / np.max(np.abs(E)) < 1e-8
    assert tr.params["V"] == 0.0 and tr.params["cz_s"] == 0.0


def test_vertical_bump_energy_balance_counts_the_rail_work(mech):
    """The rising rail does work on the wheels: the contact spring is external then, and
    E(t) - E(0) = W (dampers + rail) to integration accuracy (adaptive: ~1e-8 J of ~1e6 J)."""
    sc = mech.spec.scenario("vertical_bump", mech, speed=40.0)
    tr = lz.run_scenario(mech, sc, t_final=0.06, integrator="adaptive")
    assert tr.energy_balance_error() < 1e-9 * np.max(np.abs(tr.energy))
    assert np.max(np.abs(tr.work_external)) > 1.0   # the bump has been met (front wheelset at 25 ms)


def test_replay_draws_the_rails(mech, tmp_path):
    import base64

    import umsgpack

    from lagrangian_zoo.replay import replay_html
    traj = lz.run_scenario(mech, "lateral_kick", t_final=0.02)
    html = replay_html(traj, fps=30, mech=mech)
    import json
    import re
    cmds = json.loads(re.search(r"var ZOO_COMMANDS = (\[.*?\]);", html).group(1))
    objects = [umsgpack.unpackb(base64.b64decode(c)) for c in cmds]
    paths = [o.get("path", "") for o in objects if o.get("type") == "set_object"]
    assert "/meshcat/zoo/scene_rail_L" in paths and "/meshcat/zoo/scene_rail_R" in paths
    assert sum(p.startswith("/meshcat/zoo/scene_sleeper_") for p in paths) == 101


@pytest.mark.parametrize("override", [{"kz_s": -1.0}, {"cy_s": -5.0}, {"V": -1.0}, {"lam": 0.0},
                                      {"lam": 1.0}, {"lam": 1.5}])
def test_bad_parameters(override):
    with pytest.raises(ParameterError) as err:
        lz.load("rail_vehicle", **override)
    assert len(str(err.value).splitlines()) == 1


def test_bad_input_cli_and_scenarios(mech, capsys):
    assert main(["critical-speed", "rail_vehicle", "--conicity", "1.5"]) == 2
    assert "conicity" in capsys.readouterr().err
    assert main(["critical-speed", "rail_vehicle", "--speeds=-5:10:3"]) == 2
    assert main(["critical-speed", "rotary_pendulum"]) == 2
    with pytest.raises(ZooError, match="speed"):
        mech.spec.scenario("lateral_kick", mech, speed=-3.0)
