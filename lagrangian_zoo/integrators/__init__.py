"""The Python side of the integrator core, one module per job, shared by ``simulate`` (a single
trajectory) and ``batch`` (B trajectories in lockstep); the compiled kernel (``lagrangian_zoo.kernel``)
is the compiled path of the same RK4 step, and these modules are its fallback.

  timegrid.py  the step and recording grid, input segments, segment bounds (TIME_EPS)
  checks.py    argument checks shared by both drivers (t_final, dt, tolerances, A v0 = 0, RK4 stiffness)
  rk4.py       one Runge-Kutta-Munthe-Kaas step on the configuration manifold, on (B, n) rows
  dop853.py    scipy's DOP853 on B rows with a batched error norm; one segment solve with events

Tests keep their own independent reference step (tests/reference_step.py), never these modules.
"""
