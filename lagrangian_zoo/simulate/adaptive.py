"""Adaptive DOP853 of one trajectory (``simulate(..., integrator="adaptive")``): the shared driver
``integrators.dop853`` on a batch of one row, with this run's terminal events (chart restarts,
switching surfaces of force elements, exact stick-slip modes, ``adaptive_events``). The right-hand
side is the compiled kernel's when the plant is eligible (scipy drives it through ctypes)."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import kernel
from .adaptive_events import (MAX_EVENTS_AT_ONE_TIME, stick_slip_events, surface_sides, switch_mode,
                              switching_events)
from .divergence import MAX_SPEED, Stop, diverging, offending
from ..errors import ZooError
from ..integrators.dop853 import leave_chart_event, solve_segment
from ..integrators.rk4 import chart_state
from ..integrators.timegrid import TIME_EPS, samples_in, segment_bounds
from .single_run import ChartRHS


class AdaptiveRun:
    """The segment loop of one adaptive run: one DOP853 solve per chart, event or breakpoint."""

    def __init__(self, plant, run, rtol, atol, max_step, box):
        self.plant, self.run, self.nv = plant, run, plant.nv
        self.tol = dict(rtol=rtol, atol=atol, max_step=max_step)
        compiled = kernel.for_plant(plant)       # scipy's DOP853 drives the compiled right-hand side
        self.rhs = ChartRHS(plant, compiled)
        box["path"] = ("Python DOP853, compiled right-hand side" if compiled is not None
                       else f"Python DOP853 ({kernel.why_not(plant)})")
        q0, v0 = run.state["q"], run.state["v"]
        self.exact = getattr(plant, "exact_coulomb", False)
        self.mode = None
        if self.exact:   # stuck (0) where v0 = 0: decided at the first restart
            self.mode = np.sign(v0)
            self.mode[np.setdiff1d(np.arange(self.nv), plant.coulomb_index)] = 0.0
        self.n_events = self.n_same = 0
        self.n_switch = plant.switching(q0, v0).size
        # the side (+1 / -1) of each switching surface the state is on; flipped when it is crossed
        self.sides = np.where(plant.switching(q0, v0) < 0, -1.0, 1.0) if self.n_switch else np.zeros(0)
        self.crossed, self.released = (), ()

    def integrate(self, grid, t_final, step_breaks, input_breaks):
        """Every segment between breakpoints, restarted at each terminal event."""
        bounds, bound_segment = segment_bounds(t_final, step_breaks, input_breaks)
        current_seg = -1
        for s in range(len(bounds) - 1):
            ta, tb = bounds[s], bounds[s + 1]
            if self.run.inputs.hold and bound_segment[s] != current_seg:
                self.run.hold(ta)
                current_seg = bound_segment[s]
            rec = samples_in(grid, ta, tb, s == len(bounds) - 2)
            t = ta
            self.released = ()
            while True:
                t = self._solve(t, tb, rec)
                if t >= tb - TIME_EPS:
                    break

    def _restart_modes(self, t):
        """Exact stick-slip: (re)decide the modes, the stuck joints re-checked at every restart."""
        state, plant = self.run.state, self.plant
        stuck = [i for i in plant.coulomb_index if self.mode[i] == 0 and i not in self.released]
        state["v"][stuck] = 0.0
        self.mode = plant.stick_slip_mode(state["q"], state["v"], self.run.current_u(t, state["q"], state["v"]),
                                          t, self.mode, candidates=stuck)
        self.released = ()

    def _events(self, q_a):
        """(terminal events, how many come before the stick-slip ones)."""
        events = []
        if self.rhs.chart_jac:  # revolute/continuous/prismatic charts are global: no restart needed
            events.append(leave_chart_event(self.nv))
        if self.n_switch:
            self.sides = surface_sides(self.plant, q_a, self.run.state["v"], self.sides, self.crossed)
            events += switching_events(self.plant, q_a, self.sides)
        n_chart = len(events)
        if self.exact:
            events += stick_slip_events(self.plant, self.rhs, q_a, self.mode, self.run.current_u)
        return events, n_chart

    def _solve(self, t, tb, rec):
        """One DOP853 solve from t towards tb in the chart at the current q: records its samples,
        handles the events that stopped it, and returns the time it reached."""
        state, nv, run = self.run.state, self.nv, self.run
        state["t"], state["step"] = t, len(run.record["t"])
        if self.exact:
            self._restart_modes(t)
        q_a = state["q"]
        events, n_chart = self._events(q_a)
        m = self.mode if self.exact else None
        sol = solve_segment(lambda tt, yy: self.rhs(tt, yy, q_a, run.current_u, m), t, tb,
                            chart_state(state["v"], state["W"]), events=events, **self.tol)
        yend, t_end = sol.y[:, -1], sol.t[-1]
        failed = sol.status < 0 or diverging(yend, nv)
        self.crossed = ()
        if sol.status == 1:
            self._switched(sol, t, t_end, n_chart, len(events))
            if self.exact:
                self._stick_slip_switched(sol, t, t_end, n_chart, len(events), q_a)
        self._record(sol, rec, q_a, t, t_end, failed)
        if failed:
            state["step"] = len(run.record["t"])
            names, shown = offending(self.plant.model, yend[:nv], yend[nv:2 * nv])
            why = sol.message if sol.status < 0 else f"not finite or faster than {MAX_SPEED:g} rad/s or m/s"
            raise Stop(t_end, f"the adaptive integration failed ({why}); {shown}", names)
        state["q"] = pin.integrate(self.plant.model, q_a, yend[:nv])
        state["v"], state["W"] = yend[nv:2 * nv], yend[2 * nv:]
        return t_end

    def _switched(self, sol, t, t_end, n_chart, n_events):
        """Switching surfaces crossed at the event: flip their sides; refuse a Zeno point."""
        if not self.n_switch:
            return
        first = n_chart - self.n_switch
        self.crossed = tuple(k - first for k in range(first, n_chart) if len(sol.t_events[k]))
        self.sides[list(self.crossed)] *= -1.0
        if self.crossed:
            self.n_same = self.n_same + 1 if t_end - t <= TIME_EPS else 0
        if self.n_same > MAX_EVENTS_AT_ONE_TIME:
            raise ZooError(f"a force element switches {self.n_same} times at t = {t_end:.9g} s without "
                           f"advancing (a Zeno point of a contact or end stop); use the RK4 integrator")

    def _stick_slip_switched(self, sol, t, t_end, n_chart, n_events, q_a):
        """Stick-slip events at the event: the new modes; refuse a Zeno point."""
        fired = [k - n_chart for k in range(n_chart, n_events) if len(sol.t_events[k])]
        self.mode, self.released = switch_mode(self.plant, self.mode, fired, sol.y[:, -1], q_a, t_end,
                                               self.run.current_u, self.nv)
        self.n_events += 1
        if t_end - t > TIME_EPS:
            self.n_same = 0
            return
        self.n_same += 1
        if self.n_same > MAX_EVENTS_AT_ONE_TIME:
            raise ZooError(f"stick-slip friction switches mode {self.n_same} times at t = {t_end:.9g} s "
                           f"without advancing (a Zeno point); use the regularised law")

    def _record(self, sol, rec, q_a, t, t_end, failed):
        """The grid samples in [t, t_end] by dense output (a failed solve: its good samples only)."""
        record, nv = self.run.record, self.nv
        for tr in rec[(rec >= t - TIME_EPS) & (rec <= t_end + TIME_EPS)]:
            if len(record["t"]) and tr <= record["t"][-1] + TIME_EPS:
                continue
            yy = sol.sol(tr)
            if failed and diverging(yy, nv):
                break
            qq = pin.integrate(self.plant.model, q_a, yy[:nv])
            self.run.push(tr, qq, yy[nv:2 * nv], yy[2 * nv:])
