"""GroundContact (forces/external.py): compliant flat-ground point contact with a friction cone, and JointPD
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


def test_sliding_foot_decelerates_against_its_slip():
    """Friction direction and size, fast: the ball rests on its tip (static depth m g / k, F_n = m g)
    and slides at 1 m/s along (0.8, 0.6). (1) At t = 0 the tangential force is -mu F_n v_t /
    sqrt(|v_t|^2 + v_eps^2): antiparallel to the slip, to round-off. (2) Over 50 ms, Newton's law
    for the centre of mass gives the horizontal velocity change -mu (integral of F_n) v_hat with
    integral of F_n = m (g T + dv_z) (vertical momentum); the slip stays along v_hat (the friction
    torque about the centre turns the tip along the slip) and far above v_eps, so the regularised
    law is Coulomb's to (v_eps / |v_t|)^2 / 2 = 5e-7. Tolerance 1e-5 of |dv|: the adaptive
    integrator's error at rtol 1e-10 (a flipped friction direction gives a relative error of 2)."""
    model = _model()
    data = model.createData()
    m, g, k, mu = 0.5, 9.81, 1e4, 0.5
    gc = GroundContact("tip", k=k, c=20.0, mu=mu, v_eps=1e-3)
    plant = Plant(model, elements=[gc])
    q0 = pin.neutral(model)
    q0[2] = 0.05 - m * g / k                      # the tip (5 cm below the centre) at its static depth
    slip = np.array([0.8, 0.6])
    v0 = np.zeros(6)
    v0[:2] = slip                                  # no rotation: the tip slides with the body
    _kin(model, data, q0)
    gc.bind(model)
    f = gc.force(model, data, v0)
    np.testing.assert_allclose(f[2], m * g, rtol=1e-12)
    np.testing.assert_allclose(f[:2], -mu * m * g * slip / np.hypot(1.0, 1e-3), rtol=1e-12)
    T = 0.05
    res = simulate(plant, q0, v0, T, dt=1e-3, integrator="adaptive")
    vcom = []
    for q, v in zip(res["q"][[0, -1]], res["v"][[0, -1]]):
        pin.centerOfMass(model, data, q, v)
        vcom.append(data.vcom[0].copy())
    dv = vcom[1] - vcom[0]
    expected = -mu * (g * T + dv[2]) * slip
    assert np.linalg.norm(dv[:2] - expected) <= 1e-5 * np.linalg.norm(expected), (dv, expected)
    assert np.linalg.norm(vcom[1][:2]) < np.linalg.norm(vcom[0][:2]) - 0.2   # it decelerated by ~mu g T
