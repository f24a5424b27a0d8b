"""MJCF export (lagrangian_zoo.mjcf, `lagrangian-zoo export`): every mechanism's file compiles in
MuJoCo without warnings and carries what the spec declares; where MJCF says the model exactly, MuJoCo's
run of a passive or open-loop scenario agrees with lagrangian-zoo's; where it cannot (no-slip rolling,
creep, ...) the file says what it leaves out, and a wheeled mechanism's contact run stays near its
no-slip run.

Agreement tolerance: MuJoCo integrates the exported MJCF with its own dynamics (CRBA, RNE, passive
damping, actuator map, all computed from the file) and its RK4 at the library's RK4 step (1 ms), so the
two runs use the same scheme on the same ODE and differ by round-off amplified by the motion: measured
(rotary_pendulum, default parameters) 1e-13 rad over the 2 s torque test and 2e-10 rad over the 5 s
passive swing, asserted at 1e-8 rad. An error in any mass, inertia, axis, offset, damping, gravity or
actuator sign shows at 1e-3 or more (a 1e-6 relative change of one inertia moves the torque test by
> 1e-6 rad). A chaotic motion (a free-flyer tumbling for seconds) amplifies round-off: there the bound
adds what a 1e-12 change of the initial rates does to the library's own run (walking_leg's passive
tumble: 2e-12), still far below what a 1e-6 modelling error does. A floating root (free-flyer,
planar) is stepped by MuJoCo's RK4 in R^3 x SO(3) and by the library's in SE(3): the base translation
then differs by the integrators' error, which falls as dt^4 (walking_leg's passive tumble over 1 s:
7.5e-10 m at 0.2 ms, 4.8e-11 m at 0.1 ms; joints and orientation agree to 1e-13), so those runs are
compared at 0.25 ms (or the scenario's step if smaller) over 0.25 s (walking_leg, 0.05 ms: 1.7e-13).
"""
import functools
import math
import re
import sys
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.coordinates import joint_limit_violations
from lagrangian_zoo.inputs import Constant, PiecewiseConstant
from lagrangian_zoo.mjcf import compile_mjcf, export_mjcf
from lagrangian_zoo.mjcf.compare import body_positions, contact_slip, run_mujoco

NAMES = lz.list_mechanisms()
AGREE_RAD = 1e-8          # see the module docstring
PERTURB = 1e-12           # [rad/s or m/s] a change of the initial rates ~100x round-off, for chaotic motions
FLOATING_HORIZON_S = 0.25  # floating roots: compared over this long [s] ...
FLOATING_DT_S = 2.5e-4     # ... at this step [s] (or the scenario's, if smaller)
# Wheeled mechanisms (on a floor, with rolling constraints): MuJoCo rolls the wheels by soft contact
# with Coulomb friction (default solref/solimp, friction 1, implicitfast at the scenario's step), which
# creeps a little where lagrangian-zoo's constraint cannot slip at all, and whose compliance lets the
# base bob on the floor (a planar root gets a vertical slide, started at rest on the floor). Compared
# over the passive scenario, at most SLIP_HORIZON_S, until something other than a wheel touches the floor
# in MuJoCo (a falling body, which lagrangian-zoo does not model). Measured (merged locally): twip
# (rolling at 0.3 m/s, turning at 0.5 rad/s, the body falling from 0.1 rad) body frames within 0.36 mm
# over 0.26 s (the body reaches the floor then), contact slip at most 1.7 mm/s, 0.2 mm in all;
# twip_extender (payload thrown up its stroke at 1 m/s) 1.3 mm over 0.25 s, slip 0.15 mm/s. Asserted:
# within 5 mm, slip below 1 cm/s, over at least 0.1 s.
SLIP_HORIZON_S = 0.3
SLIP_DISTANCE_M = 5e-3
SLIP_SPEED_M_S = 1e-2
MIN_HORIZON_S = 0.1


@pytest.fixture(scope="module", params=NAMES)
def mech(request):
    return lz.load(request.param)


