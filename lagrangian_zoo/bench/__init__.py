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
On real models against the project's MJCF export (``bench.scenarios``; MuJoCo lacks what MJCF
cannot say, so only costs are compared, never trajectories):
  largest         the mechanism with the most velocities (rail_vehicle): its passive scenario's Plant
                  (force elements included) in ``simulate`` and ``simulate_batch``, whatever path
                  they take (reported), vs rollout and an mj_step loop;
  scenarios       every mechanism's ``passive`` and main controlled scenario (``controlled_scenario``)
                  in ``simulate`` vs MuJoCo, steps/s and ``ratio_vs_mujoco``.

Files: ``pair`` (the URDF in both engines, state maps, sampled states), ``timings`` (single, batch,
floor), ``order`` (the integrator-order comparison), ``real_model`` (the largest section),
``scenarios`` (every mechanism's scenarios on its MJCF export; timers), ``tables`` (the table).
"""
from __future__ import annotations

from ..batch import simulate_batch  # noqa: F401  (re-exported: tests build their reference with it)
from ..errors import ZooError
from ..mechanism import list_mechanisms, load
from .order import TARGET_ERROR, WORK_PRECISION_WHAT, MujocoRuns, _work_precision, fewest_steps, grid_unit
from .pair import INPUT_SCALE, Pair, _mujoco, _open_loop_inputs, _random_states, _Rollout, comparable
from .real_model import bench_real_model
from .tables import format_table
from .timings import _batch, _single

__all__ = ["run_bench", "format_table", "bench_mechanism", "bench_real_model", "Pair", "comparable", "MujocoRuns",
           "grid_unit", "fewest_steps", "largest_mechanism", "scenario_mechanisms", "AGREEMENT_TOL", "TARGET_ERROR",
           "INPUT_SCALE", "FULL", "QUICK", "ZooError", "_open_loop_inputs", "_random_states", "_Rollout"]

# Same ODE, same RK4 step, two implementations: differences are round-off, amplified along the
# trajectory (MuJoCo diagonalises the URDF inertias, and sums in another order). 1e-8 [rad, rad/s]
# is ~1e4 x the measured difference on rotary_pendulum, and 1e6 x below what a modelling
# difference (a missing damping term, an inertia off by 1e-6 relative) produces.
AGREEMENT_TOL = 1e-8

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




def scenario_mechanisms() -> list[str]:
    """The mechanisms whose scenarios the ``scenarios`` section times: all registered ones."""
    return list_mechanisms()


def run_bench(quick: bool = False, log=print, clock_name: str = "wall") -> dict:
    """Every section (see the module docstring); ``log`` gets one progress line per item;
    ``clock_name``: "wall" or "cpu" (``bench.scenarios.use_clock``)."""
    from .scenarios import scenarios_section, use_clock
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

