"""Benchmark against MuJoCo on the same URDF (``lagrangian-zoo bench``).

Both engines load the mechanism's URDF text: Pinocchio through ``lagrangian_zoo.load``, MuJoCo
through ``MjModel.from_xml_string`` (its URDF importer reads the joints' <dynamics damping>).
What is compared is the URDF's dynamics: a ``Plant`` with the URDF's viscous damping and the
mechanism's input map, without the spec's extra elements/constraints (``plant_extras``, which
MuJoCo cannot read from a URDF) and without Coulomb friction (MuJoCo's frictionloss is a
constraint, not the regularised law). MuJoCo runs RK4 (mjINT_RK4) at the same step with all
constraints disabled (mjDSBL_CONSTRAINT: no contacts, joint limits or frictionloss, which
Pinocchio does not model either), inputs as qfrc_applied = B u held over each step. Only fixed-base
mechanisms whose joints are all 1-dof are compared (MuJoCo's importer gives a URDF a fixed base).
Initial states are sampled about the mechanism's most stable equilibrium and the inputs are a tenth
of the default scenario's open-loop schedule (``_center``, ``_open_loop_inputs``): the same for both
engines, and regular motion, so that the agreement check can be tight.

Both of this project's RK4 timings use the compiled kernel (``lagrangian_zoo.kernel``) when it is
available, as ``simulate`` does; ``engine`` says which ran, and ``single.python_path_steps_per_s``
times the Python loop in the same run (what a machine without a C++ compiler gets).

Sections on rotary_pendulum's URDF in both engines (each timing the median of ``repeats`` runs
after an untimed warm-up, measured in the same process):
  single          one trajectory, RK4 at 1 ms for ``single_t`` s: ``simulate`` vs mujoco.rollout of
                  one trajectory (the C-to-C comparison, ``ratio_vs_mujoco``) and vs a Python loop
                  of mj_step (``ratio_vs_mj_step_loop``);
  batch           ``batch_B`` trajectories x ``batch_steps`` steps: ``simulate_batch`` vs
                  ``mujoco.rollout`` at equal thread counts (1 and 2), trajectory-steps per second;
  work_precision  an integrator-order comparison: the wall time to reach a final-state error <= 1e-8
                  (max over trajectories and coordinates of |angle| and |rate| errors) against a
                  tightly integrated reference (batched DOP853 at rtol 1e-13), this project's faster
                  of batched RK4 and batched DOP853 (8th order) vs MuJoCo's RK4 (4th order) at the
                  fewest steps that reach it (``rk4_vs_mujoco``: RK4 against RK4). Step counts are
                  searched on the grid that puts the inputs' switches on step boundaries
                  (``grid_unit``, ``fewest_steps``);
  agreement       the two engines' trajectories (single, batch: all samples) agree within
                  AGREEMENT_TOL; otherwise the timings are void and ``bench`` fails;
  floor           the cost of one abaInParallel state per thread count, and the batch engine's
                  fraction of the RK4 floor (4 such calls per step).
On real models against the project's MJCF export (``bench_scenarios``; MuJoCo lacks what MJCF
cannot say, so only costs are compared, never trajectories):
  largest         the mechanism with the most velocities (rail_vehicle): its passive scenario's Plant
                  (force elements included) in ``simulate`` and ``simulate_batch``, whatever path
                  they take (reported), vs rollout and an mj_step loop;
  scenarios       every mechanism's ``passive`` and main controlled scenario (``controlled_scenario``)
                  in ``simulate`` vs MuJoCo, steps/s and ``ratio_vs_mujoco``.
"""
from __future__ import annotations

import statistics

import numpy as np

from . import kernel
from .batch import simulate_batch
from .bench_scenarios import clock, timed
from .errors import ZooError
from .inputs import Constant, PiecewiseConstant
from .joints import ANGLE_JOINTS, ONE_DOF_JOINTS
from .mechanism import list_mechanisms, load
from .plant import Plant
from .simulate import simulate

# Same ODE, same RK4 step, two implementations: differences are round-off, amplified along the
# trajectory (MuJoCo diagonalises the URDF inertias, and sums in another order). 1e-8 [rad, rad/s]
# is ~1e4 x the measured difference on rotary_pendulum, and 1e6 x below what a modelling
# difference (a missing damping term, an inertia off by 1e-6 relative) produces.
AGREEMENT_TOL = 1e-8
TARGET_ERROR = 1e-8

# Sizes. Every section times its runs after an untimed warm-up (set-up and first-use costs out);
# --quick keeps each figure's meaning (the same integrator-order search: its winner depends on the
# number of trajectories; the same kinds of runs) with fewer trajectories and steps elsewhere, so
# that its ratios reproduce the full ones.
# real_budget, scenario_budget: about how long [s] one timed figure of this project runs.
# python_budget, wp_budget: the same for the Python-path single run and the integrator-order timings.
FULL = dict(single_t=10.0, batch_B=200, batch_steps=1000, wp_B=20, wp_T=2.0, repeats=3,
            real_B=8, real_budget=2.0, scenario_budget=2.0, python_budget=1.0, wp_budget=1.0)
