"""The damping study the abstract promises: stability of the upright equilibrium against the joint
damping c_v (linearisation: dominant eigenvalue, open loop and under the five PID loops) and
against c_v and the Coulomb friction c_c by simulation (settling time of balance_recovery).
"""
from __future__ import annotations

import numpy as np

from ...errors import ZooError
from .control import pid_closed_loop
from .linearization import linearize_paper
from .model import PARAMETERS

STRUCTURAL_ZERO = 1e-7   # |lambda| below this: the free wheel angles (cyclic coordinates), not a mode


def dominant_eigenvalue(A) -> complex:
    """The eigenvalue of largest real part, the structural zeros (the wheels' angles do not enter
    the dynamics; the payload at rest under a constant force neither) left out."""
    ev = np.linalg.eigvals(A)
    ev = ev[np.abs(ev) > STRUCTURAL_ZERO]
    return complex(ev[np.argmax(ev.real)])


def damping_study_item(item: dict) -> dict:
    """One point of the study (module level, so ``sweep.run_many`` can send it to a process):
    item = {"cv": .., "cc": .., "simulate": bool}. Returns the open-loop and PID closed-loop
    dominant eigenvalues at upright (Q = 0.1 m) and, if simulated, the PID settling time of
    balance_recovery (|theta1|, |theta2| < 5 mrad to the end, from a 0.05 rad tilt) [s]."""
    from ...control.metrics import settle_time
    from ...mechanism import load
    from ...run import run_scenario
    mech = load("twip_extender", cv=item["cv"], cc=item.get("cc", 0.0))
    lin = linearize_paper(mech, Q=0.1)
    out = {"cv": item["cv"], "cc": item.get("cc", 0.0),
           "open_loop": dominant_eigenvalue(lin.A), "pid": dominant_eigenvalue(pid_closed_loop(lin))}
    if item.get("simulate"):
        # RK4 step within its stability bound for this friction (rate ~ c_v + c_c / v_eps over the
        # lightest constrained inertia, the wheels' yaw mode), at most 2.5 ms
        plant = mech.plant()
        q0, _ = mech.to_model([0, 0, 0, 0, 0.1])
        rate = dynamics_friction_rate(plant, q0)
        dt = min(2.5e-3, 2.0 / rate) if rate > 0 else 2.5e-3
        try:
            tr = run_scenario(mech, "balance_recovery", options={"t_final": item.get("t_final", 6.0), "dt": dt})
            err = np.maximum(np.abs(tr.p[:, 2]), np.abs(tr.p[:, 3]))
            out["settle"] = settle_time(tr.t, err, 5e-3)
            out["max_tilt"] = float(np.abs(tr.p[:, 2]).max())
            out["fell"] = bool(np.abs(tr.p[:, 2]).max() > 1.0)
        except ZooError as exc:   # a diverging run is a result of the study, not a failure
            out["settle"], out["max_tilt"], out["fell"], out["error"] = None, None, True, str(exc)
        out["dt"] = dt
    return out


def dynamics_friction_rate(plant, q) -> float:
    """The joint friction's fastest rate [1/s] for the plant's constrained motion (as simulate's
    RK4 check computes it)."""
    import scipy.linalg
    from ... import dynamics
    basis = scipy.linalg.null_space(plant.constraint_matrix(q)) if plant.constraints else None
    return dynamics.friction_stiffness(plant.model, plant.data, q, plant.v_eps, basis, D=plant.rest_damping())


def damping_study(cv_values=(0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0), cc_values=(0.0, 0.02, 0.05, 0.1, 0.2),
                  simulate: bool = True, workers: int = 1, executor=None) -> dict:
    """The sweep over c_v (linearisation, and simulation with the default c_c) and over c_c
    (simulation, default c_v; none without ``simulate``), with ``parameter_study.run_axes``.
    Returns {"cv": [rows], "cc": [rows]} (rows: ``damping_study_item``)."""
    from ...parameter_study import Axis, run_axes
    cv_default = next(p.default for p in PARAMETERS if p.name == "cv")
    cc_default = next(p.default for p in PARAMETERS if p.name == "cc")
    axes = [Axis("cv", tuple(cv_values), {"cc": cc_default, "simulate": simulate}),
            Axis("cc", tuple(cc_values) if simulate else (), {"cv": cv_default, "simulate": True})]
    return run_axes(damping_study_item, axes, workers=workers, executor=executor)


def _settle_text(r) -> str:
    if r.get("settle") is not None:
        return f"{r['settle']:.2f}"
    return "falls" if r.get("fell") else "not settled (limit cycle)"


def damping_table(study: dict) -> str:
    """Markdown tables of a ``damping_study`` result."""
    from ...parameter_study import markdown_table
    tables = [markdown_table(study["cv"], [
        ("c_v [N m s/rad]", lambda r: f"{r['cv']:g}"),
        ("open loop: dominant Re(lambda) [1/s]", lambda r: f"{r['open_loop'].real:.3f}"),
        ("PID: dominant Re(lambda) [1/s]", lambda r: f"{r['pid'].real:.3f}"),
        ("PID settling time [s]", lambda r: _settle_text(r) if "settle" in r else "-")])]
    if study.get("cc"):
        tables.append(markdown_table(study["cc"], [
            ("c_c [N m] (c_v default)", lambda r: f"{r['cc']:g}"),
            ("PID settling time [s]", _settle_text),
            ("max abs(theta1) [rad]", lambda r: "-" if r.get("max_tilt") is None else f"{r['max_tilt']:.3f}")]))
    return "\n\n".join(tables) + "\n"


def plot_damping_study(study: dict, path=None):
    """Two panels: dominant Re(lambda) against c_v (open loop and PID), and the PID settling time
    against c_v and c_c. Saved to ``path`` (PNG) if given; returns the figure."""
    from ...parameter_study import Panel, plot_panels

    def settle(rows):
        return [np.nan if r.get("settle") is None else r["settle"] for r in rows]

    cv = [r["cv"] for r in study["cv"]]
    stability = Panel("joint viscous damping c_v [N m s/rad]", "dominant Re(lambda) [1/s]",
                      "upright equilibrium (linearised, Q = 0.1 m)", zero_line=True,
                      curves=[(cv, [r["open_loop"].real for r in study["cv"]], "o-", "open loop"),
                              (cv, [r["pid"].real for r in study["cv"]], "s-", "five-loop PID")])
    settling = Panel("friction coefficient", "PID settling time to 5 mrad [s]",
                     "balance recovery from a 0.05 rad tilt")
    if any("settle" in r for r in study["cv"]):
        settling.curves.append((cv, settle(study["cv"]), "o-", "vs c_v (c_c = 0.02)"))
    if study.get("cc"):
        settling.curves.append(([r["cc"] for r in study["cc"]], settle(study["cc"]), "s-", "vs c_c [N m] (c_v = 0.1)"))
    return plot_panels([stability, settling], path)