def urdf_joints(urdf):
    return {j.get("name"): j for j in ET.fromstring(urdf).findall("joint")}


def test_every_export_compiles_without_warnings(mech):
    import mujoco
    exp = export_mjcf(mech)
    model, warnings = compile_mjcf(exp.xml, mech.name)
    assert warnings == []
    data = mujoco.MjData(model)
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    from lagrangian_zoo.mjcf.compare import StateMap
    data.qpos[:], data.qvel[:] = StateMap(mech, model, exp).to_mujoco(*mech.to_model(sc.p0, sc.pd0))
    for _ in range(100):
        mujoco.mj_step(model, data)
    assert [int(w.number) for w in data.warning] == [0] * len(data.warning)
    assert np.all(np.isfinite(data.qpos))


def test_export_carries_what_the_spec_declares(mech):
    exp = export_mjcf(mech)
    doc = ET.fromstring(exp.xml)   # the leading comment is outside the root element
    joints = urdf_joints(mech.urdf)
    mj = {j.get("name"): j for j in doc.iter("joint")}
    for name, j in joints.items():
        dyn = j.find("dynamics")
        if j.get("type") == "fixed":
            assert name not in mj
            continue
        damping = float(dyn.get("damping", 0)) if dyn is not None else 0.0
        friction = float(dyn.get("friction", 0)) if dyn is not None else 0.0
        assert float(mj[name].get("damping", 0)) >= damping   # joint springs may add their damping
        assert float(mj[name].get("frictionloss", 0)) == friction
    motors = doc.findall("actuator/motor")
    assert [m.get("joint") for m in motors] == list(mech.spec.actuated)
    limits = (mech.spec.extras.get("control", {}) or {}).get("input_limits")
    for k, m in enumerate(motors):
        if limits is not None:
            lim = float(np.broadcast_to(limits, (len(motors),))[k])
            assert [float(x) for x in m.get("ctrlrange").split()] == [-lim, lim]
    g = [float(x) for x in doc.find("option").get("gravity").split()]
    assert g == [0.0, 0.0, -mech.params["g"]] if "g" in mech.params else g[2] < 0
    floors = [gm for gm in doc.iter("geom") if gm.get("name") == "floor"]
    assert len(floors) == (1 if exp.floor else 0)
    assert exp.floor == (mech.spec.extras.get("mjcf", {}).get("floor", mech.spec.root_joint is not None))
    # every omission and difference is in the comment at the top of the file
    head = exp.xml.split("-->")[0]
    for line in exp.omitted + exp.approximated:
        assert line.replace("--", "- -") in head
    assert ("LEFT OUT" in head) == bool(exp.omitted)
    # root joint
    if mech.spec.root_joint == "free_flyer":
        assert doc.find("worldbody/body/freejoint").get("name") == "root_joint"


def _open_loop(inputs) -> bool:
    return inputs is None or isinstance(inputs, (PiecewiseConstant, Constant))


@functools.lru_cache(maxsize=None)
def agreement_cases():
    """(mechanism, scenario) pairs whose model MJCF expresses exactly: nothing left out, open-loop
    inputs, no scenario force elements or prescribed motion, no Coulomb friction acting. They are
    compared without the floor (lagrangian-zoo's Plant has none; contact is compared for wheels below)."""
    cases = []
    for name in NAMES:
        mech = lz.load(name)
        exp = export_mjcf(mech)
        if exp.omitted or mech.spec.variant_allow.get(mech.variant):
            continue
        has_coulomb = bool(np.any(mech.model.friction))
        for sc_name in mech.spec.scenarios:
            sc = mech.spec.scenario(sc_name, mech)
            if _open_loop(sc.inputs) and not sc.elements and not (sc.friction and has_coulomb) \
                    and getattr(sc, "prescribed", None) is None \
                    and (sc.variant in (None, mech.variant)):
                cases.append((name, sc_name))
    return tuple(cases)


