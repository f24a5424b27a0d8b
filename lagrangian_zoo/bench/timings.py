"""The URDF pair's timings: one trajectory (``simulate`` vs one mujoco.rollout and an mj_step loop),
a batch (``simulate_batch`` vs mujoco.rollout at equal thread counts) with the agreement of their
trajectories, and the abaInParallel floor."""
from __future__ import annotations

import numpy as np

from .. import kernel
from ..batch import simulate_batch
from ..simulate import simulate
from .pair import _angle_diff, _median_time, _mujoco, _random_states, _Rollout, _schedule
from .scenarios import timed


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