QUICK = dict(single_t=2.0, batch_B=100, batch_steps=400, wp_B=20, wp_T=2.0, repeats=3,
             real_B=2, real_budget=0.3, scenario_budget=0.3, python_budget=0.2, wp_budget=0.2)


def _mujoco():
    try:
        import mujoco
        from mujoco import rollout
    except ImportError:
        raise ZooError("bench needs MuJoCo: pip install 'lagrangian-zoo[bench]'") from None
    return mujoco, rollout


class _Rollout:
    """mujoco.rollout.Rollout (a persistent thread pool), or the rollout function on older MuJoCo."""

    def __init__(self, nthread):
        _, self._mod = _mujoco()
        self._ro = self._mod.Rollout(nthread=nthread) if hasattr(self._mod, "Rollout") else None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self._ro is not None:
            self._ro.close()

    def rollout(self, *args, **kwargs):
        return (self._ro or self._mod).rollout(*args, **kwargs)


def _median_time(fn, repeats, threads=1):
    """Median of ``repeats`` timed calls (the clock of ``bench_scenarios.clock(threads)``)."""
    now = clock(threads)
    times = []
    for _ in range(repeats):
        start = now()
        fn()
        times.append(now() - start)
    return statistics.median(times)


def comparable(mech) -> bool:
    """A fixed base and 1-dof joints only (what MuJoCo's URDF importer builds the same way)."""
    return mech.spec.root_joint is None and all(j.shortname() in ONE_DOF_JOINTS for j in mech.model.joints[1:])


class Pair:
    """The same URDF in both engines, with the maps between their states."""

    def __init__(self, mech):
        mujoco, _ = _mujoco()
        self.mujoco = mujoco
        self.mech = mech
        model = mech.model.copy()
        model.friction[:] = 0.0
        self.plant = Plant(model, B=mech.input_matrix())
        self.m = mujoco.MjModel.from_xml_string(mech.urdf)
        self.m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        self.m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        self.m.opt.gravity[:] = np.asarray(model.gravity.linear)
        self.m.dof_frictionloss[:] = 0.0
        self.d = mujoco.MjData(self.m)
        # joint by joint: (pinocchio idx_q, idx_v, continuous?, mujoco qposadr, dofadr)
        self.slots = []
        self.prismatic = [j.shortname().startswith("JointModelP") for j in model.joints[1:]]
        for j, name in zip(model.joints[1:], model.names[1:]):
            mj = self.m.joint(name)
            self.slots.append((j.idx_q, j.idx_v, j.shortname() in ANGLE_JOINTS, int(mj.qposadr[0]), int(mj.dofadr[0])))
        if self.m.nv != model.nv:
            raise ZooError(f"{mech.name}: MuJoCo builds {self.m.nv} velocities from the URDF, Pinocchio {model.nv}")
        damping = np.zeros(model.nv)
        for _, iv, _, _, da in self.slots:
            damping[iv] = self.m.dof_damping[da]
        if not np.allclose(damping, model.damping, rtol=1e-12, atol=0):
            raise ZooError(f"{mech.name}: MuJoCo read damping {damping.tolist()} from the URDF, Pinocchio "
                           f"{np.asarray(model.damping).tolist()}")
        self.spec_full = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.nstate = mujoco.mj_stateSize(self.m, self.spec_full)

    # state maps ----------------------------------------------------------------------------
    def to_mj(self, q, v):
        qpos, qvel = np.zeros(self.m.nq), np.zeros(self.m.nv)
        for iq, iv, angle, qa, da in self.slots:
            qpos[qa] = np.arctan2(q[..., iq + 1], q[..., iq]) if angle else q[iq]
            qvel[da] = v[iv]
        return qpos, qvel

    def angles(self, Q, V):
        """(..., nv) joint angles/displacements and rates from Pinocchio states."""
        th = np.empty(Q.shape[:-1] + (len(self.slots),))
        om = np.empty_like(th)
        for k, (iq, iv, angle, _, _) in enumerate(self.slots):
            th[..., k] = np.arctan2(Q[..., iq + 1], Q[..., iq]) if angle else Q[..., iq]
            om[..., k] = V[..., iv]
        return th, om

    def mj_angles(self, states):
        """(..., nv) angles and rates from MuJoCo full-physics states (time, qpos, qvel, ...)."""
        qpos = states[..., 1:1 + self.m.nq]
        qvel = states[..., 1 + self.m.nq:1 + self.m.nq + self.m.nv]
        th = np.stack([qpos[..., qa] for _, _, _, qa, _ in self.slots], axis=-1)
        om = np.stack([qvel[..., da] for _, _, _, _, da in self.slots], axis=-1)
        return th, om

    def initial_states(self, Q, V):
        out = np.empty((len(Q), self.nstate))
        d = self.d
        for i, (q, v) in enumerate(zip(Q, V)):
            d.time = 0.0
            d.qpos[:], d.qvel[:] = self.to_mj(q, v)
            self.mujoco.mj_getState(self.m, d, out[i], self.spec_full)
        return out

    def qfrc(self, U):
        """Generalised input forces in MuJoCo's dof order for inputs U (..., nu)."""
        tau = U @ self.plant.B.T
        out = np.zeros(tau.shape[:-1] + (self.m.nv,))
        for _, iv, _, _, da in self.slots:
            out[..., da] = tau[..., iv]
        return out