def test_mujoco_and_zoo_per_mechanism(mech):
    """Each mechanism is either compared exactly (agreement), or by its contact slip (wheeled), or
    its export lists what MJCF leaves out of its model: one of the three must hold."""
    exp = export_mjcf(mech)
    exact = [sc for name, sc in agreement_cases() if name == mech.name]
    extras = mech.spec.plant_extras(mech) if mech.spec.plant_extras else {}
    if exact:
        for sc in exact:
            _assert_agreement(mech, sc)
    elif exp.floor and extras.get("constraints"):
        res = contact_slip(mech, "passive" if "passive" in mech.spec.scenarios else None, t_final=SLIP_HORIZON_S)
        print(f"{mech.name}: {res}")
        assert res["contacts"] > 0, "MuJoCo run never touches the floor"
        assert res["horizon"] >= MIN_HORIZON_S, res
        assert res["distance"] < SLIP_DISTANCE_M, res
        assert res["slip_speed"] < SLIP_SPEED_M_S, res
    else:
        assert exp.omitted, f"{mech.name}: no exact scenario yet nothing listed as left out"
        # what MJCF does carry (bodies, joints, inertias, gravity, joint damping) must still be right
        _assert_rigid_bodies_agree(mech, exp)


def _assert_rigid_bodies_agree(mech, exp, n_states=3):
    """With the left-out elements absent on both sides, MuJoCo's forward dynamics of the exported
    file (limits and Coulomb friction off: MuJoCo's soft constraints, the library has none) equals
    Pinocchio's ABA with the URDF's damping, at random states: qacc = T a for the (constant,
    scalar joints only) velocity map T of StateMap. 1e-9 relative: both exact rigid-body algorithms
    (measured ~1e-13 on rail_vehicle); a 1e-6 change of one mass shows at ~1e-7."""
    import mujoco
    import pinocchio as pin

    from lagrangian_zoo.mjcf.compare import StateMap
    m, warnings = compile_mjcf(exp.xml)
    assert warnings == []
    smap, d = StateMap(mech, m, exp), mujoco.MjData(m)
    assert all(kind == "scalar" for kind, *_ in smap.slots), "a floating root: the velocity map is not constant"
    m.dof_frictionloss[:] = 0.0
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    model, data = mech.model, mech.model.createData()
    T = np.column_stack([smap.to_mujoco(pin.neutral(model), e)[1] for e in np.eye(model.nv)])
    rng = np.random.default_rng(2)
    for _ in range(n_states):
        q = pin.neutral(model) + rng.uniform(-0.05, 0.05, model.nq)
        v = rng.uniform(-1, 1, model.nv)
        d.qpos[:], d.qvel[:] = smap.to_mujoco(q, v)
        mujoco.mj_forward(m, d)
        a = pin.aba(model, data, q, v, -model.damping * v)
        np.testing.assert_allclose(d.qacc, T @ a, rtol=0, atol=1e-9 * np.abs(a).max())


