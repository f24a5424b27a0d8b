"""Exported files load as they are (issue 22): `lagrangian-zoo export` writes a URDF that a user's
``pin.buildModelFromUrdf(file)`` and MuJoCo's URDF importer load with the mechanism's root joint (or,
with ``--root none``, a fixed base, said in the file), and an MJCF that both MuJoCo and Pinocchio's
MJCF parser load.

Independent references: Pinocchio's own URDF and MJCF parsers reading the written file (not the
library's loader), MuJoCo's compiler, and the mass matrix of the library's model (built from the
URDF text with the root added programmatically). Tolerance 1e-12: the same numbers reach both
models through different parsers (the MJCF writes floats at full precision); an error in an
exported mass, inertia or offset is > 1e-6.
"""
import math
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz

NAMES = lz.list_mechanisms()
ROOT_TYPES = {None: None, "planar": "JointModelPlanar", "free_flyer": "JointModelFreeFlyer"}
TOL = 1e-12  # see the module docstring


def export(tmp_path, name, fmt, *extra):
    out = tmp_path / f"{name}.{'xml' if fmt == 'mjcf' else 'urdf'}"
    r = subprocess.run([sys.executable, "-m", "lagrangian_zoo", "export", name, "--format", fmt, "-o", str(out),
                        *extra], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return out, r.stdout


def random_q(model, seed=0):
    """A configuration away from the neutral one (every joint moved by up to 1 rad or m)."""
    return pin.integrate(model, pin.neutral(model), np.random.default_rng(seed).uniform(-1, 1, model.nv))


@pytest.mark.parametrize("name", NAMES)
def test_exported_urdf_loads_with_the_mechanisms_root(tmp_path, name):
    mech = lz.load(name)
    path, out = export(tmp_path, name, "urdf")
    model = pin.buildModelFromUrdf(str(path))  # what a user types: no root argument
    assert (model.nq, model.nv) == (mech.model.nq, mech.model.nv)
    first = model.joints[1].shortname()
    expected = ROOT_TYPES[mech.spec.root_joint]
    assert (first == expected) if expected else first not in ROOT_TYPES.values(), first
    q = random_q(mech.model)
    # the rotor inertia URDF cannot carry (twip's Jm) is listed in the file and in the output; set as
    # the file says, the user's model has the library's mass matrix
    head = path.read_text().split("-->")[0]
    listed = {}
    if "adds armature (kg m^2) " in head:
        items = head.split("adds armature (kg m^2) ")[1].split(";")[0]
        listed = {joint: float(value) for joint, value in (item.split() for item in items.split(", "))}
    assert len(listed) == int(np.count_nonzero(mech.model.armature)), listed
    for joint, value in listed.items():
        model.armature[model.joints[model.getJointId(joint)].idx_v] = value
    assert ("armature" in out) == bool(listed)
    M_file = pin.crba(model, model.createData(), q)
    M_lib = pin.crba(mech.model, mech.data, q)
    assert np.abs(np.triu(M_file) - np.triu(M_lib)).max() <= TOL * max(1.0, np.abs(M_lib).max())
    assert f"nq = {mech.model.nq}, nv = {mech.model.nv}" in out
    mujoco = pytest.importorskip("mujoco")
    mj = mujoco.MjModel.from_xml_path(str(path))  # MuJoCo's own URDF importer reads the root joint too
    assert mj.nv == mech.model.nv
    J = mujoco.mjtJoint
    first = [int(mj.jnt_type[i]) for i in range(min(3, mj.njnt))]
    if mech.spec.root_joint == "free_flyer":
        assert first[0] == J.mjJNT_FREE
    elif mech.spec.root_joint == "planar":
        assert first == [J.mjJNT_SLIDE, J.mjJNT_SLIDE, J.mjJNT_HINGE]


@pytest.mark.parametrize("name", [n for n in NAMES if lz.load(n).spec.root_joint])
def test_urdf_without_root_says_so(tmp_path, name):
    mech = lz.load(name)
    path, out = export(tmp_path, name, "urdf", "--root", "none")
    model = pin.buildModelFromUrdf(str(path))
    root = {"planar": (4, 3), "free_flyer": (7, 6)}[mech.spec.root_joint]
    assert (model.nq, model.nv) == (mech.model.nq - root[0], mech.model.nv - root[1])
    text = path.read_text()
    assert "no root joint" in text and f"--root {mech.spec.root_joint}" in text
    assert "no root joint" in out


@pytest.mark.parametrize("name", NAMES)
def test_exported_mjcf_loads_in_pinocchio_and_mujoco(tmp_path, name):
    mujoco = pytest.importorskip("mujoco")
    mech = lz.load(name)
    path, _ = export(tmp_path, name, "mjcf")
    model = pin.buildModelFromMJCF(str(path))
    mj = mujoco.MjModel.from_xml_path(str(path))
    assert (model.nq, model.nv) == (mj.nq, mj.nv)
    exp = mech.mjcf()
    vertical = 1 if mech.spec.root_joint == "planar" and exp.floor else 0  # MJCF's planar root adds a z slide
    assert mj.nv == mech.model.nv + vertical
    first = model.joints[1].shortname()
    expected = {None: None, "planar": "JointModelComposite", "free_flyer": "JointModelFreeFlyer"}[mech.spec.root_joint]
    assert (first == expected) if expected else first not in ("JointModelComposite", "JointModelFreeFlyer"), first
    total_file = pin.computeTotalMass(model)
    total_lib = pin.computeTotalMass(mech.model)
    assert math.isclose(total_file, total_lib, rel_tol=TOL), (total_file, total_lib)
    assert math.isclose(float(mj.body_mass.sum()), total_lib, rel_tol=TOL)


def test_pinocchio_mjcf_mass_matrix_is_the_library_models():
    """rotary_pendulum (fixed base, three hinges, nothing left out): Pinocchio's MJCF model has the
    library's mass matrix at random angles (the URDF's continuous joints store cos, sin)."""
    mech = lz.load("rotary_pendulum")
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".xml") as f:
        f.write(mech.mjcf().xml)
        f.flush()
        model = pin.buildModelFromMJCF(f.name)
    angles = np.random.default_rng(1).uniform(-3, 3, model.nq)
    q_lib = np.concatenate([[math.cos(a), math.sin(a)] for a in angles])
    assert mech.model.nq == 2 * model.nq
    M_file = pin.crba(model, model.createData(), angles)
    M_lib = pin.crba(mech.model, mech.data, q_lib)
    assert np.abs(np.triu(M_file) - np.triu(M_lib)).max() <= TOL * np.abs(M_lib).max()
