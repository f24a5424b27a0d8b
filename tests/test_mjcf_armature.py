"""Armature in the MJCF export: a non-zero Pinocchio ``model.armature`` entry of a one-velocity
joint is written as that joint's MuJoCo ``armature`` (both add it to the joint's diagonal of the
mass matrix: a rotor's reflected inertia, gear^2 * J_rotor).

Checked against MuJoCo: the exported file's mass matrix (mj_fullM) and forward dynamics (mj_forward
qacc) equal Pinocchio's CRBA and ABA with the armature, at random states, to 1e-9 relative (both
exact rigid-body algorithms; measured ~1e-15). A negative control (the same file with the attribute
deleted) must miss by far more: the armatures chosen here are a few percent of the joints' own
inertia, so the miss is ~1e-2 relative."""
import re

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.mjcf import compile_mjcf, export_mjcf
from lagrangian_zoo.mjcf.compare import StateMap

REL = 1e-9   # see the module docstring


@pytest.fixture(scope="module")
def geared():
    """rotary_pendulum with a rotor armature on its two joints (values of the order of a small DC
    motor's rotor through a low gear: chosen for the test, not from a data sheet)."""
    mech = lz.load("rotary_pendulum")
    mech.model.armature[:] = 0.0
    mech.model.armature[0] = 2.5e-4   # [kg m^2] on the arm joint
    mech.model.armature[1] = 4.0e-5   # [kg m^2] on the pendulum joint
    mech.data = mech.model.createData()
    return mech


def _mismatch(mech, xml, n_states=4) -> float:
    """Largest relative difference, over random states, between MuJoCo's (M, qacc) of ``xml`` and
    Pinocchio's (CRBA, ABA with URDF damping) mapped by StateMap's velocity map T (scalar joints)."""
    m, warnings = compile_mjcf(xml)
    assert warnings == []
    m.dof_frictionloss[:] = 0.0
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT   # MuJoCo's soft limits: the library has none
    exp = export_mjcf(mech)
    smap, d = StateMap(mech, m, exp), mujoco.MjData(m)
    model, data = mech.model, mech.model.createData()
    T = np.column_stack([smap.to_mujoco(pin.neutral(model), e)[1] for e in np.eye(model.nv)])
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(n_states):
        q = pin.integrate(model, pin.neutral(model), rng.uniform(-np.pi, np.pi, model.nv))
        v = rng.uniform(-2, 2, model.nv)
        d.qpos[:], d.qvel[:] = smap.to_mujoco(q, v)
        mujoco.mj_forward(m, d)
        M_mj = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M_mj)   # MuJoCo 3.4+: (model, data, dst)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        a = pin.aba(model, data, q, v, -model.damping * v)
        worst = max(worst, np.abs(M_mj - T @ M @ T.T).max() / np.abs(M).max(),
                    np.abs(d.qacc - T @ a).max() / np.abs(a).max())
    return worst


def test_pinocchio_adds_the_armature_to_the_diagonal_of_M(geared):
    """The premise: Pinocchio's CRBA with armature = CRBA without + diag(armature), to round-off."""
    q = pin.integrate(geared.model, pin.neutral(geared.model), np.linspace(0.3, -1.1, geared.model.nv))
    bare = pin.Model(geared.model)
    bare.armature[:] = 0.0
    M = pin.crba(geared.model, geared.model.createData(), q)
    M0 = pin.crba(bare, bare.createData(), q)
    np.testing.assert_allclose(np.triu(M - M0), np.diag(geared.model.armature), rtol=0, atol=1e-15)


def test_armature_is_exported_and_mujoco_agrees(geared):
    xml = export_mjcf(geared).xml
    found = dict(re.findall(r'<joint name="(\w+)"[^>]*armature="([^"]+)"', xml))
    names = geared.joint_names
    assert found == {names[0]: repr(2.5e-4), names[1]: repr(4.0e-5)}   # full precision, on the right joints
    assert _mismatch(geared, xml) < REL
    dropped = re.sub(r' armature="[^"]+"', "", xml)
    assert _mismatch(geared, dropped) > 1e3 * REL   # negative control: without the attribute MuJoCo disagrees


def test_no_armature_no_attribute():
    assert "armature" not in export_mjcf(lz.load("rotary_pendulum")).xml


def test_root_joint_armature_is_listed_as_left_out():
    """A floating root's armature (Pinocchio: one per velocity, in the root's own frame) has no
    counterpart on MuJoCo's world-axis root joints: the export says it leaves it out."""
    mech = lz.load("twip")
    mech.model.armature[0] = 1e-3
    assert any("armature of the planar root joint" in s for s in export_mjcf(mech).omitted)