def _assert_agreement(mech, sc_name):
    """MuJoCo's run within AGREE_RAD of the library's, plus what a change of PERTURB in the initial
    rates does to the library's own run (a chaotic motion amplifies round-off as it amplifies any
    perturbation). A floating root is stepped by MuJoCo's RK4 in R^3 x SO(3) and by the library's in
    SE(3): the two discrete maps differ in the base translation by RK4's error (measured to fall as
    dt^4), so those runs are compared at FLOATING_DT_S over at most FLOATING_HORIZON_S."""
    sc = mech.spec.scenario(sc_name, mech)
    dt, t_final = sc.dt, sc.t_final
    if mech.spec.root_joint is not None:
        dt, t_final = min(sc.dt, FLOATING_DT_S), min(sc.t_final, FLOATING_HORIZON_S)
    lib = lz.run_scenario(mech, sc_name, integrator="rk4", dt=dt, t_final=t_final)
    nudged = lz.run_scenario(mech, replace(sc, pd0=np.asarray(sc.pd0, dtype=float) + PERTURB), integrator="rk4",
                             dt=dt, t_final=t_final)
    sensitivity = np.abs(nudged.p - lib.p).max()
    assert joint_limit_violations(mech.model, lib.q) == []   # MuJoCo would enforce the limits, Pinocchio not
    r = run_mujoco(mech, sc_name, timestep=dt, integrator="RK4", floor=False, t_final=t_final)
    m2 = r["mech"]                                            # with the scenario's parameters
    assert len(r["t"]) == len(lib.t)
    err = np.abs(body_positions(m2, r["q"]) - body_positions(m2, lib.q)).max()
    p_mj, _ = m2.coordinates.from_trajectory(m2.model, r["q"], r["v"], r["t"])
    err_p = np.abs(p_mj - lib.p).max()
    print(f"{mech.name}/{sc_name} ({t_final:g} s, RK4 {dt:g} s): max |p_mujoco - p_zoo| = {err_p:.2e}, body frames "
          f"{err:.2e} m; a {PERTURB:g} change of the initial rates moves the zoo's run by {sensitivity:.2e}")
    assert err_p < AGREE_RAD + sensitivity
    assert err < AGREE_RAD + sensitivity
    assert np.abs(r["v"] - lib.v).max() < 1e3 * (AGREE_RAD + sensitivity)   # rates: the same bound per second


def test_rotary_pendulum_paper_torque_test_in_mujoco(rotary, torque_test):
    """The paper's section-4 torque test in MuJoCo (RK4, 1 ms: the library's default) ends where the
    library's ends, to AGREE_RAD; and against the adaptive DOP853 run (rtol 1e-10) MuJoCo's RK4 at
    0.1 ms agrees to 1e-7 rad (RK4's error at 0.1 ms: measured 1.1e-9 rad)."""
    r = run_mujoco(rotary, "paper_torque_test", timestep=1e-3, integrator="RK4")
    np.testing.assert_allclose(r["q"][-1], torque_test.q[-1], atol=AGREE_RAD)
    fine = run_mujoco(rotary, "paper_torque_test", timestep=1e-4, integrator="RK4")
    ad = lz.run_scenario(rotary, "paper_torque_test", integrator="adaptive")
    p_fine, _ = rotary.coordinates.from_trajectory(rotary.model, fine["q"][::10], fine["v"][::10], fine["t"][::10])
    assert np.abs(p_fine - ad.p).max() < 1e-7


def test_free_flyer_state_map_against_mujoco():
    """A free-flying toy (tests/models/free_flyer_arm_slider.urdf: unaligned axis, rotated inertia)
    drops for 0.5 s: MuJoCo's free joint (world linear velocity, (w, x, y, z) quaternion) and
    Pinocchio's (body-frame velocity, (x, y, z, w)) give the same body positions to 1e-10 m with RK4
    at 1 ms (measured 1.4e-14 m): checks the free-flyer state map and the export of an unaligned axis
    and a rotated inertia."""
    sys.path.insert(0, str(Path(__file__).parent))
    from test_custom_spec import make_spec
    mech = lz.load(replace(make_spec(), extras={"mjcf": {"floor": False}}))
    lib = lz.run_scenario(mech, "drop")
    assert joint_limit_violations(mech.model, lib.q) == []
    r = run_mujoco(mech, "drop", timestep=lib.dt, integrator="RK4")
    assert np.abs(body_positions(mech, r["q"]) - body_positions(mech, lib.q)).max() < 1e-10
    # and the body really moves: it falls g t^2 / 2 = 1.2 m
    assert body_positions(mech, lib.q)[-1, 0, 2] - body_positions(mech, lib.q)[0, 0, 2] == pytest.approx(
        -0.5 * 9.81 * 0.25, abs=0.05)


