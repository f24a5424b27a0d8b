"""The generic core on configuration spaces with nq != nv: free-flyer bases (quaternion), planar
roots, unaligned revolute axes, prismatic joints; toy models of tests/models and Solo12.

What these tests prove for the later free-floating mechanisms (walking leg, rail vehicle):
dynamics identities hold at random states, passive motion conserves energy through the chart /
pin.dIntegrate path of simulate/, the quaternion stays unit, the momentum of a free system is
conserved in zero gravity even with internal friction, motors and springs, and trajectories of
nq != nv models survive the .npz round trip.
"""
import io

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

import _generic_models as G
from lagrangian_zoo import dynamics
from lagrangian_zoo.coordinates import joint_limit_violations
from lagrangian_zoo.forces import JointSpring, SpringDamper
from lagrangian_zoo.inputs import PiecewiseConstant
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate
from lagrangian_zoo.trajectory import ARRAY_FIELDS, Trajectory
from lagrangian_zoo.validation import validate_inertias, validate_urdf_text

EPS = np.finfo(float).eps
MODELS = {"free_flyer": G.free_flyer, "rail_block": G.rail_block, "skate": G.skate,
          "skate_planar": G.skate_planar, "solo12": G.solo12}


def _launch_state(model):
    """A tumbling, climbing free-flyer with a swinging arm and a moving slider."""
    q = pin.neutral(model)
    q[3:7] = pin.Quaternion(pin.utils.rpyToMatrix(0.3, -0.2, 0.5)).coeffs()
    q[7], q[8] = 0.4, 0.02  # arm angle [rad], slider displacement [m]
    v = np.array([0.5, -0.3, 4.0, 1.5, -2.0, 3.0, 2.0, 0.1])  # base twist in the base frame
    return q, v


@pytest.mark.parametrize("name", ["free_flyer_arm_slider", "rail_block", "skate", "skate_body"])
def test_toy_urdfs_are_valid(name):
    validate_urdf_text(G.urdf_text(name), name)  # yourdfpy, strict
    assert yourdfpy.URDF.load(io.StringIO(G.urdf_text(name)), build_scene_graph=False).validate()


def test_toy_model_structure_and_inertias():
    ff = G.free_flyer()
    assert (ff.nq, ff.nv) == (9, 8)
    assert [j.shortname() for j in ff.joints[1:]] == ["JointModelFreeFlyer", "JointModelRevoluteUnaligned",
                                                     "JointModelPX"]
    assert (G.skate_planar().nq, G.skate_planar().nv) == (4, 3)
    # every moving body of these models is physical by the project's own validation
    for model in (ff, G.rail_block(), G.skate_planar()):
        validate_inertias(model)
    # the same sleigh body in both skate parametrisations
    a, b = G.skate().inertias[3], G.skate_planar().inertias[1]
    np.testing.assert_array_equal(a.matrix(), b.matrix())


@pytest.mark.parametrize("name", list(MODELS))
def test_aba_inverts_rnea_and_crba_is_spd(name):
    """At 60 random states: aba(rnea(q, v, a)) = a; CRBA symmetric positive definite and equal to
    sum_i J_i^T I_i J_i built from body Jacobians (an independent assembly of M).

    Round-off: solving M a = tau - h loses at most ~cond(M) eps relative; 10 cond(M) eps |a| bounds
    it (measured <= 0.3 cond(M) eps |a|, cond(M) up to 3e4 for Solo12). The Jacobian assembly is
    a sum of well-conditioned products: 1e-13 relative.
    """
    model = MODELS[name]()
    data = model.createData()
    rng = np.random.default_rng(7)
    for _ in range(60):
        q = G.random_configuration(model, rng)
        assert np.all(np.isfinite(q))
        v = rng.normal(size=model.nv) * 2
        a = rng.normal(size=model.nv) * 5
        tau = pin.rnea(model, data, q, v, a)
        M = dynamics.mass_matrix(model, data, q)
        cond = np.linalg.cond(M)
        np.testing.assert_allclose(pin.aba(model, data, q, v, tau), a, rtol=0,
                                   atol=10 * cond * EPS * np.abs(a).max())
        assert np.array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0
        pin.computeJointJacobians(model, data, q)
        M_jac = sum(pin.getJointJacobian(model, data, j, pin.LOCAL).T @ model.inertias[j].matrix()
                    @ pin.getJointJacobian(model, data, j, pin.LOCAL) for j in range(1, model.njoints))
        np.testing.assert_allclose(M, M_jac, rtol=0, atol=1e-13 * np.abs(M).max())
        # h = rnea at zero acceleration (the dynamics core's nonlinear effects)
        np.testing.assert_allclose(dynamics.nonlinear_effects(model, data, q, v), pin.rnea(model, data, q, v, 0 * v),
                                   rtol=0, atol=1e-12 * max(1.0, np.abs(tau).max()))