INPUT_SCALE = 0.1


def _open_loop_inputs(mech):
    """A tenth of the default scenario's schedule if it is open loop, else zero input: enough to
    drive every actuated joint, gentle enough that the motion stays regular (see _center)."""
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    nu = len(mech.spec.actuated)
    if isinstance(sc.inputs, PiecewiseConstant):
        return PiecewiseConstant([(a, b, INPUT_SCALE * v) for a, b, v in sc.inputs.segments], nu=nu)
    if isinstance(sc.inputs, Constant):
        return Constant(INPUT_SCALE * sc.inputs.value)
    return Constant(np.zeros(nu))


def _center(pair):
    """The configuration the benchmark's states are sampled around: the mechanism's most stable
    named equilibrium (smallest largest real part of the linearisation's poles; the URDF plant),
    else Pinocchio's neutral configuration. In chaotic motion (a rotary pendulum tumbling about
    upright) round-off differences between two engines grow like e^(lambda t) and no tolerance
    could tell a modelling error from chaos; about a stable equilibrium they stay at round-off."""
    import pinocchio as pin
    from .control.linearize import linearize
    mech = pair.mech
    best = None
    for p in mech.spec.equilibria.values():
        try:
            q, _ = mech.to_model(p)
            growth = float(np.linalg.eigvals(linearize(pair.plant, q).A).real.max())
        except (ZooError, np.linalg.LinAlgError, ValueError):
            continue
        if best is None or growth < best[0]:
            best = (growth, q)
    return best[1] if best else pin.neutral(pair.plant.model)


def _schedule(inputs, t):
    return np.array([np.asarray(inputs(tt), dtype=float) for tt in t])


def _random_states(pair, B, seed=0):
    """B states about _center: angles +-0.3 rad, displacements +-5 mm, rates +-0.5 rad/s or m/s."""
    rng = np.random.default_rng(seed)
    model = pair.plant.model
    center = _center(pair)
    Q = np.tile(center, (B, 1))
    V = np.zeros((B, model.nv))
    for (iq, iv, angle, _, _), prismatic in zip(pair.slots, pair.prismatic):
        if angle:
            th = np.arctan2(center[iq + 1], center[iq]) + rng.uniform(-0.3, 0.3, B)
            Q[:, iq], Q[:, iq + 1] = np.cos(th), np.sin(th)
        else:
            Q[:, iq] += rng.uniform(-1, 1, B) * (0.005 if prismatic else 0.3)
        V[:, iv] = rng.uniform(-0.5, 0.5, B)
    return Q, V


def bench_mechanism(mech, cfg, threads=(1, 2), log=print) -> dict:
    """single, batch, floor, agreement and the integrator-order comparison on the URDF pair."""
    mujoco, _ = _mujoco()
    pair = Pair(mech)
    plant, m = pair.plant, pair.m
    dt = 1e-3
    inputs = _open_loop_inputs(mech)
    out = {"mechanism": mech.name, "model": "URDF (both engines read the same file)", "nv": int(plant.nv), "dt": dt}
    out["single"], single_diff = _single(pair, inputs, cfg, log)
    out["batch"], agreement, out["floor"] = _batch(pair, inputs, cfg, threads, log)
    agreement = {"tolerance": AGREEMENT_TOL, "single_max_diff": single_diff, **agreement}
    agreement["max_diff"] = max(v for k, v in agreement.items() if k.endswith("max_diff"))
    agreement["ok"] = bool(agreement["max_diff"] <= AGREEMENT_TOL)
    out["agreement"] = agreement
    # ---- integrator order (only when the engines agree: else there is no common reference) -----
    if agreement["ok"]:
        out["work_precision"] = _work_precision(pair, inputs, cfg, log)
    else:
        out["work_precision"] = {"what": WORK_PRECISION_WHAT, "target_error": TARGET_ERROR,
                                 "speedup_vs_mujoco": None, "skipped": "the engines disagree"}
        log(f"{mech.name} agreement FAILED: max |diff| {agreement['max_diff']:.3g} > {AGREEMENT_TOL:g}")
    m.opt.timestep = dt
    return out


