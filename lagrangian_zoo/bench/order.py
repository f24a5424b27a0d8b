"""The integrator-order comparison (``work_precision``): the wall time each engine needs to reach a
final-state error <= TARGET_ERROR against a tightly integrated reference, this project's faster of
batched DOP853 and batched RK4 against MuJoCo's RK4 at the fewest steps that reach it (searched on
the grid that puts the inputs' switches on step boundaries: ``grid_unit``, ``fewest_steps``)."""
from __future__ import annotations

import numpy as np

from ..batch import simulate_batch
from ..errors import ZooError
from .pair import _angle_diff, _mujoco, _random_states, _Rollout, _schedule
from .scenarios import timed

TARGET_ERROR = 1e-8


def _final_error(pair, th, om, th_ref, om_ref):
    return max(_angle_diff(th, th_ref), float(np.abs(om - om_ref).max()))


WORK_PRECISION_WHAT = ("integrator-order comparison: the wall time each engine needs to reach a final-state error "
                       "<= target, this project with its best integrator (DOP853, 8th order, or RK4) against "
                       "MuJoCo's RK4 (4th order); rk4_vs_mujoco is the same comparison at the same order")


def _work_precision(pair, inputs, cfg, log):
    """Fewest steps (or loosest tolerance) of each engine with final-state error <= TARGET_ERROR,
    and its wall time: an integrator-order comparison (see WORK_PRECISION_WHAT)."""
    _mujoco()
    B, T = cfg["wp_B"], cfg["wp_T"]
    Q, V = _random_states(pair, B, seed=3)
    ref = simulate_batch(pair.plant, Q, V, T, inputs=inputs, dt=T / 10, integrator="adaptive", rtol=1e-13,
                         atol=1e-15, record_every=None, energy=False)
    runs = _Runs(pair, inputs, Q, V, T, pair.angles(ref.q_final, ref.v_final), grid_unit(inputs, T), cfg)
    adaptive, rk4 = _our_fastest(runs)
    candidates = [c for c in (adaptive, rk4) if c is not None]
    best = min(candidates, key=lambda c: c["seconds"]) if candidates else None
    mj = _mujoco_fewest(runs)
    pair.m.opt.timestep = 1e-3
    out = {"what": WORK_PRECISION_WHAT, "target_error": TARGET_ERROR, "trajectories": B, "t_final": T,
           "step_unit": runs.unit, "ours": best, "ours_rk4": rk4, "ours_adaptive": adaptive, "mujoco": mj,
           "speedup_vs_mujoco": None, "rk4_vs_mujoco": None, "tried": runs.tried}
    if best is None or mj is None:
        return out
    out["speedup_vs_mujoco"] = mj["seconds"] / best["seconds"]
    if rk4 is not None:
        out["rk4_vs_mujoco"] = mj["seconds"] / rk4["seconds"]
    log(f"{pair.mech.name} integrator order: ours {best['integrator']} {best['seconds']:.3g} s, "
        f"MuJoCo RK4 n = {mj['n']} (dt {mj['dt']:.4g} s) {mj['seconds']:.3g} s"
        + (f"; our RK4 n = {rk4['n']} {rk4['seconds']:.3g} s" if rk4 else ""))
    return out


class _Runs:
    """The work-precision problem: B states over [0, T], the reference's final angles and rates,
    the step grid, the timing budget, and every run tried (``tried``)."""

    def __init__(self, pair, inputs, Q, V, T, ref, unit, cfg):
        self.pair, self.inputs, self.Q, self.V, self.T = pair, inputs, Q, V, T
        self.ref, self.unit, self.reps, self.budget = ref, unit, cfg["repeats"], cfg["wp_budget"]
        self.tried = {"ours": [], "mujoco": []}

    def ours_error(self, **kw) -> float:
        """Final-state error of ``simulate_batch`` with the integrator settings ``kw``."""
        r = simulate_batch(self.pair.plant, self.Q, self.V, self.T, inputs=self.inputs, record_every=None,
                           energy=False, **kw)
        return _final_error(self.pair, *self.pair.angles(r.q_final, r.v_final), *self.ref)

    def seconds(self, fn) -> float:
        return timed(fn, self.budget, self.reps)[0]


def _our_fastest(runs: _Runs):
    """(adaptive, rk4): batched DOP853 at the loosest rtol, and batched RK4 at the fewest steps,
    that reach TARGET_ERROR, each with its wall time; None where none does."""
    T = runs.T
    adaptive = None
    for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12):   # loosen rtol until the error exceeds the target
        kw = dict(integrator="adaptive", rtol=rtol, atol=rtol * 1e-2, dt=T)
        err = runs.ours_error(**kw)
        runs.tried["ours"].append({"integrator": "adaptive", "rtol": rtol, "error": err})
        if err <= TARGET_ERROR:
            adaptive = {"integrator": "adaptive (DOP853, batched error norm)", "rtol": rtol, "error": err,
                        "seconds": runs.seconds(lambda: runs.ours_error(**kw))}
            break

    def rk4_error(n):
        err = runs.ours_error(integrator="rk4", dt=T / n, check_stiffness=False)
        runs.tried["ours"].append({"integrator": "rk4", "n": n, "dt": T / n, "error": err})
        return err
    rk4 = None
    n, err = fewest_steps(rk4_error, T, runs.unit)
    if n is not None:
        kw = dict(integrator="rk4", dt=T / n, check_stiffness=False)
        rk4 = {"integrator": "rk4", "n": n, "dt": T / n, "error": err,
               "seconds": runs.seconds(lambda: runs.ours_error(**kw))}
    return adaptive, rk4


def _mujoco_fewest(runs: _Runs):
    """MuJoCo's batched RK4 at the fewest steps that reach TARGET_ERROR, with its wall time; None if none does."""
    T = runs.T
    with _Rollout(0) as ro:
        mj_runs = MujocoRuns(runs.pair, runs.inputs, runs.Q, runs.V, T, ro)

        def mj_error(n):
            err = mj_runs.error(n, *runs.ref)
            runs.tried["mujoco"].append({"n": n, "dt": T / n, "error": err})
            return err
        n, err = fewest_steps(mj_error, T, runs.unit)
        if n is None:
            return None
        return {"integrator": "MuJoCo RK4", "n": n, "dt": T / n, "error": err,
                "seconds": runs.seconds(mj_runs.runner(n))}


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

