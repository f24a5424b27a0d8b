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

Sections (each timing the median of ``repeats`` runs, measured in the same process):
  single          one trajectory, RK4 at 1 ms for 10 s: ``simulate`` vs a Python loop of mj_step;
  batch           1000 trajectories x 2000 steps: ``simulate_batch`` vs ``mujoco.rollout`` at equal
                  thread counts (1 and 2), trajectory-steps per second;
  work_precision  wall time to reach a final-state error <= 1e-8 (max over trajectories and
                  coordinates of |angle| and |rate| errors) against a tightly integrated
                  reference (batched DOP853 at rtol 1e-13): this project's faster of batched RK4
                  and batched DOP853 at the loosest setting that reaches it, vs MuJoCo's RK4 at the
                  largest step that reaches it;
  agreement       the two engines' batch trajectories (all samples) agree within AGREEMENT_TOL;
                  otherwise the timings are void and ``bench`` fails;
  floor           the cost of one abaInParallel state per thread count, and the batch engine's
                  fraction of the RK4 floor (4 such calls per step).
"""
from __future__ import annotations

import statistics
import time

import numpy as np

from . import kernel
from .batch import simulate_batch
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

FULL = dict(single_t=10.0, batch_B=1000, batch_steps=2000, wp_B=100, wp_T=2.0, repeats=3)
QUICK = dict(single_t=0.2, batch_B=16, batch_steps=100, wp_B=4, wp_T=0.2, repeats=1)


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


def _median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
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
    mujoco, _ = _mujoco()
    pair = Pair(mech)
    plant, m = pair.plant, pair.m
    dt = 1e-3
    inputs = _open_loop_inputs(mech)
    reps = cfg["repeats"]
    out = {"mechanism": mech.name, "nv": int(plant.nv), "dt": dt}

    # ---- single ------------------------------------------------------------------------------
    T = cfg["single_t"]
    n = int(round(T / dt))
    q0, v0 = _random_states(pair, 1, seed=1)
    q0, v0 = q0[0], v0[0]
    t_grid = np.arange(n) * dt
    qfrc = pair.qfrc(_schedule(inputs, t_grid))
    ours = _median_time(lambda: simulate(plant, q0, v0, T, inputs=inputs, dt=dt), reps)
    m.opt.timestep = dt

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

    theirs = _median_time(mj_loop, reps)
    engine = "compiled kernel" if kernel.for_plant(plant) is not None else "python"
    with kernel.using("off"):       # the Python path, for reference (what a machine without a compiler gets)
        python_single = _median_time(lambda: simulate(plant, q0, v0, T, inputs=inputs, dt=dt), reps)
    r_single = simulate(plant, q0, v0, T, inputs=inputs, dt=dt)
    qs, vs = mj_loop()
    th, om = pair.angles(r_single["q"], r_single["v"])
    th_mj = np.stack([qs[:, qa] for _, _, _, qa, _ in pair.slots], axis=-1)
    om_mj = np.stack([vs[:, da] for _, _, _, _, da in pair.slots], axis=-1)
    single_diff = max(_angle_diff(th, th_mj), float(np.abs(om - om_mj).max()))
    out["single"] = {"steps": n, "engine": engine, "ours_steps_per_s": n / ours, "mujoco_steps_per_s": n / theirs,
                     "ratio_vs_mujoco": theirs / ours, "python_path_steps_per_s": n / python_single,
                     "python_path_ratio_vs_mujoco": theirs / python_single}
    log(f"  single ({engine}): {n / ours:,.0f} vs MuJoCo {n / theirs:,.0f} steps/s "
        f"(Python path {n / python_single:,.0f})")

    # ---- batch -------------------------------------------------------------------------------
    B, nstep = cfg["batch_B"], cfg["batch_steps"]
    Tb = nstep * dt
    Q, V = _random_states(pair, B, seed=2)
    init = pair.initial_states(Q, V)
    control = np.ascontiguousarray(np.broadcast_to(pair.qfrc(_schedule(inputs, np.arange(nstep) * dt)),
                                                   (B, nstep, m.nv)))
    cspec = mujoco.mjtState.mjSTATE_QFRC_APPLIED
    out["batch"] = {"trajectories": B, "steps": nstep}
    agreement = {"tolerance": AGREEMENT_TOL, "single_max_diff": single_diff}
    fractions = {}
    floor = {}
    for th_n in threads:
        datas = [mujoco.MjData(m) for _ in range(th_n)]
        with _Rollout(th_n if th_n > 1 else 0) as ro:
            def run_mj():
                return ro.rollout(m, datas, init, control, control_spec=cspec, nstep=nstep)
            run_mj()   # warm-up (thread pool start)
            t_mj = _median_time(run_mj, reps)
            states = run_mj()[0]

        def run_ours():
            return simulate_batch(plant, Q, V, Tb, inputs=inputs, dt=dt, threads=th_n, energy=False)
        t_ours = _median_time(run_ours, reps)
        res = run_ours()
        out["batch"]["engine"] = "compiled kernel" if res.info["paths"].startswith("compiled") else "python"
        ours_rate, mj_rate = B * nstep / t_ours, B * nstep / t_mj
        out["batch"][f"threads_{th_n}"] = {"ours_traj_steps_per_s": ours_rate, "mujoco_traj_steps_per_s": mj_rate,
                                           "ratio_vs_mujoco": t_mj / t_ours}
        log(f"  batch, {th_n} thread(s): {ours_rate:,.0f} vs mujoco.rollout {mj_rate:,.0f} trajectory-steps/s")
        th_o, om_o = pair.angles(res.q[1:], res.v[1:])           # rollout's states are after each step
        th_m, om_m = pair.mj_angles(np.swapaxes(states, 0, 1))
        agreement[f"batch_threads_{th_n}_max_diff"] = max(_angle_diff(th_o, th_m), float(np.abs(om_o - om_m).max()))
        # floor: one abaInParallel state
        cost = _aba_cost(plant, Q, V, th_n, reps)
        floor[f"threads_{th_n}"] = {"us_per_state": cost * 1e6, "rk4_floor_traj_steps_per_s": 1 / (4 * cost),
                                    "batch_fraction_of_floor": ours_rate * 4 * cost}
        fractions[th_n] = ours_rate * 4 * cost
    floor["batch_fraction_of_floor"] = fractions[threads[0]]
    out["floor"] = floor

    agreement["max_diff"] = max(v for k, v in agreement.items() if k.endswith("max_diff"))
    agreement["ok"] = bool(agreement["max_diff"] <= AGREEMENT_TOL)
    out["agreement"] = agreement
    # ---- work precision (only when the engines agree: else there is no common reference) -----
    if agreement["ok"]:
        out["work_precision"] = _work_precision(pair, inputs, cfg, log)
    else:
        out["work_precision"] = {"target_error": TARGET_ERROR, "speedup_vs_mujoco": None,
                                 "skipped": "the engines disagree"}
        log(f"  agreement FAILED: max |diff| {agreement['max_diff']:.3g} > {AGREEMENT_TOL:g}")
    return out


def _angle_diff(a, b):
    return float(np.abs((a - b + np.pi) % (2 * np.pi) - np.pi).max())


def _aba_cost(plant, Q, V, threads, reps):
    import pinocchio as pin
    pool = pin.ModelPool(plant.model, threads)
    tau = np.zeros_like(V)
    A = np.empty_like(V)
    calls = 20

    def run():
        for _ in range(calls):
            pin.abaInParallel(threads, pool, Q.T, V.T, tau.T, A.T)
    return _median_time(run, reps) / (calls * len(Q))


def _final_error(pair, th, om, th_ref, om_ref):
    return max(_angle_diff(th, th_ref), float(np.abs(om - om_ref).max()))


def _work_precision(pair, inputs, cfg, log):
    """Loosest setting of each engine with final-state error <= TARGET_ERROR, and its wall time."""
    mujoco, _ = _mujoco()
    plant, m = pair.plant, pair.m
    B, T, reps = cfg["wp_B"], cfg["wp_T"], cfg["repeats"]
    Q, V = _random_states(pair, B, seed=3)
    ref = simulate_batch(plant, Q, V, T, inputs=inputs, dt=T / 10, integrator="adaptive", rtol=1e-13, atol=1e-15,
                         record_every=None, energy=False)
    th_ref, om_ref = pair.angles(ref.q_final, ref.v_final)
    tried = {"ours": [], "mujoco": []}

    def ours_error(**kw):
        r = simulate_batch(plant, Q, V, T, inputs=inputs, record_every=None, energy=False, **kw)
        return _final_error(pair, *pair.angles(r.q_final, r.v_final), th_ref, om_ref)

    best = None
    # batched DOP853: loosen rtol until the error exceeds the target
    for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):
        kw = dict(integrator="adaptive", rtol=rtol, atol=rtol * 1e-2, dt=T)
        err = ours_error(**kw)
        tried["ours"].append({"integrator": "adaptive", "rtol": rtol, "error": err})
        if err <= TARGET_ERROR:
            t = _median_time(lambda: ours_error(**kw), reps)
            best = {"integrator": "adaptive (DOP853, batched error norm)", "rtol": rtol, "error": err, "seconds": t}
            break
    # batched RK4: the largest step that reaches the target
    def rk4_error(n):
        err = ours_error(integrator="rk4", dt=T / n, check_stiffness=False)
        tried["ours"].append({"integrator": "rk4", "dt": T / n, "error": err})
        return err
    n, err = _largest_step(rk4_error, T)
    if n is not None:
        kw = dict(integrator="rk4", dt=T / n, check_stiffness=False)
        t = _median_time(lambda: ours_error(**kw), reps)
        if best is None or t < best["seconds"]:
            best = {"integrator": "rk4", "dt": T / n, "error": err, "seconds": t}
    init = pair.initial_states(Q, V)
    datas = [mujoco.MjData(m)]
    mj = None
    with _Rollout(0) as ro:
        def mj_run(n):
            m.opt.timestep = T / n
            control = np.ascontiguousarray(np.broadcast_to(pair.qfrc(_schedule(inputs, np.arange(n) * (T / n))),
                                                           (B, n, m.nv)))
            return lambda: ro.rollout(m, datas, init, control, control_spec=mujoco.mjtState.mjSTATE_QFRC_APPLIED,
                                      nstep=n)

        def mj_error(n):
            th, om = pair.mj_angles(mj_run(n)()[0][:, -1])
            err = _final_error(pair, th, om, th_ref, om_ref)
            tried["mujoco"].append({"dt": T / n, "error": err})
            return err
        n, err = _largest_step(mj_error, T)
        if n is not None:
            mj = {"integrator": "MuJoCo RK4", "dt": T / n, "error": err, "seconds": _median_time(mj_run(n), reps)}
    m.opt.timestep = 1e-3
    if best is None or mj is None:
        return {"target_error": TARGET_ERROR, "ours": best, "mujoco": mj, "speedup_vs_mujoco": None, "tried": tried}
    log(f"  work-precision: ours {best['integrator']} {best['seconds']:.3g} s, MuJoCo RK4 dt {mj['dt']:.3g} s "
        f"{mj['seconds']:.3g} s")
    return {"target_error": TARGET_ERROR, "trajectories": B, "t_final": T, "ours": best, "mujoco": mj,
            "speedup_vs_mujoco": mj["seconds"] / best["seconds"], "tried": tried}


def _largest_step(error_of, T, n_max=200_000):
    """(n, error) with the fewest steps n over [0, T] found such that error_of(n) <= TARGET_ERROR.

    Two runs (1 ms and 0.5 ms) give the observed order p and constant of error ~ C dt^p; the
    predicted n is then verified, and increased by 10 % until the target is met (or halved while
    it still is, when 1 ms is already good enough)."""
    n0 = max(1, int(round(T / 1e-3)))
    e0 = error_of(n0)
    if e0 <= TARGET_ERROR:
        n, e = n0, e0
        while n > 1:
            m = max(1, n // 2)
            em = error_of(m)
            if em > TARGET_ERROR:
                break
            n, e = m, em
        return n, e
    e1 = error_of(2 * n0)
    p = float(np.clip(np.log2(e0 / e1) if e1 > 0 else 4.0, 1.0, 10.0))
    n = max(n0 + 1, int(np.ceil(n0 * (e0 / TARGET_ERROR) ** (1 / p) * 1.02)))
    while n <= n_max:
        if e1 <= TARGET_ERROR and n >= 2 * n0:
            return 2 * n0, e1                  # the 0.5 ms run already met it
        e = error_of(n)
        if e <= TARGET_ERROR:
            return n, e
        n = int(np.ceil(n * 1.1))
    return None, None


def largest_mechanism() -> str | None:
    """The comparable mechanism with the most velocities (ties: by name), other than rotary_pendulum."""
    best = None
    for name in list_mechanisms():
        if name == "rotary_pendulum":
            continue
        try:
            mech = load(name)
        except ZooError:
            continue
        if comparable(mech) and (best is None or mech.model.nv > best[0]):
            best = (mech.model.nv, name)
    return best[1] if best else None


def run_bench(quick: bool = False, log=print) -> dict:
    cfg = QUICK if quick else FULL
    names = ["rotary_pendulum"]
    other = largest_mechanism()
    if other:
        names.append(other)
    results = {}
    for name in names:
        log(f"{name}:")
        results[name] = bench_mechanism(load(name), cfg, log=log)
    out = dict(results["rotary_pendulum"])
    out["largest"] = results.get(other) if other else None
    out["config"] = {"quick": quick, **cfg, "agreement_tolerance": AGREEMENT_TOL, "target_error": TARGET_ERROR}
    out["agreement"]["all_ok"] = all(r["agreement"]["ok"] for r in results.values())
    return out


def format_table(res: dict) -> str:
    rows = []
    for r in [res] + ([res["largest"]] if res.get("largest") else []):
        name = r["mechanism"]
        s = r["single"]
        rows.append((name, "single (1 traj, RK4 1 ms)", "1", f"{s['ours_steps_per_s']:,.0f}",
                     f"{s['mujoco_steps_per_s']:,.0f}", f"{s['ratio_vs_mujoco']:.2f}", "steps/s"))
        for k in ("threads_1", "threads_2"):
            b = r["batch"].get(k)
            if b:
                rows.append((name, f"batch ({r['batch']['trajectories']} x {r['batch']['steps']})", k[-1],
                             f"{b['ours_traj_steps_per_s']:,.0f}", f"{b['mujoco_traj_steps_per_s']:,.0f}",
                             f"{b['ratio_vs_mujoco']:.2f}", "traj-steps/s"))
        w = r["work_precision"]
        if w.get("speedup_vs_mujoco"):
            setting = (f"rtol {w['ours']['rtol']:g}" if "rtol" in w["ours"] else f"dt {w['ours']['dt']:.3g}")
            rows.append((name, f"work-precision (err <= {w['target_error']:g})", "1",
                         f"{w['ours']['seconds']:.3g} s ({w['ours']['integrator'].split(' ')[0]}, {setting})",
                         f"{w['mujoco']['seconds']:.3g} s (dt {w['mujoco']['dt']:.3g})",
                         f"{w['speedup_vs_mujoco']:.2f}", "speedup"))
        for k, f in r["floor"].items():
            if k.startswith("threads_"):
                rows.append((name, "floor (abaInParallel)", k[-1], f"{f['us_per_state']:.3f} us/state",
                             f"{f['rk4_floor_traj_steps_per_s']:,.0f} max", f"{f['batch_fraction_of_floor']:.2f}",
                             "fraction of floor"))
        a = r["agreement"]
        rows.append((name, "agreement (max |diff|)", "", f"{a['max_diff']:.2e}", f"tol {a['tolerance']:g}",
                     "ok" if a["ok"] else "FAIL", "rad, rad/s"))
    head = ("mechanism", "section", "thr", "lagrangian-zoo", "MuJoCo", "ratio", "unit")
    widths = [max(len(str(x[i])) for x in rows + [head]) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths))  # noqa: E731
    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(r) for r in rows])
