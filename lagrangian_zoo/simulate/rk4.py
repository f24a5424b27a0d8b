"""Fixed-step RK4 of one trajectory (``simulate(..., integrator="rk4")``).

Each held input segment (a schedule's piece, a zero-order-hold controller's sample interval) runs
in the compiled kernel when the plant is eligible (``kernel.for_plant``): the input is evaluated in
Python at the segment's start, then the kernel takes all the segment's steps. Otherwise, and to
report a step that diverged, the Python step of ``integrators.rk4`` runs, on a batch of one row.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import kernel
from .divergence import MAX_SPEED, Stop, diverging, offending
from ..integrators.rk4 import manifold_step
from .single_run import ChartRHS


class CompiledSegments:
    """The compiled kernel's RK4 over held input segments of one plant (``kernel.HeldSegments``: the
    call prepared once per run, samples written into the record in place). A zero-order-hold
    controller at a few steps per sample calls ``run`` once per sample, so its Python per call is the
    controller rate's overhead over a passive run (measured by ``bench.controller_rate``)."""

    def __init__(self, compiled, plant, steps, on_grid, segment):
        self.plant, self.steps = plant, steps
        damping, coulomb, v_eps = kernel.friction_arrays(plant)
        self.desc = kernel.describe(plant)
        self.held = kernel.HeldSegments(compiled, steps, damping, coulomb, v_eps, self.desc, MAX_SPEED)
        # every step starts on the recording grid unless a breakpoint falls between grid samples
        self.every_step = bool(np.all(on_grid[:-1]))
        self.grid_steps = np.flatnonzero(on_grid[:-1]).astype(np.int32)
        self.last = len(steps) - 1
        # the steps where a new input segment starts, walked by a cursor (run is called in step order)
        self.changes = (np.flatnonzero(np.diff(segment)) + 1).tolist() + [self.last]
        self._next = 0

    def _segment_end(self, k) -> int:
        while self.changes[self._next] <= k:
            self._next += 1
        return min(self.changes[self._next], self.last)

    def run(self, k, u_held, state, record):
        """RK4 steps k, k+1, ... of one held input segment. Records the samples on the grid before
        each step, as the Python loop does. Returns the index of the segment's last step end (the next
        loop index), or None when a step diverged: the state and record are then those before that
        step (state["step"]), which the Python loop redoes to report it."""
        k_end = self._segment_end(k)
        steps, held, plant = self.steps, self.held, self.plant
        held.tau[0] = plant.B @ u_held
        held.Q[0], held.V[0], held.W[0] = state["q"], state["v"], state["W"]
        while k < k_end:
            k1 = min(k_end, k + kernel.CHUNK)
            pm = kernel.prescribed_table(plant, steps[k:k1], np.diff(steps[k:k1 + 1])) if self.desc.prescribed else None
            if self.every_step:
                bad = held.run_steps(k, k1, record, pm)
                record.commit(steps[k:k1 if bad < 0 else k + bad], u_held)
            else:
                g = self.grid_steps
                bad, rel = held.run(k, k1, g[g.searchsorted(k):g.searchsorted(k1)], record, pm)
                record.commit(steps[k + (rel if bad < 0 else rel[rel < bad])], u_held)
            # views of the stepper's state (the next segment starts from them; a Python step replaces them)
            state["q"], state["v"], state["W"] = held.Q[0], held.V[0], held.W[0]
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
    segments = CompiledSegments(compiled, plant, steps, on_grid, segment) if compiled is not None else None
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
                done = segments.run(k, run.u_held, state, run.record)
                if done is not None:       # else it diverged at step k: the Python step below reports it
                    k = done - 1
                    continue
                k, t = state["step"], state["t"]
        if on_grid[k] or k == last:
            run.push(t, state["q"], state["v"], state["W"])
        if k == last:
            break
        python_step(plant, state, rate, t, steps[k + 1] - t)