@pytest.mark.parametrize("integrator,tol", [("adaptive", 1e-8), ("rk4", 1e-6)])
def test_passive_free_flyer_conserves_energy_and_unit_quaternion(integrator, tol):
    """Gravity on, no friction, 3 s of tumbling ballistic flight (the base climbs ~0.8 m and falls):
    E = T + V conserved. Relative drift max|E - E0| / |E0| with E0 = 26.3 J; measured 2.4e-9
    (adaptive, rtol 1e-10) and 1.6e-10 (RK4, 1 ms). With the chart Jacobian replaced by the
    identity (the bug it prevents) the drift is 0.27 and 3e-5: this test sees it.

    The slider is free (no spring) and is flung outwards by the arm's rotation far past its upper
    limit of 0.15 m (and the arm turns past +-3.14 rad): the simulator does not enforce joint
    limits; joint_limit_violations reports it.
    """
    model = G.free_flyer(gravity=True)
    plant = Plant(model, friction=False)
    q0, v0 = _launch_state(model)
    out = simulate(plant, q0, v0, 3.0, dt=1e-3, integrator=integrator)
    E = out["energy"]
    assert abs(E[0]) > 20.0
    drift = np.abs(E - E[0]).max() / abs(E[0])
    assert drift < tol, drift
    # pin.integrate keeps the quaternion unit to round-off at every step
    assert np.abs(np.linalg.norm(out["q"][:, 3:7], axis=1) - 1).max() < 1e-14
    # it really moved: large rotation of the base, energy exchanged between T and V
    q_end = out["q"][-1]
    angle = np.linalg.norm(pin.log3(pin.Quaternion(q_end[3:7]).matrix() @ pin.Quaternion(q0[3:7]).matrix().T))
    assert angle > 0.5
    data = model.createData()
    T = np.array([dynamics.kinetic_energy(model, data, q, v) for q, v in zip(out["q"], out["v"])])
    assert np.ptp(T) > 10 * abs(E[0])
    viol = {(x["joint"], x["side"]): x for x in joint_limit_violations(model, out["q"])}
    assert viol[("slider_joint", "upper")]["worst"] > 1.0  # metres past a 0.15 m stop


