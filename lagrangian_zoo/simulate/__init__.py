"""Time integration of a Plant: fixed-step RK4 and adaptive DOP853 (scipy), on the configuration
manifold.

The state is (q, v) with q in Pinocchio's configuration space (nq may exceed nv). Each step works in
a local chart around the step's start q_a: q = integrate(q_a, delta), delta in R^nv, with
d(delta)/dt = Jint(delta)^-1 v (Jint = pin.dIntegrate w.r.t. delta). For joints whose tangent map is
the identity (revolute, prismatic, continuous) Jint = I and that solve is skipped. RK4 in this chart
is a Runge-Kutta-Munthe-Kaas step (4th order on the group); the adaptive integrator restarts its
chart whenever max|delta_i| exceeds CHART_RADIUS (1 rad: well inside the radius pi where the
exponential map of SO(3) stops being one-to-one). Never q + v dt: that breaks quaternions and (cos, sin).

Two work integrals are integrated with the state: W_in = int u.B^T v dt and W_fr = int
tau_friction.v dt (+ dissipative element work), so that E(t) - E(0) = W_in + W_fr can be checked.
Input schedules switch only at segment boundaries (their breakpoints), never inside a step.

Where the parts live: the integrator core shared with the batch engine in ``integrators`` (time
grid, argument checks, the RK4 step, the DOP853 driver); this trajectory's RK4 loop and compiled
segments in ``rk4``, its adaptive loop and events in ``adaptive`` and
``adaptive_events`` (exact stick-slip Coulomb friction, ``Plant(coulomb="exact")``, adaptive only);
the run's state in ``single_run``, its record in ``recording``, divergence in ``divergence``.
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg

from .divergence import BALANCE_LIMIT, MAX_SPEED, Stop, stopped, velocity_names  # noqa: F401
from .divergence import check_balance as _check_balance   # the argument check_balance is a flag
from ..errors import ZooError
from ..inputs import as_inputs
from ..integrators.checks import INTEGRATORS, MAX_SAMPLES, check_args, check_constraints, check_rk4_stiffness  # noqa: F401
from ..integrators.checks import check_tolerances
from ..integrators.checks import positive_seconds as _positive_seconds  # noqa: F401 - sweep's name for it
from ..integrators.dop853 import CHART_RADIUS  # noqa: F401 - re-exported
from ..integrators.timegrid import TIME_EPS, segment_end, segment_index, time_grid  # noqa: F401
from ..joints import IDENTITY_TANGENT_JOINTS, needs_chart_jacobian  # noqa: F401 - re-exported
from .recording import finish
from .adaptive import AdaptiveRun
from .rk4 import run_rk4
from .single_run import SingleRun

__all__ = ["simulate", "as_inputs", "is_vector_space", "velocity_names", "MAX_SPEED", "INTEGRATORS"]


def is_vector_space(model) -> bool:
    """True when q lives in R^nv (no continuous, spherical or free-flyer joints)."""
    return model.nq == model.nv and not needs_chart_jacobian(model)


def simulate(plant, q0, v0, t_final, inputs=None, dt=1e-3, integrator="rk4", rtol=1e-10, atol=1e-12,
             max_step=np.inf, check_stiffness=True, keep_partial=False, check_balance=True):
    """Integrate from (q0, v0) over [0, t_final].

    dt: the RK4 step, and for both integrators the recording interval [s].
    check_stiffness: refuse an RK4 step beyond the stability limit of the joint friction.
    keep_partial: when the integration diverges (a non-finite state, a speed above MAX_SPEED, a
    singular constraint system, the adaptive step collapsing), return what was recorded up to the
    last good sample, with ``diverged`` (the message) in the result, instead of raising
    ``DivergenceError`` (which names the time, the step and the coordinates, and carries the same
    partial result in its ``partial``).
    check_balance: also count as divergence an energy balance off by more than BALANCE_LIMIT of the
    energy scale (a run that stays finite but is no solution); False to study such runs anyway.
    Returns a dict of arrays: t, q, v, u, tau (= B u), energy, and the work integrals [J]
    (and "path": which integrator core ran, with the reason when the compiled kernel did not)
    work_input (of B u), work_friction (joint friction), work_external (non-conservative force
    elements: dampers, external forces, pushes); E(t) - E(0) = their sum.
    """
    t_final, dt = check_args(plant, t_final, dt, integrator)
    check_tolerances(rtol, atol, max_step)
    q0, v0 = plant.check_state(q0, v0)
    check_constraints(plant, q0, v0)
    if integrator == "rk4" and getattr(plant, "exact_coulomb", False):
        raise ZooError("exact stick-slip Coulomb friction (coulomb='exact') needs the adaptive integrator "
                       "(event detection); use integrator='adaptive' or the regularised law")
    if integrator == "rk4" and check_stiffness:
        check_rk4_stiffness(plant, q0, dt)
    inputs = as_inputs(inputs, plant.nu)
    if hasattr(inputs, "reset"):
        inputs.reset()
    input_breaks = list(inputs.breakpoints(0.0, t_final))
    # steps also end where a force element switches (a timed push): an adaptive step would jump it
    step_breaks = sorted(set(input_breaks) | set(plant.breakpoints(0.0, t_final)))
    box = {}  # the run's record and state, for a partial result
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"), warnings.catch_warnings():
        # divergence is reported below, as one error; an ill-conditioned constraint solve is one
        warnings.simplefilter("error", scipy.linalg.LinAlgWarning)
        try:
            result = _integrate(plant, q0, v0, t_final, inputs, dt, integrator, (rtol, atol, max_step),
                                input_breaks, step_breaks, box)
            # which integrator core ran: nothing switches paths silently
            result["path"] = box["path"]
        except (Stop, np.linalg.LinAlgError, scipy.linalg.LinAlgWarning) as exc:
            return stopped(plant, box, exc, keep_partial)
    kinetic = result.pop("kinetic")
    return _check_balance(plant, result, keep_partial, kinetic) if check_balance else result


def _integrate(plant, q0, v0, t_final, inputs, dt, integrator, tolerances, input_breaks, step_breaks, box):
    """The run on the time grid: the RK4 loop or the adaptive one; the result dict."""
    grid, steps, on_grid = time_grid(t_final, dt, step_breaks)
    run = SingleRun(plant, q0, v0, inputs, len(grid), box)
    if integrator == "rk4":
        run_rk4(plant, run, steps, segment_index(steps, input_breaks), on_grid, box)
        return finish(plant, run.record)
    adaptive = AdaptiveRun(plant, run, *tolerances, box)
    adaptive.integrate(grid, t_final, step_breaks, input_breaks)
    out = finish(plant, run.record)
    if adaptive.exact:
        out["stick_slip_events"] = adaptive.n_events
    return out