def test_planar_root_against_mujoco():
    """A body on a planar root joint (tests/models/skate_body.urdf, centre of mass 0.15 m off the
    joint) spinning and sliding, no floor: MuJoCo's slide x, slide y, hinge z (world rates) against
    Pinocchio's planar joint (body-frame velocity), both RK4 at 1 ms, give the same positions to
    1e-10 m; independently, the centre of mass moves on a straight line at constant speed (free motion)."""
    import mujoco
    import pinocchio as pin

    from lagrangian_zoo.coordinates import JointCoordinateMap
    from lagrangian_zoo.mjcf.compare import StateMap
    from lagrangian_zoo.simulate import simulate
    from lagrangian_zoo.spec import MechanismSpec, Scenario
    model = Path(__file__).parent / "models" / "skate_body.urdf"
    spec = MechanismSpec(
        name="toy_planar", title="toy", paper="none", xacro=model, parameters=(),
        coordinates=JointCoordinateMap((), ()), actuated=(), root_joint="planar",
        scenarios={"glide": lambda m: Scenario("glide", "free glide", p0=[], pd0=[], t_final=0.5, friction=False)},
        default_scenario="glide", extras={"mjcf": {"floor": False}})
    mech = lz.load(spec)
    exp = export_mjcf(mech)
    assert exp.joint_map["root_joint"] == ["root_joint_x", "root_joint_y", "root_joint_yaw"]
    m, _ = compile_mjcf(exp.xml)
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    smap = StateMap(mech, m, exp)
    q0 = np.array([0.1, -0.2, math.cos(0.4), math.sin(0.4)])
    v0 = np.array([0.5, 0.2, 1.5])   # body frame
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = smap.to_mujoco(q0, v0)
    Q = [q0]
    for _ in range(500):
        mujoco.mj_step(m, d)
        Q.append(smap.from_mujoco(d.qpos, d.qvel)[0])
    lib = simulate(mech.plant(friction=False), q0, v0, 0.5, dt=1e-3)
    assert np.abs(body_positions(mech, np.array(Q)) - body_positions(mech, lib["q"])).max() < 1e-10
    data = mech.model.createData()
    com = np.array([pin.centerOfMass(mech.model, data, q) for q in Q])
    np.testing.assert_allclose(com, com[0] + np.outer(np.linspace(0, 1, len(Q)), com[-1] - com[0]), atol=1e-12)
    assert np.linalg.norm(com[-1] - com[0]) > 0.1


# --------------------------------------------------------------------------------------------------
# the command line and bad input
# --------------------------------------------------------------------------------------------------

def run_cli(*argv):
    from lagrangian_zoo.cli import main
    return main(list(argv))


def test_cli_export_urdf_and_mjcf(tmp_path, capsys):
    assert run_cli("export", "rotary_pendulum", "-o", str(tmp_path / "r.urdf"), "--set", "m3=0.05") == 0
    # the URDF as built, with one comment saying it has no root joint (a fixed base): tests/test_export_load.py
    text = (tmp_path / "r.urdf").read_text()
    assert re.sub(r"<!-- This URDF has no root joint[^\n]*-->\n", "", text) == lz.load("rotary_pendulum", m3=0.05).urdf
    assert run_cli("export", "rotary_pendulum", "--format", "mjcf", "--set", "m3=0.05",
                   "-o", str(tmp_path / "sub" / "r.xml")) == 0
    out = capsys.readouterr().out
    assert "MuJoCo compiles it: nq = 3, nv = 3, nu = 2, no warnings" in out
    import mujoco
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "sub" / "r.xml"))
    assert m.body("pendulum").mass[0] == 0.05
    assert "Parameters: m3 = 0.05." in (tmp_path / "sub" / "r.xml").read_text()


@pytest.mark.parametrize("argv, message", [
    (("--format", "sdf"), "unknown export format 'sdf'; allowed: urdf, mjcf"),
    (("--set", "m3=-1"), "parameter 'm3' = '-1' kg is not physical"),
])
def test_cli_export_bad_input(tmp_path, capsys, argv, message):
    assert run_cli("export", "rotary_pendulum", *argv, "-o", str(tmp_path / "x.xml")) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "x.xml").exists()


