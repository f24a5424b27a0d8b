"""GroundContact (forces.py): compliant flat-ground point contact with a friction cone, and JointPD
(control): generic checks on a small model (a free body with a tip frame)."""
import numpy as np
import pinocchio as pin
import pytest

from lagrangian_zoo.errors import ParameterError
from lagrangian_zoo.forces import GroundContact
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

URDF = """<?xml version="1.0"?>
<robot name="ball">
  <link name="ball"><inertial><mass value="0.5"/>
    <inertia ixx="2e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="2e-3"/></inertial></link>
  <joint name="tip_joint" type="fixed"><parent link="ball"/><child link="tip"/><origin xyz="0 0 -0.05"/></joint>
  <link name="tip"/>
</robot>"""


def _model():
    return pin.buildModelFromXML(URDF, pin.JointModelFreeFlyer())


def _kin(model, data, q):
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)


def test_contact_force_law_cone_and_potential():
    """Above the ground: no force. In contact: F_n = k d (at rest), never pulling (fast separation
    gives 0), |F_t| <= mu F_n, and the conservative part is -dV/dq (central differences, 1e-6)."""
    model = _model()
    data = model.createData()
    gc = GroundContact("tip", k=1e4, c=20.0, mu=0.6, v_eps=1e-2).bind(model)
    q = pin.neutral(model)
    q[2] = 0.06                                   # tip 1 cm above the ground
    _kin(model, data, q)
    assert np.all(gc.force(model, data, np.zeros(6)) == 0) and gc.potential_energy(model, data, q) == 0
    q[2] = 0.048                                  # 2 mm deep
    _kin(model, data, q)
    np.testing.assert_allclose(gc.force(model, data, np.zeros(6)), [0, 0, 20.0], rtol=1e-12)
    v_up = np.array([0, 0, 5.0, 0, 0, 0])
    assert gc.force(model, data, v_up)[2] == 0.0  # would pull: lift-off
    rng = np.random.default_rng(0)
    for _ in range(20):
        v = rng.normal(size=6)
        f = gc.force(model, data, v)
        assert np.hypot(f[0], f[1]) <= 0.6 * f[2] + 1e-12
    total, cons = gc.generalized_forces(model, data, q, rng.normal(size=6), 0.0)
    grad = np.zeros(6)
    for k in range(6):
        dv = np.zeros(6)
        dv[k] = 1e-6
        Vp = (_kin(model, data, qp := pin.integrate(model, q, dv)), gc.potential_energy(model, data, qp))[1]
        Vm = (_kin(model, data, qm := pin.integrate(model, q, -dv)), gc.potential_energy(model, data, qm))[1]
        grad[k] = (Vp - Vm) / 2e-6
    np.testing.assert_allclose(cons, -grad, atol=1e-6)


def test_dropped_ball_lands_rests_and_balances_energy():
    """A ball dropped on the ground comes to rest carrying its weight (m g to 1e-6), and
    E(t) - E(0) = the contact's dissipated work (adaptive, 1e-7 of the energy lost)."""
    model = _model()
    contact = GroundContact("tip", k=1e4, c=20.0, mu=0.6, v_eps=1e-2, d_c=1e-4)
    plant = Plant(model, B=np.zeros((6, 0)), elements=[contact])
    q0 = pin.neutral(model)
    q0[2] = 0.1
    v0 = np.zeros(6)
    out = simulate(plant, q0, v0, 1.5, dt=1e-3, integrator="adaptive")
    data = model.createData()
    _kin(model, data, out["q"][-1])
    f = plant.elements[0].force(model, data, out["v"][-1])
    np.testing.assert_allclose(f[2], 0.5 * 9.81, rtol=1e-6)
    dE = out["energy"] - out["energy"][0]
    assert dE[-1] < -0.1
    np.testing.assert_allclose(dE, out["work_external"], atol=1e-7 * abs(dE[-1]))


def test_bad_contact_parameters():
    for kw in ({"k": -1.0}, {"k": 0.0}, {"k": 1.0, "mu": -0.1}, {"k": 1.0, "v_eps": 0.0}, {"k": float("nan")}):
        with pytest.raises(ParameterError):
            GroundContact("tip", **kw).bind(_model())
