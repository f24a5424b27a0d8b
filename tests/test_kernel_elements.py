"""The compiled kernel's force elements, rolling constraints and prescribed motion (kernel/elements.py,
rk4_kernel.cpp) against the independent Python reference.

The reference is tests/reference_step.py: a plainly written RK4 on the manifold calling the Python
plant (``Plant.evaluate``: forces/, constraints.py, plant.py), which the rest of the suite checks
against hand derivations, sympy and MuJoCo. The kernel is a second implementation of the same laws
in C++; the two share only Pinocchio's compiled algorithms, so any wrong term, sign or drift in the
C++ (or in its description from Python) shows as a difference far above round-off.

Tolerances: KERNEL_TOL = 1e-9 relative to the state's scale (max(1, |x|)) over 300 steps: the two
differ in summation order only (measured <= 1e-12 on these cases); a wrong term shows at 1e-5 or more.
POINT_TOL = 1e-10 for the right-hand side at one state (round-off of one evaluation, measured ~1e-14).

Every test here runs with LAGRANGIAN_ZOO_KERNEL=require, and asserts the path that ran: none can
pass by falling back to the Python path.
"""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from _generic_models import free_flyer
from reference_step import rk4_run

import lagrangian_zoo as lz
from lagrangian_zoo import kernel
from lagrangian_zoo.batch import simulate_batch
from lagrangian_zoo.forces import (Bushing, EndStop, ExternalForce, GroundContact, JointSpring, RelativeJointFriction,
                                   SpringDamper)
from lagrangian_zoo.inputs import ZeroOrderHold
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.nullspace import PartitionBasis, reduced_acceleration
from lagrangian_zoo.run import scenario_setup
from lagrangian_zoo.simulate import simulate

ROOT = Path(__file__).resolve().parent.parent
KERNEL_TOL = 1e-9
POINT_TOL = 1e-10
N_STEPS = 300
COMPILED = "compiled RK4 kernel"


@pytest.fixture(autouse=True)
def require_kernel(monkeypatch):
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "require")


def _close(a, b, what, tol=KERNEL_TOL):
    err = float(np.abs(np.asarray(a) - np.asarray(b)).max()) if np.size(b) else 0.0
    scale = max(1.0, float(np.abs(b).max()) if np.size(b) else 1.0)
    assert err <= tol * scale, f"{what}: max difference {err:.3g} against scale {scale:.3g}"


def compare_with_reference(plant, q0, v0, dt, inputs=None, n=N_STEPS):
    """The compiled simulate against reference_step.rk4_run over n steps: states, the three work
    integrals, the energy (kernel's against Plant.energy on the reference's states) and the energy
    balance E - E(0) - W. Returns (compiled result, reference)."""
    res = simulate(plant, q0, v0, n * dt, inputs=inputs, dt=dt, check_balance=False)
    assert res["path"] == COMPILED, res["path"]
    u_of, hold = None, None
    if inputs is not None:
        if hasattr(inputs, "reset"):
            inputs.reset()
        u_of = inputs if callable(inputs) else (lambda t, q, v: inputs)      # noqa: E731
        hold = inputs.period if isinstance(inputs, ZeroOrderHold) else None
    ref = rk4_run(plant, q0, v0, n * dt, dt, u_of=u_of, hold=hold)
    assert len(res["t"]) == len(ref["t"])
    _close(res["q"], ref["q"], "q")
    _close(res["v"], ref["v"], "v")
    work = np.stack([res["work_input"], res["work_friction"], res["work_external"]], axis=1)
    E_ref = np.array([plant.energy(q, v) for q, v in zip(ref["q"], ref["v"])])
    escale = max(1.0, np.abs(E_ref).max(), np.abs(ref["W"]).max())
    _close(work / escale, ref["W"] / escale, "work integrals")
    _close(res["energy"] / escale, E_ref / escale, "energy")
    balance = res["energy"] - res["energy"][0] - work.sum(axis=1)
    balance_ref = E_ref - E_ref[0] - ref["W"].sum(axis=1)
    _close(balance / escale, balance_ref / escale, "energy balance")
    return res, ref


def _acts(plant, ref):
    """The elements' force is nonzero somewhere on the reference (a test that checks something)."""
    return max(np.abs(plant.element_force(q, v)).max() for q, v in zip(ref["q"], ref["v"])) > 0


# --------------------------------------------------------------------------------------------
# each element kind on a generic free-floating arm (quaternion root, revolute arm, prismatic slider)
# --------------------------------------------------------------------------------------------
def _ff_state(model, rng, z=0.3):
    q = pin.neutral(model)
    q[2] = z
    q = pin.integrate(model, q, rng.uniform(-0.3, 0.3, model.nv) * np.r_[np.zeros(3), np.ones(model.nv - 3)])
    return q, rng.uniform(-0.5, 0.5, model.nv)