def _single(pair, inputs, cfg, log):
    """One trajectory, RK4 at 1 ms: ``simulate`` against mujoco.rollout of one trajectory (C to C)
    and against a Python loop of mj_step (what a MuJoCo user stepping from Python gets)."""
    mujoco, _ = _mujoco()
    plant, m, reps = pair.plant, pair.m, cfg["repeats"]
    dt = 1e-3
    T = cfg["single_t"]
    n = int(round(T / dt))
    q0, v0 = _random_states(pair, 1, seed=1)
    q0, v0 = q0[0], v0[0]
    qfrc = pair.qfrc(_schedule(inputs, np.arange(n) * dt))
    m.opt.timestep = dt

    def ours():
        return simulate(plant, q0, v0, T, inputs=inputs, dt=dt)
    r_single = ours()                       # warm-up (first-use costs), and the result compared
    t_ours = _median_time(ours, reps)

    def mj_loop():
        d = pair.d
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:] = pair.to_mj(q0, v0)
        qs = np.empty((n + 1, m.nq))
        vs = np.empty((n + 1, m.nv))
        qs[0], vs[0] = d.qpos, d.qvel
        for k in range(n):
            d.qfrc_applied[:] = qfrc[k]
            mujoco.mj_step(m, d)
            qs[k + 1], vs[k + 1] = d.qpos, d.qvel
        return qs, vs
    t_loop = _median_time(mj_loop, reps)
    init = pair.initial_states(q0[None], v0[None])
    control = np.ascontiguousarray(qfrc[None])
    with _Rollout(0) as ro:
        def mj_rollout():
            return ro.rollout(m, [pair.d], init, control, control_spec=mujoco.mjtState.mjSTATE_QFRC_APPLIED,
                              nstep=n)[0]
        states = mj_rollout()
        t_roll = _median_time(mj_rollout, reps)
    engine = "compiled kernel" if kernel.for_plant(plant) is not None else "python"
    with kernel.using("off"):       # the Python path, for reference (what a machine without a compiler gets)
        python_single = timed(lambda: simulate(plant, q0, v0, T, inputs=inputs, dt=dt), cfg["python_budget"],
                              reps)[0]
    qs, vs = mj_loop()
    th, om = pair.angles(r_single["q"], r_single["v"])
    th_mj = np.stack([qs[:, qa] for _, _, _, qa, _ in pair.slots], axis=-1)
    om_mj = np.stack([vs[:, da] for _, _, _, _, da in pair.slots], axis=-1)
    th_ro, om_ro = pair.mj_angles(states[0])
    diff = max(_angle_diff(th, th_mj), float(np.abs(om - om_mj).max()),
               _angle_diff(th[1:], th_ro), float(np.abs(om[1:] - om_ro).max()))
    out = {"steps": n, "engine": engine, "ours_steps_per_s": n / t_ours,
           "mujoco_rollout_steps_per_s": n / t_roll, "ratio_vs_mujoco_rollout": t_roll / t_ours,
           "mujoco_mj_step_loop_steps_per_s": n / t_loop, "ratio_vs_mj_step_loop": t_loop / t_ours,
           "ratio_vs_mujoco": t_roll / t_ours,            # the C-to-C comparison
           "python_path_steps_per_s": n / python_single, "python_path_ratio_vs_mujoco": t_roll / python_single}
    log(f"{pair.mech.name} single ({engine}): {n / t_ours:,.0f} steps/s vs MuJoCo rollout {n / t_roll:,.0f}, "
        f"mj_step loop {n / t_loop:,.0f} (Python path {n / python_single:,.0f})")
    return out, diff


def _batch(pair, inputs, cfg, threads, log):
    """B trajectories: ``simulate_batch`` against mujoco.rollout at equal thread counts; the
    agreement of their trajectories; the abaInParallel floor."""
    mujoco, _ = _mujoco()
    plant, m, reps = pair.plant, pair.m, cfg["repeats"]
    dt = 1e-3
    m.opt.timestep = dt
    B, nstep = cfg["batch_B"], cfg["batch_steps"]
    Tb = nstep * dt
    Q, V = _random_states(pair, B, seed=2)
    init = pair.initial_states(Q, V)
    control = np.ascontiguousarray(np.broadcast_to(pair.qfrc(_schedule(inputs, np.arange(nstep) * dt)),
                                                   (B, nstep, m.nv)))
    cspec = mujoco.mjtState.mjSTATE_QFRC_APPLIED
    out = {"trajectories": B, "steps": nstep}
    agreement, floor, fractions = {}, {}, {}
    for th_n in threads:
        datas = [mujoco.MjData(m) for _ in range(th_n)]
        with _Rollout(th_n if th_n > 1 else 0) as ro:
            def run_mj():
                return ro.rollout(m, datas, init, control, control_spec=cspec, nstep=nstep)
            states = run_mj()[0]   # warm-up (thread pool start), and the states compared
            t_mj = _median_time(run_mj, reps, th_n)

        def run_ours():
            return simulate_batch(plant, Q, V, Tb, inputs=inputs, dt=dt, threads=th_n, energy=False)
        res = run_ours()           # warm-up, and the result compared
        t_ours = _median_time(run_ours, reps, th_n)
        out["engine"] = "compiled kernel" if res.info["paths"].startswith("compiled") else "python"
        ours_rate, mj_rate = B * nstep / t_ours, B * nstep / t_mj
        out[f"threads_{th_n}"] = {"ours_traj_steps_per_s": ours_rate, "mujoco_traj_steps_per_s": mj_rate,
                                  "ratio_vs_mujoco": t_mj / t_ours}
        log(f"{pair.mech.name} batch {B} x {nstep}, {th_n} thread(s): {ours_rate:,.0f} vs mujoco.rollout "
            f"{mj_rate:,.0f} trajectory-steps/s")
        th_o, om_o = pair.angles(res.q[1:], res.v[1:])           # rollout's states are after each step
        th_m, om_m = pair.mj_angles(np.swapaxes(states, 0, 1))
        agreement[f"batch_threads_{th_n}_max_diff"] = max(_angle_diff(th_o, th_m), float(np.abs(om_o - om_m).max()))
        del res, states
        # floor: one abaInParallel state
        cost = _aba_cost(plant, Q, V, th_n, reps)
        floor[f"threads_{th_n}"] = {"us_per_state": cost * 1e6, "rk4_floor_traj_steps_per_s": 1 / (4 * cost),
                                    "batch_fraction_of_floor": ours_rate * 4 * cost}
        fractions[th_n] = ours_rate * 4 * cost
    floor["batch_fraction_of_floor"] = fractions[threads[0]]
    return out, agreement, floor


