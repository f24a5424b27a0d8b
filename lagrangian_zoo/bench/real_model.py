"""The ``largest`` section: a mechanism's real model (the Plant of its passive scenario, force
elements and constraints included) in ``simulate`` and ``simulate_batch``, whatever path they take,
against MuJoCo on its MJCF export (one rollout, a Python mj_step loop, batched rollout). The
trajectories are not compared: the MJCF lacks what ``mujoco_omits`` lists."""
from __future__ import annotations

import numpy as np

from ..batch import simulate_batch
from ..mechanism import load
from .pair import _mujoco, _Rollout
from .scenarios import marginal_rate, mujoco_run_of, ours_rate, setup, steps_for, timed


def bench_real_model(name, cfg, threads=(1, 2), log=print) -> dict:
    """single and batch on mechanism ``name``'s real model (see the module docstring)."""
    su = setup(load(name), "passive")
    mj = su.mujoco
    out = {"mechanism": name, "model": "real model (the passive scenario's Plant) against its MJCF export",
           "nv": int(su.plant.nv), "dt": su.sc.dt, "mujoco_omits": mj.omits}
    total = max(1, int(round(su.sc.t_final / su.sc.dt)))
    out["single"] = _real_single(su, cfg, total, log, name)
    out["batch"] = _real_batch(su, cfg, total, threads, log, name)
    lacks = "; ".join(s.split(":")[0] for s in mj.omits)
    out["agreement"] = {"applicable": False, "ok": True, "why": f"different models: the MJCF export lacks {lacks}"}
    return out


def _real_single(su, cfg, total, log, name) -> dict:
    """One trajectory: ``simulate`` against one MuJoCo rollout and an mj_step loop, marginal rates."""
    mujoco, _ = _mujoco()
    budget, mj, dt = cfg["real_budget"], su.mujoco, su.sc.dt
    path, n, r_ours, _ = ours_rate(su, None, total, budget)
    m, d = mj.m, mj.d

    def mj_loop(k):
        mujoco.mj_setState(m, d, mj.init, mj.spec)
        qs = np.empty((k + 1, m.nq))
        qs[0] = d.qpos
        for i in range(k):
            mujoco.mj_step(m, d)
            qs[i + 1] = d.qpos
        return qs
    r_ro, _, _ = marginal_rate(mujoco_run_of(mj), n, budget / 4)
    r_loop, _, _ = marginal_rate(mj_loop, n, budget / 4)
    log(f"{name} real model single ({path}, {n} steps of {dt:g} s): {r_ours:,.0f} steps/s vs MuJoCo rollout "
        f"{r_ro:,.0f}, mj_step loop {r_loop:,.0f}")
    return {"steps": n, "engine": path, "ours_steps_per_s": r_ours,
            "mujoco_rollout_steps_per_s": r_ro, "ratio_vs_mujoco_rollout": r_ours / r_ro,
            "mujoco_mj_step_loop_steps_per_s": r_loop, "ratio_vs_mj_step_loop": r_ours / r_loop,
            "ratio_vs_mujoco": r_ours / r_ro, "rates": "marginal (bench.scenarios.marginal_rate)"}


def _real_batch(su, cfg, total, threads, log, name) -> dict:
    """B copies of the passive start, rates perturbed by up to 1e-3 rad/s or m/s (regular motion):
    ``simulate_batch`` against mujoco.rollout at equal thread counts."""
    mujoco, _ = _mujoco()
    plant, q0, v0, mj, dt, budget = su.plant, su.q0, su.v0, su.mujoco, su.sc.dt, cfg["real_budget"]
    m, d, B = mj.m, mj.d, cfg["real_B"]
    V = v0 + np.random.default_rng(4).uniform(-1e-3, 1e-3, (B, plant.nv))
    Q = np.tile(q0, (B, 1))
    init = np.empty((B, mj.init.size))
    for i in range(B):                # the set-up start (a planar root's settled slide kept), rates of row i
        mujoco.mj_setState(m, d, mj.init, mj.spec)
        d.qvel[:] = mj.map.to_mujoco(q0, V[i])[1]
        mujoco.mj_getState(m, d, init[i], mj.spec)
    out = {"trajectories": B}
    for th_n in threads:
        def run_ours(k):
            return simulate_batch(plant, Q, V, k * dt, dt=dt, threads=th_n, energy=False, record_every=None)
        res = run_ours(2)
        out["engine"] = res.info["paths"]
        nb = out["steps"] = out.get("steps") or steps_for(run_ours, total, budget)
        t_b, _ = timed(lambda: run_ours(nb), budget, threads=th_n)
        datas = [mujoco.MjData(m) for _ in range(th_n)]
        with _Rollout(th_n if th_n > 1 else 0) as ro:
            def run_mj():
                return ro.rollout(m, datas, init, nstep=nb)
            run_mj()
            t_m, _ = timed(run_mj, budget / 4, threads=th_n)
        out[f"threads_{th_n}"] = {"ours_traj_steps_per_s": B * nb / t_b,
                                  "mujoco_traj_steps_per_s": B * nb / t_m, "ratio_vs_mujoco": t_m / t_b}
        log(f"{name} real model batch {B} x {nb}, {th_n} thread(s): {B * nb / t_b:,.0f} vs mujoco.rollout "
            f"{B * nb / t_m:,.0f} trajectory-steps/s")
    return out
