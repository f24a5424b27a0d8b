"""The benchmark's table (``format_table``): one row per timed figure, the URDF pair's and the
largest real model's sections, then every mechanism's scenarios."""
from __future__ import annotations

HEAD = ("mechanism", "section", "thr", "lagrangian-zoo", "MuJoCo", "ratio", "unit")


def format_table(res: dict) -> str:
    """The result of ``run_bench`` as aligned text columns (HEAD)."""
    rows = []
    for r in [res] + ([res["largest"]] if res.get("largest") else []):
        rows += _model_rows(r, r is res)
    for name, entry in (res.get("scenarios") or {}).items():
        rows += _scenario_rows(name, entry)
    widths = [max(len(str(x[i])) for x in rows + [HEAD]) for i in range(len(HEAD))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()  # noqa: E731
    return "\n".join([line(HEAD), line(["-" * w for w in widths])] + [line(r) for r in rows])


def _model_rows(r: dict, urdf_pair: bool) -> list[tuple]:
    """Rows of one model's sections: single, batch, integrator order, floor, agreement."""
    name, s = r["mechanism"], r["single"]
    label = "single (1 traj, RK4 1 ms)" if urdf_pair else f"single, real model (RK4 {r['dt']:g} s)"
    rows = [(name, label + " vs rollout", "1", f"{s['ours_steps_per_s']:,.0f}",
             f"{s['mujoco_rollout_steps_per_s']:,.0f}", f"{s['ratio_vs_mujoco_rollout']:.2f}", "steps/s"),
            (name, label + " vs mj_step loop", "1", f"{s['ours_steps_per_s']:,.0f}",
             f"{s['mujoco_mj_step_loop_steps_per_s']:,.0f}", f"{s['ratio_vs_mj_step_loop']:.2f}", "steps/s")]
    for k in ("threads_1", "threads_2"):
        b = r["batch"].get(k)
        if b:
            rows.append((name, f"batch ({r['batch']['trajectories']} x {r['batch']['steps']})", k[-1],
                         f"{b['ours_traj_steps_per_s']:,.0f}", f"{b['mujoco_traj_steps_per_s']:,.0f}",
                         f"{b['ratio_vs_mujoco']:.2f}", "traj-steps/s"))
    rows += _order_rows(name, r.get("work_precision") or {})
    for k, f in (r.get("floor") or {}).items():
        if k.startswith("threads_"):
            rows.append((name, "floor (abaInParallel)", k[-1], f"{f['us_per_state']:.3f} us/state",
                         f"{f['rk4_floor_traj_steps_per_s']:,.0f} max", f"{f['batch_fraction_of_floor']:.2f}",
                         "fraction of floor"))
    a = r["agreement"]
    if a.get("applicable", True):
        rows.append((name, "agreement (max |diff|)", "", f"{a['max_diff']:.2e}", f"tol {a['tolerance']:g}",
                     "ok" if a["ok"] else "FAIL", "rad, rad/s"))
    return rows


def _order_rows(name: str, w: dict) -> list[tuple]:
    """The integrator-order rows: the best of ours against MuJoCo's RK4, and RK4 against RK4."""
    if not w.get("speedup_vs_mujoco"):
        return []
    mujoco = f"{w['mujoco']['seconds']:.3g} s (RK4, n {w['mujoco']['n']})"
    setting = (f"rtol {w['ours']['rtol']:g}" if "rtol" in w["ours"] else f"n {w['ours']['n']}")
    rows = [(name, f"integrator order (err <= {w['target_error']:g})", "1",
             f"{w['ours']['seconds']:.3g} s ({w['ours']['integrator'].split(' ')[0]}, {setting})",
             mujoco, f"{w['speedup_vs_mujoco']:.2f}", "speedup")]
    if w.get("rk4_vs_mujoco"):
        rows.append((name, "  same order: RK4 vs RK4", "1",
                     f"{w['ours_rk4']['seconds']:.3g} s (rk4, n {w['ours_rk4']['n']})",
                     mujoco, f"{w['rk4_vs_mujoco']:.2f}", "speedup"))
    return rows


def _scenario_rows(name: str, entry: dict) -> list[tuple]:
    """A mechanism's passive and controlled scenario rows (a skipped one says why)."""
    rows = []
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
    return rows