def _tip_height(model, q):
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return float(data.oMf[model.getFrameId("arm_tip")].translation[2])


ELEMENT_CASES = {
    "joint_spring": lambda m, q: [JointSpring("arm_joint", k=2.0, c=0.05, theta0=0.3),
                                  JointSpring("slider_joint", k=5.0, c=0.1, theta0=0.02)],
    "spring_damper": lambda m, q: [SpringDamper("base_anchor", "arm_tip", k=20.0, c=0.3, l0=0.1)],
    # stops 1 cm either side of the start: the slider (0.3 kg, |v| <= 0.5 m/s) hits one within 20 ms
    "end_stop": lambda m, q: [EndStop("slider_joint", k=400.0, c=2.0, lower=q[8] - 0.01, upper=q[8] + 0.01)],
    "bushing": lambda m, q: [Bushing("base_anchor", "arm_tip", k=(30.0, 10.0, 20.0), c=(0.2, 0.1, 0.3),
                                     k_rot=(1.0, 2.0, 0.5), c_rot=(0.01, 0.02, 0.03))],
    # the tip starts 2 mm above the ground, falling and sliding: touchdown, friction cone, lift-off
    "ground_contact": lambda m, q: [GroundContact("arm_tip", k=3e3, c=10.0, mu=0.6, v_eps=1e-2,
                                                  height=_tip_height(m, q) - 0.002, d_c=1e-3)],
    # bearing friction between two joints, viscous and Coulomb (v_eps wide enough for RK4 at 1 ms)
    "relative_friction": lambda m, q: [RelativeJointFriction("arm_joint", "slider_joint", b=0.05, mu=0.02,
                                                             v_eps=0.1)],
}


@pytest.mark.parametrize("kind", sorted(ELEMENT_CASES))
def test_each_element_kind_against_the_reference(kind):
    model = free_flyer()
    model.damping[:] = 0.01
    rng = np.random.default_rng(7)
    q0, v0 = _ff_state(model, rng)
    if kind == "ground_contact":
        v0[:3] = [0.3, -0.2, -0.4]                 # world-aligned base velocity: falls and slides
    if kind == "end_stop":
        v0[7] = 0.4                                # the slider runs into its upper stop
    plant = Plant(model, elements=ELEMENT_CASES[kind](model, q0))
    assert kernel.eligible(plant) is None
    _, ref = compare_with_reference(plant, q0, v0, 1e-3)
    assert _acts(plant, ref)
    if kind in ("end_stop", "ground_contact"):    # the unilateral law's both branches were visited
        forces = [np.abs(plant.element_force(q, v)).max() for q, v in zip(ref["q"], ref["v"])]
        assert min(forces) == 0.0 and max(forces) > 0.0


@pytest.mark.parametrize("kind", sorted(ELEMENT_CASES))
def test_right_hand_side_at_random_states_equals_the_plant(kind):
    """kernel.Model.rhs (one evaluation, no integrator) = Plant.evaluate: accelerations, the three
    powers and the energy, at states where each law's branches are active."""
    model = free_flyer()
    rng = np.random.default_rng(11)
    q0, _ = _ff_state(model, rng)
    plant = Plant(model, elements=ELEMENT_CASES[kind](model, q0), B=np.eye(model.nv)[:, 6:])
    km = kernel.for_plant(plant)
    desc = kernel.describe(plant)
    damping, coulomb, v_eps = kernel.friction_arrays(plant)
    for _ in range(5):
        q = pin.integrate(model, q0, rng.uniform(-0.02, 0.02, model.nv))
        v, u = rng.uniform(-1, 1, model.nv), rng.uniform(-1, 1, 2)
        A, P, E = km.rhs(q[None], v[None], 0.0, (plant.B @ u)[None], damping[None],
                         None if coulomb is None else coulomb[None], v_eps, desc=desc, energy=True)
        a, p_in, p_fr, p_ext = plant.evaluate(q, v, u)
        scale = max(1.0, np.abs(a).max())
        assert np.abs(A[0] - a).max() <= POINT_TOL * scale
        assert np.abs(P[0] - [p_in, p_fr, p_ext]).max() <= POINT_TOL * max(1.0, abs(p_ext), abs(p_in))
        assert abs(E[0].sum() - plant.energy(q, v)) <= POINT_TOL * max(1.0, abs(plant.energy(q, v)))


