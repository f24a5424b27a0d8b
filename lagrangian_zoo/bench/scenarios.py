"""Benchmark sections on the real models: each mechanism's scenarios against MuJoCo on its MJCF export.

``lagrangian_zoo.bench`` compares the bare URDF in both engines (the same equations, so the trajectories must
agree). Here this project runs its real model (the Plant of a scenario: force elements, velocity
constraints, contact, prescribed motion, controllers) through ``simulate``, whatever path it takes
(compiled kernel or Python; the path is reported), and MuJoCo steps the project's own MJCF export
of the same mechanism (``lagrangian_zoo.mjcf.export_mjcf``) with RK4 at the scenario's step
through ``mujoco.rollout``. MuJoCo's model lacks what MJCF cannot say (listed per scenario under
``mujoco_omits``: rolling constraints, creep laws, pushes, prescribed motion, ...), so the
trajectories are not compared: what is compared is the cost of simulating the scenario.

Controllers: the MuJoCo peer evaluates the same controller object at the same rate from Python
(state mapped back to Pinocchio's (q, v) by ``mjcf.compare.StateMap``, output held as ``ctrl`` over the
control period) and steps the period in C with ``mj_step(m, d, nstep)``: what a MuJoCo user with a
Python controller does, and cheaper than a ``rollout`` call per period (that call's Python-side
argument handling costs more than the 1-20 MuJoCo steps of one control period). Continuous-time
laws are evaluated at every step. Open-loop schedules and passive runs are one ``rollout`` call.

Timing: set-up (building the scenario, the plant, the MJCF, a warm-up run that pays for first-use
costs) is kept out of the timed runs. The horizon is the scenario's first ``n`` steps, with ``n``
chosen so that this project's run lasts about ``budget`` seconds (at most the scenario's whole
horizon); both engines run the same ``n`` steps from the same initial state. The steps/s are
marginal rates, from runs of n and n/4 steps (``marginal_rate``: per-call costs apart, so --quick's
short runs measure what the full run measures); each timing is the median of as many repeats as
fit in the budget (at least one, at most ``MAX_REPEATS``).
"""
from __future__ import annotations

import statistics
import time

import numpy as np

from .. import kernel
from ..errors import ZooError
from ..inputs import Continuous, ZeroOrderHold
from ..run import scenario_setup
from ..simulate import as_inputs, simulate

MAX_REPEATS = 5
MIN_SAMPLE = 0.02          # [s] shortest timed sample (two scheduler time slices)
WARMUP_STEPS = 10          # the first call pays for first-use costs (kernel build, caches)


CLOCKS = {"wall": time.perf_counter, "cpu": time.thread_time}
_clock = {"name": "wall"}


def use_clock(name: str) -> None:
    """Time single-threaded runs by "wall" clock (the default) or by this thread's "cpu" time (on
    a loaded shared machine, what the run would take on a quiet one; multi-threaded runs always
    use the wall clock)."""
    if name not in CLOCKS:
        raise ZooError(f"clock {name!r} is not known; allowed: {', '.join(CLOCKS)}")
    _clock["name"] = name


def clock_name() -> str:
    """The single-threaded runs' clock as a label: "wall" or "cpu (this thread)"."""
    return "cpu (this thread)" if _clock["name"] == "cpu" else "wall"


def clock(threads: int = 1):
    """The timer for a run on ``threads`` threads (see ``use_clock``)."""
    return CLOCKS[_clock["name"]] if threads == 1 else time.perf_counter