def _angle_diff(a, b):
    return float(np.abs((a - b + np.pi) % (2 * np.pi) - np.pi).max())


FLOOR_STATES = 1000      # states per abaInParallel call of the floor (the same in --quick and full)


def _aba_cost(plant, Q, V, threads, reps):
    """Seconds per state of abaInParallel on FLOOR_STATES states (Q, V tiled to that many)."""
    import pinocchio as pin
    k = int(np.ceil(FLOOR_STATES / len(Q)))
    Q, V = np.tile(Q, (k, 1))[:FLOOR_STATES], np.tile(V, (k, 1))[:FLOOR_STATES]
    pool = pin.ModelPool(plant.model, threads)
    tau = np.zeros_like(V)
    A = np.empty_like(V)
    calls = 20

    def run():
        for _ in range(calls):
            pin.abaInParallel(threads, pool, Q.T, V.T, tau.T, A.T)
    return _median_time(run, reps, threads) / (calls * len(Q))


def _final_error(pair, th, om, th_ref, om_ref):
    return max(_angle_diff(th, th_ref), float(np.abs(om - om_ref).max()))


WORK_PRECISION_WHAT = ("integrator-order comparison: the wall time each engine needs to reach a final-state error "
                       "<= target, this project with its best integrator (DOP853, 8th order, or RK4) against "
                       "MuJoCo's RK4 (4th order); rk4_vs_mujoco is the same comparison at the same order")


def _work_precision(pair, inputs, cfg, log):
    """Fewest steps (or loosest tolerance) of each engine with final-state error <= TARGET_ERROR,
    and its wall time: an integrator-order comparison (see WORK_PRECISION_WHAT)."""
    mujoco, _ = _mujoco()
    plant, m = pair.plant, pair.m
    B, T, reps, budget = cfg["wp_B"], cfg["wp_T"], cfg["repeats"], cfg["wp_budget"]
    Q, V = _random_states(pair, B, seed=3)
    ref = simulate_batch(plant, Q, V, T, inputs=inputs, dt=T / 10, integrator="adaptive", rtol=1e-13, atol=1e-15,
                         record_every=None, energy=False)
    th_ref, om_ref = pair.angles(ref.q_final, ref.v_final)
    unit = grid_unit(inputs, T)
    tried = {"ours": [], "mujoco": []}

    def ours_error(**kw):
        r = simulate_batch(plant, Q, V, T, inputs=inputs, record_every=None, energy=False, **kw)
        return _final_error(pair, *pair.angles(r.q_final, r.v_final), th_ref, om_ref)

    adaptive = None
    # batched DOP853: loosen rtol until the error exceeds the target
    for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
        kw = dict(integrator="adaptive", rtol=rtol, atol=rtol * 1e-2, dt=T)
        err = ours_error(**kw)
        tried["ours"].append({"integrator": "adaptive", "rtol": rtol, "error": err})
        if err <= TARGET_ERROR:
            t = timed(lambda: ours_error(**kw), budget, reps)[0]
            adaptive = {"integrator": "adaptive (DOP853, batched error norm)", "rtol": rtol, "error": err, "seconds": t}
            break

    # batched RK4: the fewest steps that reach the target
    def rk4_error(n):
        err = ours_error(integrator="rk4", dt=T / n, check_stiffness=False)
        tried["ours"].append({"integrator": "rk4", "n": n, "dt": T / n, "error": err})
        return err
    rk4 = None
    n, err = fewest_steps(rk4_error, T, unit)
    if n is not None:
        kw = dict(integrator="rk4", dt=T / n, check_stiffness=False)
        rk4 = {"integrator": "rk4", "n": n, "dt": T / n, "error": err,
               "seconds": timed(lambda: ours_error(**kw), budget, reps)[0]}
    candidates = [c for c in (adaptive, rk4) if c is not None]
    best = min(candidates, key=lambda c: c["seconds"]) if candidates else None
    mj = None
    with _Rollout(0) as ro:
        runs = MujocoRuns(pair, inputs, Q, V, T, ro)

        def mj_error(n):
            err = runs.error(n, th_ref, om_ref)
            tried["mujoco"].append({"n": n, "dt": T / n, "error": err})
            return err
        n, err = fewest_steps(mj_error, T, unit)
        if n is not None:
            mj = {"integrator": "MuJoCo RK4", "n": n, "dt": T / n, "error": err,
                  "seconds": timed(runs.runner(n), budget, reps)[0]}
    m.opt.timestep = 1e-3
    out = {"what": WORK_PRECISION_WHAT, "target_error": TARGET_ERROR, "trajectories": B, "t_final": T,
           "step_unit": unit, "ours": best, "ours_rk4": rk4, "ours_adaptive": adaptive, "mujoco": mj,
           "speedup_vs_mujoco": None, "rk4_vs_mujoco": None, "tried": tried}
    if best is None or mj is None:
        return out
    out["speedup_vs_mujoco"] = mj["seconds"] / best["seconds"]
    if rk4 is not None:
        out["rk4_vs_mujoco"] = mj["seconds"] / rk4["seconds"]
    log(f"{pair.mech.name} integrator order: ours {best['integrator']} {best['seconds']:.3g} s, "
        f"MuJoCo RK4 n = {mj['n']} (dt {mj['dt']:.4g} s) {mj['seconds']:.3g} s"
        + (f"; our RK4 n = {rk4['n']} {rk4['seconds']:.3g} s" if rk4 else ""))
    return out