# --------------------------------------------------------------------------------------------
# the five mechanisms: their passive scenario and one controlled one
# --------------------------------------------------------------------------------------------
SCENARIOS = [("rotary_pendulum", "passive"), ("rotary_pendulum", "swing_up_and_balance"),
             ("twip", "passive"), ("twip", "balance"),
             ("twip_extender", "passive"), ("twip_extender", "balance_recovery"),
             ("walking_leg", "passive"), ("walking_leg", "stance"),
             ("rail_vehicle", "passive"), ("rail_vehicle", "lateral_kick"), ("rail_vehicle", "vertical_bump")]


@pytest.mark.parametrize("name,scenario", SCENARIOS, ids=[f"{n}-{s}" for n, s in SCENARIOS])
def test_mechanism_scenarios_against_the_reference(name, scenario):
    mech = lz.load(name)
    sc = mech.spec.scenario(scenario, mech)
    mech, plant, q0, v0 = scenario_setup(mech, sc)
    assert kernel.eligible(plant) is None, kernel.eligible(plant)
    compare_with_reference(plant, q0, v0, sc.dt, inputs=sc.inputs)


def test_a_continuous_joint_spring_with_rolling_constraints():
    """JointSpring's (cos, sin) branch on a continuous wheel joint of twip, under its rolling rows."""
    mech = lz.load("twip")
    sc = mech.spec.scenario("passive", mech)
    plant = mech.plant(friction=False, elements=[JointSpring("wheel_left_joint", k=0.05, c=1e-3, theta0=2.5)])
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    _, ref = compare_with_reference(plant, q0, v0, sc.dt)
    assert _acts(plant, ref)


def test_a_tilted_rolling_disc_with_a_normal_row():
    """A free disc (quaternion root) rolling tilted 0.3 rad and turning (tests/models/disc.urdf), with
    the normal row: the drift's rim-sliding term w x r' (zero for an upright wheel) and the free-flyer
    chart, against the reference."""
    from _generic_models import urdf_text
    from lagrangian_zoo.constraints import RollingWheel
    model = pin.buildModelFromXML(urdf_text("disc"), pin.JointModelFreeFlyer())
    radius = 0.1                                     # [m] the disc's rim (disc.urdf), as in test_rolling
    plant = Plant(model, B=np.zeros((model.nv, 0)), friction=False,
                  constraints=[RollingWheel("root_joint", radius, axis=(0, 1, 0), normal_row=True)])
    rot = pin.utils.rpyToMatrix(0.3, 0.0, 0.4)
    a = rot @ np.array([0.0, 1.0, 0.0])
    q0 = np.concatenate([[0.1, -0.2, radius * np.sqrt(1 - a[2] ** 2)], pin.Quaternion(rot).coeffs()])
    basis = PartitionBasis.from_joints(model, [("root_joint", 3), ("root_joint", 4), ("root_joint", 5)])
    v0 = basis.matrix(plant, q0) @ (rot.T @ (rot @ np.array([0.0, -12.0, 0.0]) + np.array([0.0, 0.0, 1.5])))
    assert np.abs(plant.constraint_matrix(q0) @ v0).max() < 1e-12
    compare_with_reference(plant, q0, v0, 1e-3)


def test_kkt_and_null_space_accelerations_agree():
    """The kernel's range-space KKT solve (redundant lateral rows of one axle removed) against the
    null-space route (nullspace.py: v = S nu, no multipliers) at random admissible states of twip."""
    mech = lz.load("twip")
    plant = mech.plant()
    km = kernel.for_plant(plant)
    desc = kernel.describe(plant)
    assert desc.ints[0] == 2                       # the two RollingWheel rows blocks
    damping, coulomb, v_eps = kernel.friction_arrays(plant)
    basis = PartitionBasis.from_joints(plant.model, [("root_joint", 0), ("root_joint", 2),
                                                     ("pitch", 0)])
    rng = np.random.default_rng(5)
    for _ in range(5):
        p = rng.uniform(-0.5, 0.5, 6)
        q = mech.to_model(p, np.zeros(6))[0]
        nu, u = rng.uniform(-1, 1, basis.size), rng.uniform(-0.2, 0.2, plant.nu)
        v = basis.matrix(plant, q) @ nu
        A, _, _ = km.rhs(q[None], v[None], 0.0, (plant.B @ u)[None], damping[None],
                         None if coulomb is None else coulomb[None], v_eps, desc=desc)
        a_null = reduced_acceleration(plant, basis, q, nu, u)[1]
        assert np.abs(A[0] - a_null).max() <= POINT_TOL * max(1.0, np.abs(a_null).max())