def timed(fn, budget: float, max_repeats: int = MAX_REPEATS, min_sample: float = MIN_SAMPLE,
          threads: int = 1) -> tuple[float, int]:
    """(median seconds of one call, samples): each sample times enough back-to-back calls to last
    ``min_sample`` s (a call much shorter than a scheduler time slice is not measurable on a shared
    machine); samples are taken while they total less than ``budget`` s, at least one, at most
    ``max_repeats``. ``threads``: how many threads the call runs on (see ``clock``)."""
    now = clock(threads)
    start = now()
    fn()
    first = now() - start
    inner = max(1, int(np.ceil(min_sample / max(first, 1e-9)))) if first < min_sample else 1
    times = [] if inner > 1 else [first]
    while not times or (sum(times) * inner < budget and len(times) < max_repeats):
        start = now()
        for _ in range(inner):
            fn()
        times.append((now() - start) / inner)
    return statistics.median(times), len(times)


def is_controller(inputs) -> bool:
    """True for a feedback law (zero-order-hold controller or continuous-time law), False for a schedule."""
    return isinstance(inputs, (ZeroOrderHold, Continuous))


def controlled_scenario(mech) -> tuple[str, object]:
    """(name, built scenario) of the mechanism's main controlled scenario: its default scenario if a
    controller drives it, else the first declared scenario that a controller drives; a mechanism
    with no controller at all (its inputs are schedules or nothing) gets its default scenario."""
    spec = mech.spec
    default = spec.scenario(spec.default_scenario, mech)
    if is_controller(default.inputs):
        return spec.default_scenario, default
    for name in spec.scenarios:
        if name in (spec.default_scenario, "passive"):
            continue
        sc = spec.scenario(name, mech)
        if is_controller(sc.inputs):
            return name, sc
    return spec.default_scenario, default


def path_of(result: dict, plant, inputs) -> str:
    """Which path ``simulate`` took: what the result says if it says it, else the kernel's verdict
    on this plant and inputs (``kernel.for_plant``; ``kernel.eligible`` gives the reason)."""
    for key in ("path", "engine"):
        if isinstance(result.get(key), str):
            return result[key]
    info = result.get("info")
    if isinstance(info, dict) and isinstance(info.get("path"), str):
        return info["path"]
    if kernel.for_plant(plant, as_inputs(inputs, plant.nu).hold) is not None:
        return "compiled kernel"
    reason = kernel.eligible(plant)
    return f"python ({reason})" if reason else "python (kernel off or unavailable)"


class MujocoScenario:
    """A scenario of a mechanism in MuJoCo on its MJCF export, RK4 at the scenario's step.

    Set up as ``mjcf.compare.run_mujoco`` sets it up (the scenario's variant and parameters, friction off
    when the scenario switches it off, a planar root's vertical slide settled on the floor), but
    what MJCF cannot carry (the scenario's force elements, prescribed motion) is left out and listed
    in ``omits`` instead of refused: only the cost is compared."""

    def __init__(self, mech, sc, q0, v0):
        """mech: the mechanism as the scenario runs it (``run.scenario_setup``'s), q0, v0 its start."""
        from ..backends import require
        from ..mjcf import compile_mjcf, export_mjcf
        from ..mjcf.compare import StateMap, settle_vertical_slide
        mujoco = self.mujoco = require("mujoco")
        from mujoco import rollout
        self._rollout_mod = rollout
        exp = export_mjcf(mech, timestep=sc.dt)   # the step given: no default scenario built
        m, _ = compile_mjcf(exp.xml, mech.name)
        m.opt.timestep = sc.dt
        m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        if not sc.friction:
            m.dof_damping[:] = 0.0
            m.dof_frictionloss[:] = 0.0
        self.m, self.d, self.sc = m, mujoco.MjData(m), sc
        self.map = StateMap(mech, m, exp)
        self.d.qpos[:], self.d.qvel[:] = self.map.to_mujoco(q0, v0)
        settle_vertical_slide(m, self.d)
        mujoco.mj_forward(m, self.d)
        self.spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.init = np.empty(mujoco.mj_stateSize(m, self.spec))
        mujoco.mj_getState(m, self.d, self.init, self.spec)
        self.omits = list(exp.omitted)
        if sc.elements:
            self.omits.append(f"the scenario's {len(sc.elements)} force element(s) (pushes)")
        if sc.prescribed is not None:
            self.omits.append("the scenario's prescribed motion")
        self.inputs = as_inputs(sc.inputs, len(mech.spec.actuated))

    def controller_steps(self) -> int | None:
        """MuJoCo steps per controller evaluation (None: open loop, no controller)."""
        if isinstance(self.inputs, ZeroOrderHold):
            return max(1, int(round(self.inputs.period / self.sc.dt)))
        if not self.inputs.hold:
            return 1
        return None

    def runner(self, n: int):
        """A function running the scenario's first n steps in MuJoCo from its initial state."""
        m = self.m
        init, dt, inputs, datas = self.init[None], self.sc.dt, self.inputs, [self.d]
        every = self.controller_steps()
        if every is None:               # a schedule (or no input): the whole control sequence up front
            ro = self._rollout_mod.Rollout(nthread=0) if hasattr(self._rollout_mod, "Rollout") else self._rollout_mod
            u = np.array([np.asarray(inputs(k * dt, None, None), dtype=float) for k in range(n)]).reshape(n, -1)
            control = np.ascontiguousarray(u[None, :, :m.nu]) if m.nu else None

            def run():
                return ro.rollout(m, datas, init, control, nstep=n)[0]
            return run

        mujoco, d, smap = self.mujoco, self.d, self.map

        def run():
            if hasattr(inputs, "reset"):
                inputs.reset()
            mujoco.mj_setState(m, d, self.init, self.spec)
            k = 0
            while k < n:
                steps = min(every, n - k)
                if m.nu:
                    d.ctrl[:] = inputs(k * dt, *smap.from_mujoco(d.qpos, d.qvel))
                mujoco.mj_step(m, d, nstep=steps)
                k += steps
        return run