class MujocoRuns:
    """MuJoCo's batched RK4 runs of the work-precision trajectories at n steps over [0, T]."""

    def __init__(self, pair, inputs, Q, V, T, ro):
        self.pair, self.inputs, self.T, self.ro = pair, inputs, T, ro
        self.init = pair.initial_states(Q, V)
        self.datas = [pair.mujoco.MjData(pair.m)]

    def runner(self, n):
        """A function running all trajectories for n steps of T / n (inputs held over each step)."""
        pair, m = self.pair, self.pair.m
        control = np.ascontiguousarray(np.broadcast_to(pair.qfrc(_schedule(self.inputs, np.arange(n) * (self.T / n))),
                                                       (len(self.init), n, m.nv)))
        cspec = pair.mujoco.mjtState.mjSTATE_QFRC_APPLIED

        def run():
            m.opt.timestep = self.T / n
            return self.ro.rollout(m, self.datas, self.init, control, control_spec=cspec, nstep=n)[0]
        return run

    def error(self, n, th_ref, om_ref) -> float:
        """Final-state error of the n-step run against the reference angles and rates."""
        th, om = self.pair.mj_angles(self.runner(n)()[:, -1])
        return _final_error(self.pair, th, om, th_ref, om_ref)


def grid_unit(inputs, T, max_unit=10_000) -> int:
    """The smallest k such that, with n a multiple of k, every breakpoint of the input schedule in
    (0, T) falls on the grid of n steps of T / n. A breakpoint inside a step is a jump that step
    integrates at first order (MuJoCo holds the input of the step's start): a step search over
    other n measures that jump, not the integrator (odd n miss the switch at 1 s of a 2 s run)."""
    from fractions import Fraction
    unit = 1
    for b in inputs.breakpoints(0.0, T):
        frac = Fraction(float(b) / T).limit_denominator(max_unit)
        if abs(float(frac) * T - b) > 1e-12 * T:
            raise ZooError(f"input breakpoint {b} s is not a simple fraction of the horizon {T} s")
        unit = unit * frac.denominator // np.gcd(unit, frac.denominator)
    return int(unit)


