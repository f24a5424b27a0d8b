"""Batch engine (lagrangian_zoo.batch): B trajectories in lockstep equal B runs of ``simulate``, and
both equal the independent reference RK4 (tests/reference_step.py).

Why the reference: ``simulate`` and the batch both run the compiled kernel on many paths
(``info["paths"]``), so batch = simulate alone cannot see a wrong stage weight in the kernel (nor
in the batch's own numpy RK4 where both take it). The reference is a textbook RK4 written in the
tests, on Plant.evaluate; RK4 rows are compared with it at RK4_TOL (round-off: measured <= 3e-14
relative on rotary_pendulum over 200 steps; a stage weight 2 -> 1.99 gives ~1e-6).

The independent value of batch = simulate is the single-trajectory integrator itself (pin.aba, pin.integrate, the
Plant's own friction, elements and constraints, one trajectory at a time); the batch computes the
same quantities by other code (abaInParallel, numpy manifold maps, vectorised friction and
elements). Tolerances:
- RK4: 1e-10 x (1 + max|x|) on every recorded sample of q, v, u, work integrals and energy:
  round-off (abaInParallel and pin.aba differ by ~3e-15 relative, numpy's dot products may sum in
  another order) amplified over 200 steps; measured <= 1e-13 on rotary_pendulum;
- adaptive (DOP853, batched error norm): 1e-7 x (1 + max|x|): the step sequence differs (the
  error estimate at rtol 1e-10 is itself round-off sensitive, and the batch takes the hardest row's
  steps), so both carry their own global error of a 1e-10 local tolerance (measured 1.3e-10
  relative on rotary_pendulum over 2 s);
- the manifold map: 1e-13 x (1 + max|delta|) against pin.integrate (Pinocchio's own SE(2) exponential loses digits
  as eps / |w| for small turns: measured 6e-14 at |q| ~ 1).
"""
import numpy as np
import pinocchio as pin
import pytest

import _generic_models as G
from reference_step import rk4_run
import lagrangian_zoo as lz
from lagrangian_zoo.batch import (BatchContinuous, BatchZeroOrderHold, PerTrajectory, check_threads,
                                  simulate_batch)
from lagrangian_zoo.batch.manifold import ManifoldIntegrator
from lagrangian_zoo.constraints import LinearVelocityConstraint
from lagrangian_zoo.errors import StateError, ZooError
from lagrangian_zoo.forces import JointSpring, SpringDamper
from lagrangian_zoo.inputs import Continuous, PiecewiseConstant, ZeroOrderHold
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.run import scenario_setup
from lagrangian_zoo.simulate import simulate

RK4_TOL = 1e-10
ADAPTIVE_TOL = 1e-7
KEYS = ("q", "v", "u", "work_input", "work_friction", "work_external", "energy")


def assert_same(single, batch_row, tol, keys=KEYS):
    assert single["t"].shape == batch_row["t"].shape
    np.testing.assert_allclose(batch_row["t"], single["t"], rtol=0, atol=1e-12)
    for k in keys:
        assert np.shape(batch_row[k]) == np.shape(single[k]), k
        if np.size(single[k]) == 0:          # no inputs (nu = 0)
            continue
        scale = 1.0 + np.abs(single[k]).max()
        err = np.abs(np.asarray(batch_row[k]) - single[k]).max()
        assert err <= tol * scale, f"{k}: batch differs from simulate by {err:.3g} (scale {scale:.3g})"


def assert_reference(row, plant, q0, v0, t_final, dt, tol=RK4_TOL, **inputs):
    """A recorded trajectory (every sample, or every k-th: matched by time) equals the reference
    RK4 (tests/reference_step.py) run here from (q0, v0); inputs: u_of, hold, continuous."""
    ref = rk4_run(plant, q0, v0, t_final, dt, **inputs)
    idx = np.rint(np.asarray(row["t"]) / dt).astype(int)
    np.testing.assert_allclose(ref["t"][idx], row["t"], rtol=0, atol=1e-12)
    got = {"q": row["q"], "v": row["v"], "work_input": row["work_input"], "work_friction": row["work_friction"],
           "work_external": row["work_external"]}
    want = {"q": ref["q"][idx], "v": ref["v"][idx], "work_input": ref["W"][idx, 0],
            "work_friction": ref["W"][idx, 1], "work_external": ref["W"][idx, 2]}
    for k in got:
        scale = 1.0 + np.abs(want[k]).max()
        err = np.abs(np.asarray(got[k]) - want[k]).max()
        assert err <= tol * scale, f"{k}: differs from the reference RK4 by {err:.3g} (scale {scale:.3g})"


