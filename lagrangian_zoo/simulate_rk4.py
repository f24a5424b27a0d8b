"""Fixed-step RK4 of one trajectory (``simulate(..., integrator="rk4")``).

Each held input segment (a schedule's piece, a zero-order-hold controller's sample interval) runs
in the compiled kernel when the plant is eligible (``kernel.for_plant``): the input is evaluated in
Python at the segment's start, then the kernel takes all the segment's steps. Otherwise, and to
report a step that diverged, the Python step of ``integrators.rk4`` runs, on a batch of one row.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from . import kernel
from .divergence import MAX_SPEED, Stop, diverging, offending
from .integrators.rk4 import manifold_step
from .integrators.timegrid import segment_end
from .single_run import ChartRHS


class CompiledSegments:
    """The compiled kernel's RK4 over held input segments of one plant. The plant's description and
    friction arrays are taken once per run: a zero-order-hold controller at a few steps per sample
    calls ``run`` once per sample, so what it costs in Python is the controller rate's overhead."""

    def __init__(self, compiled, plant):
        self.compiled, self.plant = compiled, plant
        damping, coulomb, self.v_eps = kernel.friction_arrays(plant)
        self.damping, self.coulomb = damping[None], None if coulomb is None else coulomb[None]
        self.desc = kernel.describe(plant)

    def run(self, steps, segment, on_grid, k, u_held, state, record):
        """RK4 steps k, k+1, ... of one held input segment. Records the samples on the grid before
        each step, as the Python loop does. Returns the index of the segment's last step end (the next
        loop index), or None when a step diverged: the state and record are then those before that
        step (state["step"]), which the Python loop redoes to report it."""
        k_end = segment_end(segment, k)
        plant, desc = self.plant, self.desc
        tau = (plant.B @ u_held)[None]
        Q = np.array(state["q"], dtype=float)[None]
        V = np.array(state["v"], dtype=float)[None]
        W = np.array(state["W"], dtype=float)[None]
        while k < k_end:
            k1 = min(k_end, k + kernel.CHUNK)
            hs, ts = np.diff(steps[k:k1 + 1]), steps[k:k1]
            rel = np.flatnonzero(on_grid[k:k1])
            pm = kernel.prescribed_table(plant, ts, hs) if desc.prescribed else None
            Qr, Vr, Wr, Er, fail = self.compiled.rk4(Q, V, W, tau, self.damping, self.coulomb, self.v_eps, hs, rel,
                                                     energy=True, max_speed=MAX_SPEED, desc=desc, ts=ts, pm=pm)
            bad = int(fail[0])
            keep = slice(None) if bad < 0 else rel < bad
            idx = rel[keep]
            record.extend(steps[k + idx], Qr[keep, 0], Vr[keep, 0], np.broadcast_to(u_held, (idx.size, plant.nu)),
                          Wr[keep, 0], Er[keep, 0].sum(axis=1), Er[keep, 0, 0])
            state["q"], state["v"], state["W"] = Q[0].copy(), V[0].copy(), W[0].copy()
            if bad >= 0:
                state["step"], state["t"] = k + bad, steps[k + bad]
                return None
            k = k1
            state["step"], state["t"] = k, steps[k]
        return k_end


def python_step(plant, state, rate, t, h):
    """One RK4 step of the Python path from state (q, v, W) at t, as a batch of one row; a step that
    ends non-finite or faster than MAX_SPEED is reported (``Stop``) and leaves the state as it was."""
    nv = plant.nv
    Q1, V1, W1, Y1 = manifold_step(rate, _integrate_one(plant.model), t, h, state["q"][None], state["v"][None],
                                   state["W"][None])
    if diverging(Y1[0], nv):
        names, shown = offending(plant.model, Y1[0, :nv], Y1[0, nv:2 * nv])
        raise Stop(t, f"the step of h = {h:.3g} s from t = {t:.6g} s ends not finite or faster "
                   f"than {MAX_SPEED:g} rad/s or m/s: {shown}", names)
    state["q"], state["v"], state["W"] = Q1[0], V1[0], W1[0]


def _integrate_one(model):
    """pin.integrate on a batch of one row (Pinocchio's own map, as the compiled kernel uses)."""
    return lambda Q, D: pin.integrate(model, Q[0], D[0])[None]


def run_rk4(plant, run, steps, segment, on_grid, box):
    """Fixed-step RK4 over the step ends ``steps``: compiled segments where eligible, else Python."""
    compiled = kernel.for_plant(plant, run.inputs.hold)   # None: the Python step does every step
    box["path"] = ("compiled RK4 kernel" if compiled is not None
                   else f"Python RK4 ({kernel.why_not(plant, run.inputs.hold)})")
    segments = CompiledSegments(compiled, plant) if compiled is not None else None
    rate = ChartRHS(plant).rows(run.current_u)
    state, last = run.state, len(steps) - 1
    current_seg, k = -1, -1
    while k < last:
        k += 1
        t = steps[k]
        state["t"], state["step"] = t, k
        if run.inputs.hold and segment[k] != current_seg:
            run.hold(t)
            current_seg = segment[k]
            if segments is not None and k < last:
                done = segments.run(steps, segment, on_grid, k, run.u_held, state, run.record)
                if done is not None:       # else it diverged at step k: the Python step below reports it
                    k = done - 1
                    continue
                k, t = state["step"], state["t"]
        if on_grid[k] or k == last:
            run.push(t, state["q"], state["v"], state["W"])
        if k == last:
            break
        python_step(plant, state, rate, t, steps[k + 1] - t)