def fewest_steps(error_of, T, unit=1, n_max=200_000):
    """(n, error): the fewest steps n (a multiple of ``unit``) over [0, T] with error_of(n) <=
    TARGET_ERROR, and its error; (None, None) if even n_max steps miss it.

    The error is taken as decreasing in n (the integrator's asymptotic regime). Two runs (1 ms and
    0.5 ms) give the observed order p of error ~ C dt^p and a predicted n; a bracket [fails, meets]
    around it is found by widening 3 % at a time and then bisected down to one unit."""
    def up(n):
        return max(unit, int(np.ceil(n / unit)) * unit)
    n0 = up(T / 1e-3)
    e0, e1 = error_of(n0), error_of(up(2 * n0))
    known = {n0: e0, up(2 * n0): e1}

    def err(n):
        if n not in known:
            known[n] = error_of(n)
        return known[n]
    p = float(np.clip(np.log2(e0 / e1) if e1 > 0 and e0 > 0 else 4.0, 1.0, 10.0))
    guess = up(n0 * (max(e0, 1e-300) / TARGET_ERROR) ** (1 / p)) if e0 > 0 else unit
    guess = min(max(guess, unit), up(n_max))
    # bracket: lo fails (or is 0: no fewer step count exists), hi meets
    if err(guess) <= TARGET_ERROR:
        hi, lo = guess, guess
        while lo > 0 and err(lo) <= TARGET_ERROR:
            hi = lo
            lo = up(lo * 0.97) if up(lo * 0.97) < lo else lo - unit
    else:
        lo, hi = guess, guess
        while err(hi) > TARGET_ERROR:
            lo = hi
            if hi >= n_max:
                return None, None
            hi = min(up(hi * 1.03) if up(hi * 1.03) > hi else hi + unit, up(n_max))
    while hi - lo > unit:                     # bisection on multiples of unit
        mid = lo + ((hi - lo) // unit // 2) * unit
        if err(mid) <= TARGET_ERROR:
            hi = mid
        else:
            lo = mid
    return hi, known[hi]


def largest_mechanism() -> str | None:
    """The mechanism with the most velocities (ties: by name), other than rotary_pendulum."""
    best = None
    for name in list_mechanisms():
        if name == "rotary_pendulum":
            continue
        try:
            mech = load(name)
        except ZooError:
            continue
        if best is None or mech.model.nv > best[0]:
            best = (mech.model.nv, name)
    return best[1] if best else None


def bench_real_model(name, cfg, threads=(1, 2), log=print) -> dict:
    """single and batch on a mechanism's real model: the Plant of its passive scenario (force
    elements, constraints included), whatever path ``simulate``/``simulate_batch`` take, against
    MuJoCo on the MJCF export (one rollout, a Python mj_step loop, batched rollout). The
    trajectories are not compared (the MJCF lacks what ``mujoco_omits`` lists)."""
    from .bench_scenarios import marginal_rate, path_of, setup, steps_for
    mujoco, _ = _mujoco()
    su = setup(load(name), "passive")
    sc, plant, q0, v0, mj = su.sc, su.plant, su.q0, su.v0, su.mujoco
    dt, budget, total = sc.dt, cfg["real_budget"], max(1, int(round(sc.t_final / sc.dt)))
    out = {"mechanism": name, "model": "real model (the passive scenario's Plant) against its MJCF export",
           "nv": int(plant.nv), "dt": dt, "mujoco_omits": mj.omits}

    def ours(n):
        return simulate(plant, q0, v0, n * dt, dt=dt)
    path = path_of(ours(10), plant, None)               # warm-up
    n = steps_for(ours, total, budget)
    r_ours, _, _ = marginal_rate(ours, n, budget)
    m, d = mj.m, mj.d
    rollouts = {}

    def ro_run(k):
        if k not in rollouts:
            rollouts[k] = mj.runner(k)
            rollouts[k]()                                # warm-up
        return rollouts[k]()

    def mj_loop(k):
        mujoco.mj_setState(m, d, mj.init, mj.spec)
        qs = np.empty((k + 1, m.nq))
        qs[0] = d.qpos
        for i in range(k):
            mujoco.mj_step(m, d)
            qs[i + 1] = d.qpos
        return qs
    r_ro, _, _ = marginal_rate(ro_run, n, budget / 4)
    r_loop, _, _ = marginal_rate(mj_loop, n, budget / 4)
    out["single"] = {"steps": n, "engine": path, "ours_steps_per_s": r_ours,
                     "mujoco_rollout_steps_per_s": r_ro, "ratio_vs_mujoco_rollout": r_ours / r_ro,
                     "mujoco_mj_step_loop_steps_per_s": r_loop, "ratio_vs_mj_step_loop": r_ours / r_loop,
                     "ratio_vs_mujoco": r_ours / r_ro, "rates": "marginal (bench_scenarios.marginal_rate)"}
    log(f"{name} real model single ({path}, {n} steps of {dt:g} s): {r_ours:,.0f} steps/s vs MuJoCo rollout "
        f"{r_ro:,.0f}, mj_step loop {r_loop:,.0f}")
    # batch: B copies of the passive start, rates perturbed by up to 1e-3 rad/s or m/s (regular motion)
    B = cfg["real_B"]
    V = v0 + np.random.default_rng(4).uniform(-1e-3, 1e-3, (B, plant.nv))
    Q = np.tile(q0, (B, 1))
    init = np.empty((B, mj.init.size))
    for i in range(B):                # the set-up start (a planar root's settled slide kept), rates of row i
        mujoco.mj_setState(m, d, mj.init, mj.spec)
        d.qvel[:] = mj.map.to_mujoco(q0, V[i])[1]
        mujoco.mj_getState(m, d, init[i], mj.spec)
    out["batch"] = {"trajectories": B}
    for th_n in threads:
        def run_ours(k):
            return simulate_batch(plant, Q, V, k * dt, dt=dt, threads=th_n, energy=False, record_every=None)
        res = run_ours(2)
        out["batch"]["engine"] = res.info["paths"]
        nb = out["batch"]["steps"] = out["batch"].get("steps") or steps_for(run_ours, total, budget)
        t_b, _ = timed(lambda: run_ours(nb), budget, threads=th_n)
        datas = [mujoco.MjData(m) for _ in range(th_n)]
        with _Rollout(th_n if th_n > 1 else 0) as ro:
            def run_mj():
                return ro.rollout(m, datas, init, nstep=nb)
            run_mj()
            t_m, _ = timed(run_mj, budget / 4, threads=th_n)
        out["batch"][f"threads_{th_n}"] = {"ours_traj_steps_per_s": B * nb / t_b,
                                           "mujoco_traj_steps_per_s": B * nb / t_m, "ratio_vs_mujoco": t_m / t_b}
        log(f"{name} real model batch {B} x {nb}, {th_n} thread(s): {B * nb / t_b:,.0f} vs mujoco.rollout "
            f"{B * nb / t_m:,.0f} trajectory-steps/s")
    lacks = "; ".join(s.split(":")[0] for s in mj.omits)
    out["agreement"] = {"applicable": False, "ok": True, "why": f"different models: the MJCF export lacks {lacks}"}
    return out


def scenario_mechanisms() -> list[str]:
    """The mechanisms whose scenarios the ``scenarios`` section times: all registered ones."""
    return list_mechanisms()


def run_bench(quick: bool = False, log=print, clock_name: str = "wall") -> dict:
    """Every section (see the module docstring); ``log`` gets one progress line per item;
    ``clock_name``: "wall" or "cpu" (``bench_scenarios.use_clock``)."""
    from .bench_scenarios import scenarios_section, use_clock
    use_clock(clock_name)
    cfg = QUICK if quick else FULL
    log("rotary_pendulum: the same URDF in both engines")
    out = bench_mechanism(load("rotary_pendulum"), cfg, log=log)
    other = largest_mechanism()
    out["largest"] = bench_real_model(other, cfg, log=log) if other else None
    out["scenarios"] = scenarios_section(scenario_mechanisms(), cfg["scenario_budget"], log)
    out["config"] = {"quick": quick, "clock": clock_name, **cfg, "agreement_tolerance": AGREEMENT_TOL,
                     "target_error": TARGET_ERROR}
    out["agreement"]["all_ok"] = out["agreement"]["ok"]
    return out


def format_table(res: dict) -> str:
    rows = []
    for r in [res] + ([res["largest"]] if res.get("largest") else []):
        name = r["mechanism"]
        s = r["single"]
        label = "single (1 traj, RK4 1 ms)" if r is res else f"single, real model (RK4 {r['dt']:g} s)"
        rows.append((name, label + " vs rollout", "1", f"{s['ours_steps_per_s']:,.0f}",
                     f"{s['mujoco_rollout_steps_per_s']:,.0f}", f"{s['ratio_vs_mujoco_rollout']:.2f}", "steps/s"))
        rows.append((name, label + " vs mj_step loop", "1", f"{s['ours_steps_per_s']:,.0f}",
                     f"{s['mujoco_mj_step_loop_steps_per_s']:,.0f}", f"{s['ratio_vs_mj_step_loop']:.2f}", "steps/s"))
        for k in ("threads_1", "threads_2"):
            b = r["batch"].get(k)
            if b:
                rows.append((name, f"batch ({r['batch']['trajectories']} x {r['batch']['steps']})", k[-1],
                             f"{b['ours_traj_steps_per_s']:,.0f}", f"{b['mujoco_traj_steps_per_s']:,.0f}",
                             f"{b['ratio_vs_mujoco']:.2f}", "traj-steps/s"))
        w = r.get("work_precision") or {}
        if w.get("speedup_vs_mujoco"):
            setting = (f"rtol {w['ours']['rtol']:g}" if "rtol" in w["ours"] else f"n {w['ours']['n']}")
            rows.append((name, f"integrator order (err <= {w['target_error']:g})", "1",
                         f"{w['ours']['seconds']:.3g} s ({w['ours']['integrator'].split(' ')[0]}, {setting})",
                         f"{w['mujoco']['seconds']:.3g} s (RK4, n {w['mujoco']['n']})",
                         f"{w['speedup_vs_mujoco']:.2f}", "speedup"))
            if w.get("rk4_vs_mujoco"):
                rows.append((name, "  same order: RK4 vs RK4", "1",
                             f"{w['ours_rk4']['seconds']:.3g} s (rk4, n {w['ours_rk4']['n']})",
                             f"{w['mujoco']['seconds']:.3g} s (RK4, n {w['mujoco']['n']})",
                             f"{w['rk4_vs_mujoco']:.2f}", "speedup"))
        for k, f in (r.get("floor") or {}).items():
            if k.startswith("threads_"):
                rows.append((name, "floor (abaInParallel)", k[-1], f"{f['us_per_state']:.3f} us/state",
                             f"{f['rk4_floor_traj_steps_per_s']:,.0f} max", f"{f['batch_fraction_of_floor']:.2f}",
                             "fraction of floor"))
        a = r["agreement"]
        if a.get("applicable", True):
            rows.append((name, "agreement (max |diff|)", "", f"{a['max_diff']:.2e}", f"tol {a['tolerance']:g}",
                         "ok" if a["ok"] else "FAIL", "rad, rad/s"))
    for name, entry in (res.get("scenarios") or {}).items():
        for role in ("passive", "controlled"):
            e = entry.get(role)
            if not e:
                continue
            if "skipped" in e:
                rows.append((name, f"{role}: {e['scenario']}", "1", "skipped", "", "", e["skipped"][:60]))
                continue
            path = "compiled" if e["path"].startswith("compiled") else "python"
            rows.append((name, f"{role}: {e['scenario']} ({e['steps']} x {e['dt']:g} s, {path})", "1",
                         f"{e['ours_steps_per_s']:,.0f}", f"{e['mujoco_steps_per_s']:,.0f}",
                         f"{e['ratio_vs_mujoco']:.3f}", "steps/s (MJCF export)"))
    head = ("mechanism", "section", "thr", "lagrangian-zoo", "MuJoCo", "ratio", "unit")
    widths = [max(len(str(x[i])) for x in rows + [head]) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()  # noqa: E731
    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(r) for r in rows])
