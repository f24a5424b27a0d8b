"""Every mechanism loads through every backend loader (Pinocchio RobotWrapper, yourdfpy, MuJoCo) with
the same joints, masses and kinetic energy; a missing optional backend names its install command.

Independent values: joint names and link masses are read from the URDF text itself (ElementTree),
not from any of the three loaders; the kinetic energy 1/2 v^T M v of MuJoCo's own mass matrix is
compared with Pinocchio's CRBA at random states (relative 1e-12: both sum the same products of
inertias; round-off only)."""
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.errors import BackendError, ZooError
from lagrangian_zoo.mjcf import export_mjcf
from lagrangian_zoo.mjcf.compare import StateMap

NAMES = lz.list_mechanisms()


@pytest.fixture(scope="module", params=NAMES)
def mech(request):
    return lz.load(request.param)


def urdf_facts(urdf: str):
    """(moving joint names, {link: mass}, {link: parent link}, {link: parent joint type}) from the text."""
    robot = ET.fromstring(urdf)
    masses = {}
    for link in robot.findall("link"):
        m = link.find("inertial/mass")
        masses[link.get("name")] = float(m.get("value")) if m is not None else 0.0
    parent, kind, moving = {}, {}, []
    for j in robot.findall("joint"):
        child = j.find("child").get("link")
        parent[child], kind[child] = j.find("parent").get("link"), j.get("type")
        if j.get("type") != "fixed":
            moving.append(j.get("name"))
    return moving, masses, parent, kind


def test_robot_wrapper(mech):
    rw = mech.robot_wrapper()
    assert isinstance(rw, pin.RobotWrapper)
    moving, masses, parent, kind = urdf_facts(mech.urdf)
    root = ["root_joint"] if mech.spec.root_joint else []
    assert list(rw.model.names[1:1 + len(root)]) == root             # the root joint first
    assert sorted(rw.model.names[1 + len(root):]) == sorted(moving)   # (Pinocchio's order: depth first)
    kinds = {None: None, "free_flyer": "JointModelFreeFlyer", "planar": "JointModelPlanar"}
    expected_root = kinds[mech.spec.root_joint]
    if expected_root:
        assert rw.model.joints[1].shortname() == expected_root
    robot = ET.fromstring(mech.urdf)
    assert len(rw.visual_model.geometryObjects) == len(robot.findall("link/visual"))
    # the URDF's collision shapes; with none (the zoo's URDFs), the visual shapes (issue 22)
    collisions = len(robot.findall("link/collision")) or len(robot.findall("link/visual"))
    assert len(rw.collision_model.geometryObjects) == collisions > 0
    assert np.array_equal(rw.model.gravity.linear, mech.model.gravity.linear)
    # a copy: changing it leaves the mechanism's model alone
    rw.model.gravity.linear = np.zeros(3)
    assert mech.model.gravity.linear[2] != 0
    # Pinocchio's body of each joint carries the URDF links welded to it (fixed joints)
    def welded_to(link):
        while link in parent and kind[link] == "fixed":
            link = parent[link]
        return link
    for jid in range(1, rw.model.njoints):
        child = next(f.name for f in rw.model.frames if f.parentJoint == jid and f.type == pin.FrameType.BODY)
        expected = sum(m for link, m in masses.items() if welded_to(link) == welded_to(child))
        assert rw.model.inertias[jid].mass == pytest.approx(expected, rel=1e-12)
    from pinocchio.visualize import MeshcatVisualizer
    MeshcatVisualizer(rw.model, rw.collision_model, rw.visual_model)   # accepted as is (no server started)


def test_yourdfpy(mech):
    robot = mech.yourdfpy()
    moving, masses, _, _ = urdf_facts(mech.urdf)
    assert sorted(j.name for j in robot.robot.joints if j.type != "fixed") == sorted(moving)
    assert {link.name: (link.inertial.mass if link.inertial is not None else 0.0)
            for link in robot.robot.links} == masses
    assert len(robot.scene.geometry) == len(ET.fromstring(mech.urdf).findall("link/visual"))


def test_mujoco(mech):
    import mujoco
    m = mech.mujoco()
    assert isinstance(m, mujoco.MjModel)
    moving, masses, _, _ = urdf_facts(mech.urdf)
    mj_joints = [m.joint(i).name for i in range(m.njnt)]
    assert sorted(n for n in mj_joints if not n.startswith("root_joint")) == sorted(moving)
    for link, mass in masses.items():                       # one body per URDF link, exact digits
        assert m.body(link).mass[0] == mass, link
    assert sum(masses.values()) == pytest.approx(
        sum(mech.model.inertias[j].mass for j in range(mech.model.njoints)), rel=1e-12)
    assert np.array_equal(m.opt.gravity, mech.model.gravity.linear)
    # kinetic energy of MuJoCo's mass matrix = Pinocchio's, random states
    exp = export_mjcf(mech)
    smap = StateMap(mech, m, exp)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(0)
    M = np.zeros((m.nv, m.nv))
    for _ in range(5):
        pin.seed(int(rng.integers(1 << 30)))
        lo, hi = mech.model.lowerPositionLimit.copy(), mech.model.upperPositionLimit.copy()
        big = ~np.isfinite(lo) | (np.abs(lo) > 1e10) | ~np.isfinite(hi) | (np.abs(hi) > 1e10)
        lo[big], hi[big] = -1.0, 1.0
        q = pin.randomConfiguration(mech.model, lo, hi)
        v = rng.uniform(-1, 1, mech.model.nv)
        d.qpos[:], d.qvel[:] = smap.to_mujoco(q, v)
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, M)
        ke_mj = 0.5 * d.qvel @ M @ d.qvel
        ke_pin = 0.5 * v @ pin.crba(mech.model, mech.data, q) @ v
        assert ke_mj == pytest.approx(ke_pin, rel=1e-12)
        q2, v2 = smap.from_mujoco(d.qpos, d.qvel)               # the state map round-trips
        np.testing.assert_allclose(pin.difference(mech.model, q, q2), 0, atol=1e-12)
        np.testing.assert_allclose(v2, v, atol=1e-12)


def test_missing_optional_backend_names_the_install_command(monkeypatch, rotary):
    monkeypatch.setitem(sys.modules, "mujoco", None)          # import mujoco -> ImportError
    with pytest.raises(BackendError, match=r'pip install "lagrangian-zoo\[mujoco\]"') as err:
        rotary.mujoco()
    assert isinstance(err.value, ZooError) and "\n" not in str(err.value)


def test_export_without_mujoco_still_writes_the_file(monkeypatch, tmp_path, capsys):
    from lagrangian_zoo.cli import main
    monkeypatch.setitem(sys.modules, "mujoco", None)
    assert main(["export", "rotary_pendulum", "--format", "mjcf", "-o", str(tmp_path / "r.xml")]) == 0
    out = capsys.readouterr().out
    assert 'not compiled: MuJoCo is not installed (pip install "lagrangian-zoo[mujoco]")' in out
    assert ET.fromstring((tmp_path / "r.xml").read_text()).tag == "mujoco"