class Setup:
    """A scenario built once for both engines: the mechanism as it runs, the plant, the start, and
    the MuJoCo side (``MujocoScenario``, built on first use)."""

    def __init__(self, mech, sc):
        self.sc = sc
        self.mech, self.plant, self.q0, self.v0 = scenario_setup(mech, sc)
        self._mj = None

    @property
    def mujoco(self) -> MujocoScenario:
        if self._mj is None:
            self._mj = MujocoScenario(self.mech, self.sc, self.q0, self.v0)
        return self._mj


_SETUPS: dict = {}


def setup(mech, name: str, sc=None) -> Setup:
    """The Setup of scenario ``name`` of ``mech`` (default parameters), built once per process."""
    key = (mech.name, mech.variant, name)
    if key not in _SETUPS:
        _SETUPS[key] = Setup(mech, sc if sc is not None else mech.spec.scenario(name, mech))
    return _SETUPS[key]


def steps_for(run, total: int, budget: float, start: int = WARMUP_STEPS) -> int:
    """Steps n (at most ``total``) for which run(n) takes about budget / 2 s: probe runs of 4x
    more steps each until one takes budget / 8 s (so that neither a fast path's per-call cost nor a
    lost time slice sets the rate), then the rate that one measures."""
    k = min(start, total)
    while True:
        now = clock()
        t0 = now()
        run(k)
        elapsed = now() - t0
        if elapsed >= budget / 8 or k >= total:
            break
        k = min(total, 4 * k)
    return int(min(total, max(k, k / max(elapsed, 1e-9) * budget / 2)))