def spherical_model():
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    model.appendBodyToJoint(jid, pin.Inertia.FromBox(1.0, 0.1, 0.2, 0.3), pin.SE3(np.eye(3), np.array([0, 0, -.2])))
    return model


@pytest.mark.parametrize("make", [G.free_flyer, G.skate_planar, spherical_model,
                                  lambda: lz.load("rotary_pendulum").model, G.rail_block])
def test_manifold_integrate_equals_pinocchio(make):
    model = make()
    rng = np.random.default_rng(3)
    mi = ManifoldIntegrator(model)
    assert mi.batched
    Q = np.array([G.random_configuration(model, rng) for _ in range(200)])
    for scale in (0.0, 1e-9, 1e-3, 0.5, 3.0):
        D = rng.normal(size=(200, model.nv)) * scale
        ref = np.array([(_se2_integrate if make is G.skate_planar else pin.integrate)(model, q, d)
                        for q, d in zip(Q, D)])
        # round-off of an exponential map grows with the turn: 1e-13 per unit of |delta|
        np.testing.assert_allclose(mi(Q, D), ref, rtol=0, atol=1e-13 * (1 + np.abs(D).max()))


def _se2_integrate(model, q, d):
    """The planar joint's q (+) v by the matrix exponential of the twist (scipy expm): Pinocchio's
    own SE(2) exponential divides a cancelling difference by the turn w and loses ~eps |v| / |w|
    (5e-12 at |w| ~ 1e-13), so it is no reference at that precision."""
    import scipy.linalg
    vx, vy, w = d
    M1 = np.array([[q[2], -q[3], q[0]], [q[3], q[2], q[1]], [0, 0, 1]]) @ scipy.linalg.expm(
        np.array([[0, -w, vx], [w, 0, vy], [0, 0, 0]]))
    return np.array([M1[0, 2], M1[1, 2], M1[0, 0], M1[1, 0]])


# ------------------------------------------------------------------------------------------------
# every registered mechanism, every scenario: batch RK4 = simulate
# ------------------------------------------------------------------------------------------------
def _mass_parameter(spec):
    """A plain (non-derived) mass parameter to vary per row, so rows need two ModelPools."""
    for p in spec.parameters:
        if p.unit == "kg" and not callable(p.default) and p.target == "xacro":
            return p
    return None


def _scenario_rows(name, scenario, n=3):
    """n (plant, q0, v0, inputs, dt) of one scenario: row 0 the scenario as given, row 1 a heavier
    mass (another ModelPool), row 2 a perturbed configuration (velocity projected onto the
    constraints, if any)."""
    base = lz.load(name)
    par = _mass_parameter(base.spec)
    rows = []
    for k in range(n):
        mech = base
        if k == 1 and par is not None:
            mech = lz.load(name, **{par.name: 1.05 * base.params[par.name]})
        sc = mech.spec.scenario(scenario, mech)
        sc.p0 = np.asarray(sc.p0, dtype=float) + (0.02 if k == 2 else 0.0)
        mech, plant, q0, v0 = scenario_setup(mech, sc)          # as run_scenario builds it
        if plant.constraints:
            v0 = plant.project_velocity(q0, v0)
        rows.append((plant, q0, v0, sc.inputs, sc.dt, sc.t_final))
    return rows


CASES = [(n, s) for n in lz.list_mechanisms() for s in lz.load(n).spec.scenarios]