def test_cli_export_unwritable_output(tmp_path, capsys):
    """Outputs no one can write, root included (CI runs as root, for whom a read-only folder is
    writable): a file standing where a parent folder should be, one level and two levels up, a
    folder given as the output file, and /dev/full."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    for fmt, out in (("mjcf", blocker / "x.xml"), ("urdf", blocker / "sub" / "x.urdf")):
        assert run_cli("export", "rotary_pendulum", "-f", fmt, "-o", str(out)) == 2
        err = capsys.readouterr().err
        assert f"{blocker} is a file, not a folder" in err and err.count("\n") == 1, err
        assert not out.exists() and blocker.read_text() == ""
    assert run_cli("export", "rotary_pendulum", "-o", str(tmp_path)) == 2
    assert "is a folder; give a file name" in capsys.readouterr().err
    # a device every write to fails (ENOSPC), root or not: one line, and no temporary file left beside it
    before = set(Path("/dev").iterdir())
    assert run_cli("export", "rotary_pendulum", "-o", "/dev/full") == 2
    err = capsys.readouterr().err
    assert "No space left on device" in err and err.count("\n") == 1, err
    assert set(Path("/dev").iterdir()) == before


def test_springs_become_tendons_and_joint_stiffness(tmp_path):
    """Force elements MJCF says exactly: a SpringDamper between two links -> a spatial tendon, a
    JointSpring -> joint stiffness/springref/damping; MuJoCo's passive forces then equal the library's
    at random states (1e-12 relative: the same formulas). A SpringDamper to a frame that is not a link
    is listed as left out."""
    import mujoco
    import pinocchio as pin

    from lagrangian_zoo.forces import JointSpring, SpringDamper
    from lagrangian_zoo.mjcf.compare import StateMap
    sys.path.insert(0, str(Path(__file__).parent))
    from test_custom_spec import make_spec
    elements = [SpringDamper("base", "slider", k=40.0, c=0.3, l0=0.2), JointSpring("arm_joint", k=2.0, c=0.05,
                                                                                   theta0=0.1)]
    spec = replace(make_spec(), extras={"mjcf": {"floor": False}},
                   plant_extras=lambda mech: {"elements": list(elements)})
    mech = lz.load(spec)
    exp = export_mjcf(mech)
    assert not exp.omitted
    m, warnings = compile_mjcf(exp.xml)
    assert warnings == [] and m.ntendon == 1
    smap, d = StateMap(mech, m, exp), mujoco.MjData(m)
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = pin.randomConfiguration(mech.model, -np.ones(mech.model.nq), np.ones(mech.model.nq))
        q[3:7] /= np.linalg.norm(q[3:7])
        v = rng.uniform(-1, 1, mech.model.nv)
        d.qpos[:], d.qvel[:] = smap.to_mujoco(q, v)
        m.dof_damping[:] = 0.0
        m.dof_damping[[m.jnt_dofadr[m.joint("arm_joint").id]]] = 0.05     # the JointSpring's damper only
        m.dof_frictionloss[:] = 0.0
        mujoco.mj_forward(m, d)
        pin.computeAllTerms(mech.model, mech.data, q, v)
        pin.updateFramePlacements(mech.model, mech.data)
        zoo = sum(el.bind(mech.model).generalized_force(mech.model, mech.data, q, v, 0.0) for el in elements)
        # compare the force vectors: qvel = T v (T from StateMap, linear in v), so by virtual work the
        # library's generalised force is T^T qfrc_passive (a power alone would hide a force
        # orthogonal to v)
        T = np.column_stack([smap.to_mujoco(q, e)[1] for e in np.eye(mech.model.nv)])
        np.testing.assert_allclose(T.T @ d.qfrc_passive, zoo, rtol=0, atol=1e-10 * np.abs(zoo).max())
    spec2 = replace(spec, plant_extras=lambda mech: {"elements": [SpringDamper("base", "arm_joint", k=1.0)]})
    exp2 = export_mjcf(lz.load(spec2))
    assert any("SpringDamper" in s for s in exp2.omitted)