def marginal_rate(run_of, n: int, budget: float) -> tuple[float, float, float]:
    """(steps/s, seconds per call besides the steps, seconds of the n-step run) of ``run_of(k)``
    (a run of k steps): from runs of n and n/4 steps, so that a per-call cost (set-up inside the
    call, the end-of-run energy check) does not depend on how many steps are timed, and a short
    --quick run measures the same rate as a long one."""
    n1 = max(1, n // 4)
    t_n, _ = timed(lambda: run_of(n), budget * 0.75)
    t_1, _ = timed(lambda: run_of(n1), budget * 0.25)
    if n == n1 or t_n <= t_1:
        return n / t_n, 0.0, t_n                     # too few steps (or too noisy) to separate them
    rate = (n - n1) / (t_n - t_1)
    return rate, max(0.0, t_1 - n1 / rate), t_n


def ours_rate(su, inputs, total: int, budget: float) -> tuple[str, int, float, float]:
    """(path, n, steps/s, seconds per call besides the steps) of ``simulate`` on the set-up's plant
    from its start with ``inputs``: a warm-up run (first-use costs, untimed; it tells the path),
    n steps for ~``budget`` s (``steps_for``), the marginal rate (``marginal_rate``)."""
    plant, q0, v0, dt = su.plant, su.q0, su.v0, su.sc.dt

    def ours(n):
        return simulate(plant, q0, v0, n * dt, inputs=inputs, dt=dt)
    path = path_of(ours(min(WARMUP_STEPS, total)), plant, inputs)
    n = steps_for(ours, total, budget)
    rate, per_call, _ = marginal_rate(ours, n, budget)
    return path, n, rate, per_call


def mujoco_run_of(mj: "MujocoScenario"):
    """run(k): MuJoCo's first k steps of the scenario, the runner of each k built (and warmed up) once."""
    runners = {}

    def run(k):
        if k not in runners:
            runners[k] = mj.runner(k)
            runners[k]()                              # warm-up
        return runners[k]()
    return run


def time_scenario(mech, name, sc, budget: float) -> dict:
    """Steps/s of this project (``simulate`` on the scenario's plant) and of MuJoCo (its MJCF
    export, ``MujocoScenario``) over the scenario's first n steps, n for ~``budget`` s of ours:
    marginal rates (``marginal_rate``; ``per_call_s`` is the rest of a call's time)."""
    su = setup(mech, name, sc)
    sc = su.sc
    dt, total = sc.dt, max(1, int(round(sc.t_final / sc.dt)))
    path, n, rate_ours, call_ours = ours_rate(su, sc.inputs, total, budget)
    mj = su.mujoco
    theirs = mujoco_run_of(mj)
    theirs(n)
    theirs(max(1, n // 4))
    rate_mj, call_mj, _ = marginal_rate(theirs, n, budget / 4)
    every = mj.controller_steps()
    return {"scenario": name, "dt": dt, "steps": n, "horizon_s": n * dt, "scenario_steps": total, "path": path,
            "ours_steps_per_s": rate_ours, "mujoco_steps_per_s": rate_mj, "ratio_vs_mujoco": rate_ours / rate_mj,
            "ours_per_call_s": call_ours, "mujoco_per_call_s": call_mj,
            "mujoco_controller": (None if every is None else
                                  f"the scenario's controller from Python every {every} step(s), mj_step(nstep) "
                                  "between"),
            "mujoco_omits": mj.omits}


def scenarios_section(names, budget: float, log) -> dict:
    """name -> {passive: ..., controlled: ...} for every mechanism in ``names``."""
    from ..mechanism import load
    out = {}
    for name in names:
        mech = load(name)
        entry = {}
        chosen = [("passive", "passive", None), ("controlled",) + controlled_scenario(mech)]
        for role, sc_name, sc in chosen:
            try:
                r = time_scenario(mech, sc_name, sc, budget)
            except (ZooError, KeyError) as exc:
                entry[role] = {"scenario": sc_name, "skipped": str(exc)}
                log(f"{name} {role} ({sc_name}): skipped: {exc}")
                continue
            entry[role] = r
            log(f"{name} {role} ({sc_name}, {r['steps']} steps of {r['dt']:g} s, {r['path']}): "
                f"{r['ours_steps_per_s']:,.0f} vs MuJoCo {r['mujoco_steps_per_s']:,.0f} steps/s, "
                f"ratio {r['ratio_vs_mujoco']:.3f}")
        out[name] = entry
    return out