@pytest.mark.slow
@pytest.mark.parametrize("name,scenario", CASES)
def test_batch_rk4_equals_simulate_for_every_mechanism(name, scenario):
    rows = _scenario_rows(name, scenario)
    fresh = _scenario_rows(name, scenario)        # fresh input objects for the single runs (controllers keep state)
    dt = rows[0][4]
    t_final = min(rows[0][5], 200 * dt)
    res = simulate_batch([r[0] for r in rows], np.array([r[1] for r in rows]), np.array([r[2] for r in rows]),
                         t_final, inputs=[r[3] for r in rows], dt=dt)
    for i, (plant, q0, v0, _, _, _) in enumerate(rows):
        single = simulate(plant, q0, v0, t_final, inputs=fresh[i][3], dt=dt)
        assert_same(single, res.trajectory(i), RK4_TOL)
    ref_in = _scenario_rows(name, scenario, n=1)[0][3]
    if ref_in is None or getattr(ref_in, "hold", True):      # held inputs: one value per step
        assert_reference(res.trajectory(0), rows[0][0], rows[0][1], rows[0][2], t_final, dt,
                         u_of=ref_in, hold=getattr(ref_in, "period", None))
    # distinct runs, not one copied (the mass row may coincide: e.g. a body whose motion is prescribed)
    assert len({r.tobytes() for r in res.q_final}) >= 2


@pytest.mark.slow
@pytest.mark.parametrize("name", lz.list_mechanisms())
def test_batch_adaptive_equals_simulate_for_every_mechanism(name):
    mech = lz.load(name)
    scenario = mech.spec.default_scenario
    rows = _scenario_rows(name, scenario, n=2)
    t_final = min(rows[0][5], 0.1)
    res = simulate_batch([r[0] for r in rows], np.array([r[1] for r in rows]), np.array([r[2] for r in rows]),
                         t_final, inputs=[r[3] for r in rows], dt=rows[0][4], integrator="adaptive")
    fresh = _scenario_rows(name, scenario, n=2)
    for i, (plant, q0, v0, _, dt, _) in enumerate(rows):
        single = simulate(plant, q0, v0, t_final, inputs=fresh[i][3], dt=dt, integrator="adaptive")
        assert_same(single, res.trajectory(i), ADAPTIVE_TOL)


# ------------------------------------------------------------------------------------------------
# generic paths on the toy models: chart Jacobian (free-flyer), per-row elements, constraints
# ------------------------------------------------------------------------------------------------
def _ff_rows(plant_of, n=3):
    model = G.free_flyer()
    rng = np.random.default_rng(5)
    Q = np.array([G.random_configuration(model, rng, box=0.5) for _ in range(n)])
    V = rng.normal(size=(n, model.nv))
    return model, plant_of(model), Q, V


@pytest.mark.parametrize("integrator,tol", [("rk4", RK4_TOL), ("adaptive", ADAPTIVE_TOL)])
def test_free_flyer_with_frame_spring_and_joint_spring(integrator, tol):
    """Quaternion manifold, per-row chart Jacobian, a frame spring (per-row element path) and a joint
    spring, Coulomb friction on the arm, a held input schedule."""
    def plant_of(model):
        model.damping[:] = 0.01
        model.friction[6] = 0.02
        return Plant(model, B=np.eye(model.nv)[:, 6:], elements=[
            SpringDamper("base_anchor", "arm_tip", k=20.0, c=0.3, l0=0.1), JointSpring("slider_joint", k=5.0, c=0.1)])
    model, plant, Q, V = _ff_rows(plant_of)
    inputs = PiecewiseConstant([(0.0, 0.05, [0.2, -0.1]), (0.05, 0.1, [-0.1, 0.3])])
    res = simulate_batch(plant, Q, V, 0.1, inputs=inputs, dt=1e-3, integrator=integrator, check_stiffness=False)
    assert "per-row force elements" in res.info["paths"] and "chart" in res.info["paths"]
    for i in range(len(Q)):
        single = simulate(plant, Q[i], V[i], 0.1, inputs=inputs, dt=1e-3, integrator=integrator,
                          check_stiffness=False)
        assert_same(single, res.trajectory(i), tol)
        if integrator == "rk4":
            assert_reference(res.trajectory(i), plant, Q[i], V[i], 0.1, 1e-3, u_of=inputs)


@pytest.mark.parametrize("mode", ["off", "require"])
def test_vectorised_joint_springs_and_constraints(mode):
    """Joint springs differing per row, and a velocity constraint on the skate: with the kernel off,
    the Python batch's vectorised path and its per-row Plant.evaluate path; with it required, the
    compiled kernel (which now covers both). Both against simulate and the independent reference."""
    from lagrangian_zoo import kernel
    with kernel.using(mode):
        _joint_springs_and_constraints(compiled=mode == "require")