@pytest.mark.parametrize("integrator", ["adaptive", "rk4"])
def test_zero_gravity_momentum_conserved_with_internal_forces(integrator):
    """Zero gravity: joint friction (viscous + Coulomb), joint motors, a spring-damper between two
    bodies and a joint spring are all internal, so the centroidal momentum (linear, and angular
    about the COM; pin.computeCentroidalMomentum) is constant and the COM moves on a straight
    line at constant speed, while energy is not conserved (it balances with the work integrals).

    Tolerances: 1e-8 relative to |h_G(0)| = 2.06 (measured 1.6e-10 adaptive, 3.6e-10 RK4 1 ms);
    with the chart Jacobian replaced by the identity the error is 0.12 / 4.6e-6. COM line: 1e-9 m
    (measured 2.5e-11 / 1.3e-10 m). Energy balance: 1e-8 of max|E - E0| = 1.2 J (measured 2.3e-10
    / 2.7e-9).
    """
    model = G.free_flyer(gravity=False)
    data = model.createData()
    B = np.zeros((model.nv, 2))
    B[6, 0] = B[7, 1] = 1.0  # torque on the arm joint, force on the slider
    elements = [SpringDamper("base_anchor", "arm_tip", k=40.0, c=0.3, l0=0.3), JointSpring("slider_joint", k=20.0)]
    plant = Plant(model, B=B, friction=True, elements=elements)
    assert model.friction[7] > 0 and model.damping[6] > 0  # internal Coulomb and viscous friction present
    q0, v0 = _launch_state(model)
    q0[:3] = [0.1, 0.2, 0.3]
    v0[2] = 0.4
    inputs = PiecewiseConstant([(0.0, 0.5, [0.2, -0.3]), (0.5, 1.0, [-0.1, 0.5])])
    out = simulate(plant, q0, v0, 2.0, inputs=inputs, dt=1e-3, integrator=integrator)
    H = np.array([pin.computeCentroidalMomentum(model, data, q, v).vector.copy() for q, v in zip(out["q"], out["v"])])
    com = np.array([pin.centerOfMass(model, data, q).copy() for q in out["q"]])
    mass = sum(inertia.mass for inertia in model.inertias)
    assert np.abs(H - H[0]).max() < 1e-8 * np.linalg.norm(H[0])
    np.testing.assert_allclose(com, com[0] + np.outer(out["t"], H[0, :3] / mass), rtol=0, atol=1e-9)
    # energy changes (motors, friction, damper) and balances with the integrated powers
    dE = out["energy"] - out["energy"][0]
    assert np.abs(dE).max() > 0.1
    W = out["work_input"] + out["work_friction"] + out["work_external"]
    np.testing.assert_allclose(dE, W, rtol=0, atol=1e-8 * np.abs(dE).max())


def test_trajectory_round_trip_nq_ne_nv(tmp_path):
    """A free-flyer trajectory (nq = 9, nv = 8) saved as .npz and loaded back: identical arrays."""
    model = G.free_flyer()
    plant = Plant(model, B=np.eye(model.nv)[:, 6:], friction=True)
    q0, v0 = _launch_state(model)
    out = simulate(plant, q0, v0, 0.05, inputs=PiecewiseConstant([(0.0, 0.02, [0.1, 0.0])]), dt=1e-3)
    names = list(model.names[1:])
    tr = Trajectory(t=out["t"], q=out["q"], v=out["v"], u=out["u"], tau=out["tau"], energy=out["energy"],
                    work_input=out["work_input"], work_friction=out["work_friction"],
                    work_external=out["work_external"],
                    p=out["q"][:, 7:], pd=out["v"][:, 6:], joint_names=names, coordinate_names=["arm", "slider"],
                    input_names=["arm_joint", "slider_joint"], mechanism="free_flyer_arm_slider (test)",
                    variant="consistent", scenario="launch", integrator="rk4", dt=1e-3, params={"m_base": 2.0})
    back = Trajectory.load(tr.save(tmp_path / "ff.npz"))
    assert back.q.shape == (51, 9) and back.v.shape == (51, 8)
    for k in ARRAY_FIELDS:
        assert np.array_equal(getattr(back, k), getattr(tr, k)), k
    for k in ("joint_names", "coordinate_names", "input_names", "mechanism", "variant", "scenario",
              "integrator", "dt", "params"):
        assert getattr(back, k) == getattr(tr, k), k
    # the loaded configurations are still valid points of the manifold (unit quaternions)
    assert np.abs(np.linalg.norm(back.q[:, 3:7], axis=1) - 1).max() < 1e-14