def test_batch_rows_with_their_own_element_parameters():
    """simulate_batch on the compiled path: twip_extender rows with their own end-stop stiffness and
    damping (per-row doubles, one item table) and rolling rows; each row = the reference."""
    mech = lz.load("twip_extender")
    sc = mech.spec.scenario("passive", mech)
    mech, base, q0, v0 = scenario_setup(mech, sc)
    iq = base.model.joints[base.model.getJointId("payload_joint")].idx_q
    # the payload starts at 1 m/s upwards: stops 2, 3 and 4 cm above its start, each with its own k, c
    plants = [Plant(base.model, B=base.B, friction=False, constraints=base.constraints,
                    elements=[EndStop("payload_joint", k=k, c=c, lower=q0[iq] - 0.1, upper=q0[iq] + gap)])
              for k, c, gap in ((2e4, 50.0, 0.02), (5e4, 10.0, 0.03), (1e4, 0.0, 0.04))]
    n, dt = 150, sc.dt
    res = simulate_batch(plants, q0, v0, n * dt, dt=dt, check_stiffness=False)
    assert res.info["paths"].startswith(COMPILED), res.info["paths"]
    for i, plant in enumerate(plants):
        ref = rk4_run(plant, q0, v0, n * dt, dt)
        _close(res.q[:, i], ref["q"], f"row {i} q")
        _close(res.v[:, i], ref["v"], f"row {i} v")
        _close(res.work[:, i], ref["W"], f"row {i} work")
    assert not np.allclose(res.q_final[0], res.q_final[1])      # the rows' parameters were their own


# --------------------------------------------------------------------------------------------
# what the kernel lacks is refused by name; nothing switches silently
# --------------------------------------------------------------------------------------------
def test_ineligible_components_are_refused_with_the_reason():
    mech = lz.load("rotary_pendulum")
    push = ExternalForce(mech.model.frames[-1].name, lambda t, q, v: np.array([0.1, 0.0, 0.0]))
    plant = mech.plant(elements=[push])
    why = kernel.eligible(plant)
    assert why is not None and "ExternalForce" in why
    assert kernel.for_plant(plant) is None
    q0, v0 = mech.to_model([0.1, 0.0, 0.2], [0.0, 0.0, 0.0])
    res = simulate(plant, q0, v0, 0.02)
    assert res["path"].startswith("Python RK4") and "ExternalForce" in res["path"]
    batch = simulate_batch([plant, plant], np.array([q0, q0]), np.array([v0, v0]), 0.02)
    assert not batch.info["paths"].startswith("compiled") and "ExternalForce" in batch.info["paths"]
    # a rail profile that is a Python function (not one the kernel tabulates)
    rail = lz.load("rail_vehicle")
    from lagrangian_zoo.mechanisms.rail_vehicle.model import contact_elements
    bumpy = rail.plant(elements=[], friction=False)
    bumpy.elements = [e.bind(rail.model) for e in contact_elements(rail.params, track=lambda X: 0.0)]
    assert "rail profile" in kernel.eligible(bumpy)
    # a constraint without a compiled description
    from lagrangian_zoo.constraints import LinearVelocityConstraint
    skate = Plant(pin.buildModelFromXML((ROOT / "tests" / "models" / "skate.urdf").read_text()),
                  constraints=[LinearVelocityConstraint([[1.0, -1.0, 0.0]])])
    assert "LinearVelocityConstraint" in kernel.eligible(skate)


def test_a_bad_item_table_is_refused_by_the_kernel():
    mech = lz.load("twip")
    plant = mech.plant()
    desc = kernel.describe(plant)
    km = kernel.for_plant(plant)
    desc.ints = desc.ints.copy()
    desc.ints[1] = 77                               # an unknown kind code
    q0, v0 = mech.to_model(np.zeros(6), np.zeros(6))
    with pytest.raises(lz.errors.ZooError, match="unknown item kind 77"):
        km.rhs(q0[None], v0[None], 0.0, np.zeros((1, plant.nv)), np.zeros((1, plant.nv)), None, [1.0], desc=desc)


def test_without_a_compiler_a_constrained_plant_falls_back(tmp_path):
    """No C++ compiler: twip (rolling rows) integrates on the Python path in 'auto', which says so."""
    code = ("import warnings, numpy as np, lagrangian_zoo as lz\n"
            "from lagrangian_zoo.simulate import simulate\n"
            "m = lz.load('twip'); sc = m.spec.scenario('passive', m); q, v = m.to_model(sc.p0, sc.pd0)\n"
            "r = simulate(m.plant(friction=False), q, v, 0.02)\n"
            "print('ok', r['q'].shape, r['path'])\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT), CXX=str(tmp_path / "no-such-compiler"),
               LAGRANGIAN_ZOO_CACHE=str(tmp_path / "cache"), PATH="/nonexistent", LAGRANGIAN_ZOO_KERNEL="auto")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "ok (21, 10) Python RK4 (the compiled kernel is unavailable" in run.stdout, run.stdout