def _joint_springs_and_constraints(compiled):
    model = G.skate()
    plants = [Plant(model, elements=[JointSpring("yaw", k=k, c=0.05, theta0=0.1)]) for k in (1.0, 2.0, 3.0)]
    Q = np.array([[0.0, 0.0, 0.3], [0.1, 0.0, -0.2], [0.0, 0.2, 0.5]])
    V = np.array([[0.2, 0.1, 1.0], [0.0, 0.3, -1.0], [0.1, 0.1, 0.0]])
    res = simulate_batch(plants, Q, V, 0.3, dt=1e-3)
    if compiled:
        assert res.info["paths"].startswith("compiled RK4 kernel")
    else:
        assert res.info["paths"].startswith("1 dynamics group(s);")           # all vectorised
    for i, p in enumerate(plants):
        assert_same(simulate(p, Q[i], V[i], 0.3, dt=1e-3), res.trajectory(i), RK4_TOL)
        assert_reference(res.trajectory(i), p, Q[i], V[i], 0.3, 1e-3)
    A = np.array([[1.0, -1.0, 0.0]])                                          # x' = y'
    cplant = Plant(G.skate(), constraints=[LinearVelocityConstraint(A)])
    V[:, 1] = V[:, 0]
    res = simulate_batch(cplant, Q, V, 0.3, dt=1e-3)
    # a LinearVelocityConstraint is not compiled (kernel.eligible names it): per-row Plant.evaluate
    assert "per-row Plant.evaluate" in res.info["paths"]
    for i in range(3):
        assert_same(simulate(cplant, Q[i], V[i], 0.3, dt=1e-3), res.trajectory(i), RK4_TOL)
        assert_reference(res.trajectory(i), cplant, Q[i], V[i], 0.3, 1e-3)
        assert abs(res.v_final[i] @ A[0]) < 1e-12


# ------------------------------------------------------------------------------------------------
# inputs acting on the whole batch
# ------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rotary():
    return lz.load("rotary_pendulum")


def _rotary_states(mech, n):
    rng = np.random.default_rng(7)
    states = [mech.to_model(rng.uniform(-0.5, 0.5, 3), rng.uniform(-1, 1, 3)) for _ in range(n)]
    return np.array([s[0] for s in states]), np.array([s[1] for s in states])


def test_batched_controller_equals_per_row_law(rotary):
    """A PD law on the arms written once for the whole batch (arrays) equals the same law run per
    trajectory by simulate, continuous and under zero-order hold."""
    plant = rotary.plant()
    Q, V = _rotary_states(rotary, 4)
    K = np.array([0.02, 0.01])

    def law(t, q, v):          # works on (nv,) and (B, nv) alike
        return -K * v[..., :2]

    for batch_in, single_in, ref_in in ((BatchContinuous(law), Continuous(law), {"continuous": True}),
                                        (BatchZeroOrderHold(law, 0.01), ZeroOrderHold(law, 0.01), {"hold": 0.01})):
        res = simulate_batch(plant, Q, V, 0.2, inputs=batch_in, dt=1e-3)
        for i in range(len(Q)):
            single = simulate(plant, Q[i], V[i], 0.2, inputs=single_in, dt=1e-3)
            assert_same(single, res.trajectory(i), RK4_TOL)
            assert_reference(single, plant, Q[i], V[i], 0.2, 1e-3, u_of=law, **ref_in)


class _CountingController:
    """Stateful: its output is the number of times it was sampled (would differ if the batch
    re-sampled a row at another row's switch times)."""
    def __init__(self):
        self.n = 0

    def __call__(self, t, q, v):
        self.n += 1
        return np.array([1e-3 * self.n, 0.0])

    def reset(self):
        self.n = 0


