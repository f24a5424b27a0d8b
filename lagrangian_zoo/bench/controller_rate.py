"""What a zero-order-hold controller costs over a passive run (issue 18: "a 250 Hz controller
should cost at most 20 % over the passive rate").

For each mechanism, its ``passive`` scenario's plant, initial state and step are run twice through
``simulate`` (RK4): with no input, and under a ``ZeroOrderHold`` at ``rate`` Hz of a linear velocity
feedback u = -GAIN B^T v (one matrix-vector product per sample, the cost of a small LQR; the gain is
so small that the motion, and so the work per step, stays that of the passive run). With the compiled
kernel, the passive run is one kernel call; the controlled one is one kernel call per hold interval,
the controller evaluated in Python between them (``simulate.rk4.CompiledSegments``). The overhead
is (passive steps/s) / (controlled steps/s) - 1, timed by the bench's clock (``bench.scenarios.clock``:
wall by default, this thread's CPU time with ``--clock cpu``), the shortest of ``repeats`` runs of
each, interleaved, after a warm-up run (which pays for the kernel build and first-use costs). Also
reported: the overhead per control sample [us] (what the Python controller, the input check and
the kernel call's set-up cost per hold interval), the figure that carries over to other rates.
"""
from __future__ import annotations

import numpy as np

from ..inputs import ZeroOrderHold
from ..mechanism import load
from ..run import scenario_setup
from ..simulate import simulate
from .scenarios import clock, clock_name

GAIN = 1e-3            # [N m s/rad or N s/m] the feedback's gain: small enough to leave the passive motion
LIMIT_PERCENT = 20.0   # issue 18's goal for a 250 Hz controller


class VelocityFeedback:
    """u = -gain B^T v: a stand-in controller of the cost of a small state feedback."""

    def __init__(self, plant, gain: float = GAIN):
        self.Bt, self.gain = np.asarray(plant.B).T, gain

    def __call__(self, t, q, v):
        return -self.gain * (self.Bt @ v)


def _seconds(runs, repeats: int) -> list[float]:
    """The shortest time [s] of each of ``runs`` (callables) over ``repeats`` rounds that call them
    in turn (interleaved: a change of the machine's load shows in all of them alike), after one
    warm-up round. The shortest, not the median: on a loaded machine other processes only ever add
    time (cache and core contention), and the least disturbed run is the best estimate."""
    now = clock()
    for run in runs:
        run()
    times = [[] for _ in runs]
    for _ in range(repeats):
        for run, ts in zip(runs, times):
            start = now()
            run()
            ts.append(now() - start)
    return [min(ts) for ts in times]


def controller_rate(name: str, rate: float = 250.0, t_final: float = 2.0, repeats: int = 5) -> dict:
    """Steps/s of one mechanism's passive scenario, without and with a ``rate`` Hz ZOH controller."""
    mech = load(name)
    sc = mech.spec.scenario("passive", mech)
    _, plant, q0, v0 = scenario_setup(mech, sc)
    dt = sc.dt
    t_final = min(t_final, sc.t_final)
    n_steps = int(round(t_final / dt))
    paths = {}

    def passive():
        paths["passive"] = simulate(plant, q0, v0, t_final, dt=dt)["path"]

    def controlled():
        zoh = ZeroOrderHold(VelocityFeedback(plant), 1.0 / rate)
        paths["controlled"] = simulate(plant, q0, v0, t_final, inputs=zoh, dt=dt)["path"]

    fast, slow = (n_steps / t for t in _seconds((passive, controlled), repeats))
    overhead = 100.0 * (fast / slow - 1.0)
    per_sample = (1.0 / slow - 1.0 / fast) / (rate * dt)
    return {"dt": dt, "t_final": t_final, "steps": n_steps, "steps_per_sample": 1.0 / (rate * dt),
            "overhead_us_per_sample": round(1e6 * per_sample, 1),
            "passive_steps_per_s": round(fast), "controlled_steps_per_s": round(slow),
            "overhead_percent": round(overhead, 1), "meets_limit": overhead <= LIMIT_PERCENT,
            "path_passive": paths["passive"], "path_controlled": paths["controlled"]}


def controller_rate_section(names, rate: float = 250.0, t_final: float = 2.0,
                            repeats: int = 5, log=None) -> dict:
    """The section: {"rate_hz", "clock", "controller", "limit_percent", "mechanisms": {name: ...}}
    (``controller_rate`` per mechanism). log: a callable for a progress line per mechanism."""
    out = {"rate_hz": rate, "clock": clock_name(),
           "controller": f"ZeroOrderHold of u = -{GAIN:g} B^T v", "limit_percent": LIMIT_PERCENT, "mechanisms": {}}
    for name in names:
        if log is not None:
            log(f"controller rate: {name}")
        out["mechanisms"][name] = controller_rate(name, rate, t_final, repeats)
    return out


def format_section(section: dict) -> str:
    """The section as a text table, one row per mechanism."""
    lines = [f"controller at {section['rate_hz']:g} Hz ({section['controller']}); clock: {section['clock']}",
             f"{'mechanism':16s} {'dt [s]':>8s} {'steps/sample':>12s} {'passive steps/s':>16s} "
             f"{'controlled steps/s':>19s} {'overhead':>9s} {'us/sample':>9s}  path"]
    for name, r in section["mechanisms"].items():
        lines.append(f"{name:16s} {r['dt']:8.2g} {r['steps_per_sample']:12.1f} {r['passive_steps_per_s']:16,d} "
                     f"{r['controlled_steps_per_s']:19,d} {r['overhead_percent']:8.1f}% "
                     f"{r['overhead_us_per_sample']:9.1f}  {r['path_controlled']}")
    return "\n".join(lines)