def test_rows_with_their_own_switch_times(rotary):
    """Each row is sampled at its own control period only; the union of switch times lies on the
    dt grid, so every row equals its single run."""
    plant = rotary.plant()
    Q, V = _rotary_states(rotary, 3)
    periods = (0.01, 0.02, 0.05)
    inputs = [ZeroOrderHold(_CountingController(), p) for p in periods]
    res = simulate_batch(plant, Q, V, 0.2, inputs=inputs, dt=1e-3)
    for i, p in enumerate(periods):
        single = simulate(plant, Q[i], V[i], 0.2, inputs=ZeroOrderHold(_CountingController(), p), dt=1e-3)
        assert_same(single, res.trajectory(i), RK4_TOL)
        assert_reference(single, plant, Q[i], V[i], 0.2, 1e-3, u_of=_CountingController(), hold=p)
        assert res.u[-1, i, 0] == pytest.approx(1e-3 * round(0.2 / p))   # sampled at t = 0, p, ..., 0.2 - p


def test_threads_and_decimation_change_nothing(rotary):
    plant = rotary.plant()
    Q, V = _rotary_states(rotary, 64)          # 2 x MIN_ROWS_PER_THREAD: two threads really run
    sc = rotary.spec.scenario("paper_torque_test", rotary)
    full = simulate_batch(plant, Q, V, 0.3, inputs=sc.inputs, threads=1)
    two = simulate_batch(plant, Q, V, 0.3, inputs=sc.inputs, threads=2, record_every=10)
    final_only = simulate_batch(plant, Q, V, 0.3, inputs=sc.inputs, threads=2, record_every=None, energy=False)
    np.testing.assert_array_equal(two.q, full.q[::10])           # the same columns computed, bit for bit
    np.testing.assert_array_equal(two.t, full.t[::10])
    np.testing.assert_array_equal(final_only.q_final, full.q_final)
    assert final_only.q.shape == (1, 64, plant.nq) and final_only.energy is None
    dt = float(full.t[1] - full.t[0])
    for i in (0, 63):
        assert_reference(full.trajectory(i), plant, Q[i], V[i], 0.3, dt, u_of=sc.inputs)


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_bad_thread_counts(bad):
    with pytest.raises(ZooError, match=r"threads = .* is not allowed; use a whole number >= 1"):
        check_threads(bad)


def test_bad_batch_input(rotary):
    plant = rotary.plant()
    Q, V = _rotary_states(rotary, 2)
    with pytest.raises(StateError, match="batch sizes disagree"):
        simulate_batch([plant] * 3, Q, V, 0.1)
    with pytest.raises(ZooError, match="record_every = 0 is not allowed"):
        simulate_batch(plant, Q, V, 0.1, record_every=0)
    with pytest.raises(StateError, match=r"batch sizes disagree: .* give \[2, 3\] trajectories"):
        simulate_batch(plant, Q, V, 0.1, inputs=[None] * 3)
    with pytest.raises(ZooError, match="cannot mix held inputs"):
        PerTrajectory([ZeroOrderHold(abs, 0.1), Continuous(abs)], 2)
    with pytest.raises(StateError, match="not on the model's configuration manifold"):
        simulate_batch(plant, Q * 2, V, 0.1)


def test_plants_needing_events_run_simulate_per_row(rotary):
    """Exact stick-slip Coulomb friction (event-driven, adaptive only) runs simulate row by row."""
    model = rotary.model.copy()
    model.friction[:] = 0.002
    plant = Plant(model, B=rotary.input_matrix(), coulomb="exact")
    Q, V = _rotary_states(rotary, 2)
    sc = rotary.spec.scenario("paper_torque_test", rotary)
    res = simulate_batch(plant, Q, V, 0.1, inputs=sc.inputs, record_every=5, integrator="adaptive")
    assert res.info["paths"].startswith("per-row simulate (exact stick-slip")
    for i in range(2):
        single = simulate(plant, Q[i], V[i], 0.1, inputs=sc.inputs, integrator="adaptive")
        np.testing.assert_array_equal(res.q[:, i], single["q"][::5])
        np.testing.assert_array_equal(res.work[:, i, 0], single["work_input"][::5])
    with pytest.raises(ZooError, match="a batched input cannot drive these plants"):
        simulate_batch(plant, Q, V, 0.1, inputs=BatchContinuous(lambda t, q, v: np.zeros((2, 2))),
                       integrator="adaptive")
    with pytest.raises(ZooError, match="needs the adaptive integrator"):
        simulate_batch(plant, Q, V, 0.1, inputs=sc.inputs)
