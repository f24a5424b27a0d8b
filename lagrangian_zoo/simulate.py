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

Exact stick-slip Coulomb friction (``Plant(coulomb="exact")``, adaptive integrator only). Each
velocity with Coulomb friction mu_i > 0 has a mode: sliding (+1 / -1: friction -mu_i * mode, a
constant force, so the right-hand side is smooth while the mode holds) or stuck (0: v_i held at
exactly 0 by a constraint row in the KKT system; its multiplier is the holding force). DOP853 is
stopped by terminal events and the mode switched there:
  sliding -> 0:   event mode_i * v_i + SLIP_ZERO = 0 (falling): the joint stopped (its velocity
                  reversed by 1e-12). v_i is set to exactly 0 and
                  ``Plant.stick_slip_mode`` decides: it sticks if the holding force is within
                  [-mu_i, mu_i], else slides on in the direction the other forces push it;
  stuck -> slide: event mu_i - |holding force_i| = 0 (falling): the load exceeds the static limit;
                  the joint slides in the direction of the load (mode -sign(holding force)).
At every restart (start, input breakpoints, events) the stuck joints are re-checked, so a held
input that steps past the limit releases them at the step. A stuck joint keeps v_i = 0 and q_i
exactly (its rate is identically zero in the ODE). Friction work is -b v^2 - mu |v| while sliding
and zero while stuck, so the energy balance holds exactly as with the regularised law.
"""
from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import scipy.linalg
from scipy.integrate import solve_ivp

from . import dynamics, kernel
from .errors import DivergenceError, StateError, ZooError
from .inputs import Constant, Continuous, Zero
from .joints import IDENTITY_TANGENT_JOINTS, needs_chart_jacobian  # noqa: F401 - re-exported

CHART_RADIUS = 1.0
INTEGRATORS = ("rk4", "adaptive")


def is_vector_space(model) -> bool:
    """True when q lives in R^nv (no continuous, spherical or free-flyer joints)."""
    return model.nq == model.nv and not needs_chart_jacobian(model)


class _RHS:
    """Right-hand side in the chart at q_a: y = (delta, v, W_in, W_fr, W_ext)."""

    def __init__(self, plant, compiled=None):
        self.plant = plant
        self.model = plant.model
        self.nv = plant.nv
        self.chart_jac = needs_chart_jacobian(plant.model)
        # the compiled kernel's right-hand side (kernel.Model.rhs), one ctypes call per evaluation
        self.compiled = compiled
        if compiled is not None:
            self.desc = kernel.describe(plant)
            damping, coulomb, self.v_eps = kernel.friction_arrays(plant)
            self.damping, self.coulomb = damping[None], None if coulomb is None else coulomb[None]

    def evaluate(self, q, v, u, t):
        """(a, p_in, p_fr, p_ext): ``Plant.evaluate``, in C++ when compiled."""
        if self.compiled is None:
            return self.plant.evaluate(q, v, u, t)
        pm = np.concatenate(self.plant.prescribed.motion(t)) if self.desc.prescribed else None
        A, P, _ = self.compiled.rhs(q, v, t, self.plant.B @ u, self.damping, self.coulomb, self.v_eps,
                                    desc=self.desc, pm=pm)
        return A[0], P[0, 0], P[0, 1], P[0, 2]

    def __call__(self, t, y, q_a, u_fn, mode=None):
        nv = self.nv
        delta, v = y[:nv], y[nv:2 * nv]
        q = pin.integrate(self.model, q_a, delta)
        u = u_fn(t, q, v)
        a, p_in, p_fr, p_ext = self.plant.evaluate(q, v, u, t, mode) if mode is not None else \
            self.evaluate(q, v, u, t)
        if self.chart_jac:
            Jint = pin.dIntegrate(self.model, q_a, delta, pin.ArgumentPosition.ARG1)
            ddelta = np.linalg.solve(Jint, v)
        else:
            ddelta = v
        return np.concatenate([ddelta, a, (p_in, p_fr, p_ext)])


TIME_EPS = 1e-12  # [s] times closer than this are the same instant (round-off of k * dt sums)


def _time_grid(t_final, dt, breaks):
    """(recording grid, step ends including every breakpoint, mask of step ends on the grid)."""
    n = int(round(t_final / dt))
    grid = np.arange(n + 1) * dt
    if abs(grid[-1] - t_final) > TIME_EPS * max(1.0, t_final):
        grid = np.append(grid[grid < t_final - TIME_EPS], t_final)
    allt = np.union1d(grid, np.asarray(breaks, dtype=float))
    steps = allt[np.concatenate([[True], np.diff(allt) > TIME_EPS])]
    nearest = np.clip(np.searchsorted(grid, steps), 1, len(grid) - 1)
    on_grid = np.minimum(np.abs(grid[nearest] - steps), np.abs(grid[nearest - 1] - steps)) <= TIME_EPS
    return grid, steps, on_grid


# Recorded samples and input segments are held in memory: beyond this a run would exhaust it (a
# sample of a small mechanism is ~200 bytes; 1e7 of them ~2 GB) or run for days.
MAX_SAMPLES = 10_000_000


def _positive_seconds(value, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ZooError(f"{name} = {value!r} is not allowed; it must be a number of seconds > 0")
    value = float(value)
    if not (np.isfinite(value) and value > 0):
        raise ZooError(f"{name} = {value!r} s is not allowed; it must be > 0")
    return value


def _check_args(plant, t_final, dt, integrator):
    if integrator not in INTEGRATORS:
        raise ZooError(f"unknown integrator {integrator!r}; allowed: {', '.join(INTEGRATORS)}")
    t_final, dt = _positive_seconds(t_final, "t_final"), _positive_seconds(dt, "dt")
    if dt > t_final:
        raise ZooError(f"dt = {dt} s is larger than t_final = {t_final} s")
    if t_final / dt > MAX_SAMPLES:
        raise ZooError(f"t_final / dt = {t_final / dt:.3g} samples is more than {MAX_SAMPLES:,}; "
                       f"use a larger dt or a shorter t_final")
    return t_final, dt


def _check_tolerances(rtol, atol, max_step):
    """The adaptive integrator's settings: scipy would raise its own errors (or warn and clip)."""
    for name, value, lo in (("rtol", rtol, 1e-14), ("atol", atol, 0.0)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
                or not (np.isfinite(value) and lo <= value < 1):
            raise ZooError(f"{name} = {value!r} is not allowed; it must be a number in [{lo:g}, 1)")
    if isinstance(max_step, bool) or not isinstance(max_step, (int, float, np.integer, np.floating)) \
            or np.isnan(max_step) or max_step <= 0:
        raise ZooError(f"max_step = {max_step!r} is not allowed; it must be a number of seconds > 0 (inf: no limit)")


def as_inputs(inputs, nu: int):
    """Accept what a user is likely to pass: None (zero), an input object of lagrangian_zoo.inputs,
    a constant vector, or a plain function u(t, q, v) (treated as a continuous-time law)."""
    if inputs is None:
        return Zero(nu)
    if hasattr(inputs, "breakpoints") and hasattr(inputs, "hold"):
        return inputs
    if callable(inputs):
        return Continuous(inputs)
    try:
        value = np.asarray(inputs, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ZooError(f"inputs must be None, a vector of {nu} numbers, a function u(t, q, v) or an "
                       f"object of lagrangian_zoo.inputs; got {inputs!r}") from None
    return Constant(value) if value.size == nu else _bad_size(value, nu)


def _bad_size(value, nu):
    raise StateError(f"constant input has {value.size} entries; this plant has {nu} actuated inputs")


def _check_constraints(plant, q0, v0, rtol=1e-9):
    """Velocity constraints hold at acceleration level only, so A v0 = 0 must hold at the start."""
    if not getattr(plant, "constraints", None):
        return
    A = plant.constraint_matrix(q0)
    residual = A @ v0
    if np.abs(residual).max() > rtol * max(1.0, np.abs(A).max() * np.abs(v0).max()):
        raise StateError(f"initial velocity violates the plant's velocity constraints: A v0 = {residual.tolist()}; "
                         f"start from plant.project_velocity(q0, v0)")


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
    t_final, dt = _check_args(plant, t_final, dt, integrator)
    _check_tolerances(rtol, atol, max_step)
    q0, v0 = plant.check_state(q0, v0)
    _check_constraints(plant, q0, v0)
    if integrator == "rk4" and getattr(plant, "exact_coulomb", False):
        raise ZooError("exact stick-slip Coulomb friction (coulomb='exact') needs the adaptive integrator "
                       "(event detection); use integrator='adaptive' or the regularised law")
    if integrator == "rk4" and check_stiffness:
        _check_rk4_stiffness(plant, q0, dt)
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
            result = _integrate(plant, q0, v0, t_final, inputs, dt, integrator, rtol, atol, max_step,
                                input_breaks, step_breaks, box=box)
            # which integrator core ran: nothing switches paths silently
            result["path"] = box["path"]
        except (_Stop, np.linalg.LinAlgError, scipy.linalg.LinAlgWarning) as exc:
            return _stopped(plant, box, exc, keep_partial)
    kinetic = result.pop("kinetic")
    return _check_balance(plant, result, keep_partial, kinetic) if check_balance else result


# A run whose energy balance |E(t) - E(0) - W(t)| exceeds this fraction of its energy scale (largest
# kinetic energy + largest |E - E(0)| + largest |W| of each kind so far) has diverged without
# blowing up: no integration the zoo relies on comes near it (its scenarios keep < 1e-5 of it), and
# past it the numbers are not a solution of the equations of motion.
BALANCE_LIMIT = 0.1


def _breach(plant, res, kinetic=None):
    """(first sample whose energy balance exceeds BALANCE_LIMIT of the scale, balance, scale), or None."""
    E = res["energy"]
    works = (res["work_input"], res["work_friction"], res["work_external"])
    balance = np.abs(E - E[0] - sum(works))
    T = np.full(len(E), np.nan) if kinetic is None else np.array(kinetic, dtype=float)  # kernel: known
    for i in np.flatnonzero(np.isnan(T)):
        T[i] = dynamics.kinetic_energy(plant.model, plant.data, res["q"][i], res["v"][i])
    scale = (np.maximum.accumulate(T) + np.maximum.accumulate(np.abs(E - E[0]))
             + sum(np.maximum.accumulate(np.abs(w)) for w in works))
    bad = (balance > BALANCE_LIMIT * scale) & (balance > 1e-10 * (1.0 + np.abs(E).max()))
    if not np.any(bad):
        return None
    k = int(np.argmax(bad))
    return k, float(balance[k]), float(scale[k])


def _head(res, k):
    """The first k samples of a result dict."""
    n = len(res["t"])
    return {key: (val[:k] if isinstance(val, np.ndarray) and val.ndim and len(val) == n else val)
            for key, val in res.items()}


def _check_balance(plant, res, keep_partial, kinetic=None):
    """The result, or (from the first sample past BALANCE_LIMIT) a DivergenceError / partial result."""
    found = _breach(plant, res, kinetic)
    if found is None:
        return res
    k, balance, scale = found
    names, shown = _offending(plant.model, np.zeros(plant.nv), res["v"][k])
    message = (f"simulation diverged at t = {res['t'][k]:.6g} s (sample {k}): the energy balance broke down, "
               f"|E - E(0) - W| = {balance:.3g} J against an energy scale of {scale:.3g} J (more than "
               f"{BALANCE_LIMIT:.0%}); fastest: {shown}; {_REMEDY}")
    partial = _head(res, k)
    partial["diverged"] = message
    if keep_partial:
        return partial
    raise DivergenceError(message + f"; keep_partial=True (--keep-partial) keeps the trajectory up to "
                          f"t = {res['t'][k - 1]:.6g} s", t=float(res["t"][k]), step=k, coordinates=names,
                          partial=partial)


# [rad/s or m/s] A speed beyond this is taken as divergence: no mechanism of the zoo comes within
# orders of magnitude of it (a wheel at 1e6 rad/s turns 160,000 times a second), and a state that
# reaches it has left the accuracy of any step the integrators take.
MAX_SPEED = 1e6
_REMEDY = "reduce dt, use the adaptive integrator, or check the inputs and parameters"


class _Stop(Exception):
    """Raised inside the integration loops: (t [s], what happened, offending coordinates)."""

    def __init__(self, t, what, names):
        super().__init__(what)
        self.t, self.what, self.names = t, what, names


def velocity_names(model) -> list[str]:
    """A name for each velocity coordinate: the joint's, with [k] for multi-dof joints."""
    names = []
    for jid in range(1, model.njoints):
        n, nv = model.names[jid], model.joints[jid].nv
        names += [n] if nv == 1 else [f"{n}[{k}]" for k in range(nv)]
    return names


def _diverging(y, nv) -> bool:
    return not np.all(np.isfinite(y)) or np.abs(y[nv:2 * nv]).max() > MAX_SPEED


def _offending(model, delta, v):
    """(names, text) of the velocity coordinates whose chart step or velocity is non-finite or whose
    speed exceeds MAX_SPEED; the three fastest when none is (a collapse without a blow-up)."""
    names = velocity_names(model)
    bad = ~np.isfinite(delta) | ~np.isfinite(v) | (np.abs(np.nan_to_num(v, nan=np.inf)) > MAX_SPEED)
    idx = np.flatnonzero(bad)
    if idx.size == 0:
        idx = np.argsort(-np.abs(np.nan_to_num(v)))[:3]
    return [names[i] for i in idx], ", ".join(f"{names[i]} (v = {v[i]:.3g})" for i in idx)


def _stopped(plant, box, exc, keep_partial):
    """A diverged run: the partial result (keep_partial), or DivergenceError carrying it."""
    record, state = box["record"], box["state"]
    t, step = state.get("t", 0.0), state.get("step", 0)
    if isinstance(exc, _Stop):
        t, what, names, remedy = exc.t, exc.what, exc.names, _REMEDY
    else:  # LinAlgError / LinAlgWarning from the constraint solve
        names = _singular_coordinates(plant, state["q"])
        what = (f"the constrained dynamics are singular: the motion of {', '.join(names)} meets no inertia "
                "within the constraints (the KKT matrix [[M, A^T], [A, 0]] has a null vector there)")
        remedy = "give the bodies these coordinates move a mass and an inertia, or constrain them"
    partial = _finish(plant, record) if len(record["t"]) else None
    if partial is not None:
        partial["path"] = box.get("path")
        found = _breach(plant, partial, partial.pop("kinetic"))  # the samples before the blow-up may already be garbage
        if found is not None:
            partial = _head(partial, max(found[0], 1))
    kept = partial["t"][-1] if partial is not None else None
    message = (f"simulation diverged at t = {t:.6g} s (step {step}): {what}; {remedy}"
               + (f"; keep_partial=True (--keep-partial) keeps the trajectory up to t = {kept:.6g} s"
                  if kept is not None and not keep_partial else ""))
    if partial is not None:
        partial["diverged"] = message
    if keep_partial and partial is not None:
        return partial
    raise DivergenceError(message, t=t, step=step, coordinates=names, partial=partial)


def _singular_coordinates(plant, q) -> list[str]:
    """The velocity coordinates that the null vector of the KKT matrix moves (components above 10 %
    of its largest); the constrained ones if it lies in the multipliers alone."""
    names = velocity_names(plant.model)
    M = dynamics.mass_matrix(plant.model, plant.data, q)
    A = plant.constraint_matrix(q)
    n, m = M.shape[0], A.shape[0]
    K = np.block([[M, A.T], [A, np.zeros((m, m))]])
    null = np.abs(np.linalg.svd(K)[2][-1, :n])
    if null.max() > 1e-8:
        return [x for x, c in zip(names, null) if c > 0.1 * null.max()]
    return [x for x, col in zip(names, A.T) if np.any(col)] or names


class _Record:
    """The recorded samples, in arrays allocated once for the recording grid (doubled should a run
    record more): a long run holds its trajectory and nothing per step beyond it (a list of small
    arrays per sample would cost ~5x the samples' bytes in object headers)."""

    FIELDS = ("t", "q", "v", "u", "work", "energy", "kinetic")

    def __init__(self, n, nq, nv, nu):
        self.n = 0
        self.data = {"t": np.empty(n), "q": np.empty((n, nq)), "v": np.empty((n, nv)), "u": np.empty((n, nu)),
                     "work": np.empty((n, 3)), "energy": np.empty(n), "kinetic": np.empty(n)}

    def _room(self, m):
        while self.n + m > len(self.data["t"]):
            self.data = {k: np.concatenate([a, np.empty_like(a)]) for k, a in self.data.items()}

    def push(self, t, q, v, u, W):
        self._room(1)
        i = self.n
        self.data["t"][i], self.data["q"][i], self.data["v"][i], self.data["u"][i], self.data["work"][i] = t, q, v, u, W
        self.data["energy"][i] = self.data["kinetic"][i] = np.nan   # computed by _finish
        self.n += 1

    def extend(self, t, q, v, u, W, energy=None, kinetic=None):
        """m samples at once (the compiled kernel's output); energy, kinetic [J] when known."""
        m = len(t)
        self._room(m)
        i, j = self.n, self.n + m
        d = self.data
        d["t"][i:j], d["q"][i:j], d["v"][i:j], d["u"][i:j], d["work"][i:j] = t, q, v, u, W
        d["energy"][i:j] = np.nan if energy is None else energy
        d["kinetic"][i:j] = np.nan if kinetic is None else kinetic
        self.n = j

    def __getitem__(self, key):
        return self.data[key][:self.n]

    def arrays(self) -> dict:
        """The filled rows: the buffers themselves when full, else copies (a view would keep them)."""
        full = self.n == len(self.data["t"])
        return {k: (a if full else a[:self.n].copy()) for k, a in self.data.items()}


def _finish(plant, record) -> dict:
    """The result dict of the recorded samples."""
    out = record.arrays()
    out["tau"] = out["u"] @ plant.B.T
    todo = np.flatnonzero(np.isnan(out["energy"]))
    for i in todo:
        out["energy"][i] = plant.energy(out["q"][i], out["v"][i])
    out["work_input"] = out["work"][:, 0]
    out["work_friction"] = out["work"][:, 1]
    out["work_external"] = out["work"][:, 2]
    del out["work"]
    return out


# a mode switching this many times at one instant without time advancing is a Zeno point
MAX_EVENTS_AT_ONE_TIME = 50
# a sliding joint has stopped when its velocity has reversed by this much [rad/s or m/s]: a joint
# released at v = 0 starts exactly on the root of mode * v, which scipy's root finder would return
# at once if the joint stops again within the first step; the velocity is then reset to exactly 0
SLIP_ZERO = 1e-12


def _stick_slip_events(plant, rhs, q_a, mode, u_fn):
    """Terminal events of the exact Coulomb model, one per Coulomb velocity (``plant.coulomb_index``
    order): mode_i * v_i for a sliding one (falls through 0 when it stops); mu_i - |holding force|
    for a stuck one (falls through 0 when the load exceeds the static limit)."""
    nv = plant.nv
    stuck = list(plant.coulomb_index[mode[plant.coulomb_index] == 0])
    mu = plant._coulomb
    events = []
    for i in plant.coulomb_index:
        if mode[i] != 0:
            def ev(tt, yy, i=i, s=mode[i]):
                return s * yy[nv + i] + SLIP_ZERO
        else:
            k = stuck.index(i)

            def ev(tt, yy, i=i, k=k):
                q = pin.integrate(plant.model, q_a, yy[:nv])
                v = yy[nv:2 * nv]
                hold = plant.evaluate_stick(q, v, u_fn(tt, q, v), tt, mode)[4]
                return mu[i] - abs(hold[k])
        ev.terminal, ev.direction = True, -1
        events.append(ev)
    return events


def _surface_sides(plant, q, v, sides, crossed):
    """The side of each switching surface at a restart: the sign of its function where that is not 0,
    except for the surfaces just crossed (``crossed``), which keep the side they were crossed to (at
    the event the function is zero to round-off, of either sign)."""
    g = plant.switching(q, v)
    new = sides.copy()
    for i in np.flatnonzero(g != 0.0):
        if i not in crossed:
            new[i] = 1.0 if g[i] > 0 else -1.0
    return new


def _switching_events(plant, q_a, sides):
    """Terminal events where a force element's law changes branch (``Plant.switching``): surface i
    fires when its function leaves the side the state is on. One evaluation of all surfaces serves
    every event function at the same state (scipy calls them one by one)."""
    nv = plant.nv
    memo = {}

    def values(yy):
        key = yy[:2 * nv].tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = plant.switching(pin.integrate(plant.model, q_a, yy[:nv]), yy[nv:2 * nv])
        return memo[key]

    events = []
    for i, side in enumerate(sides):
        def ev(tt, yy, i=i):
            return values(yy)[i]
        ev.terminal, ev.direction = True, -side
        events.append(ev)
    return events


def _switch_mode(plant, mode, fired, y_end, q_a, t, u_fn, nv):
    """The mode after the events ``fired`` (positions in ``plant.coulomb_index``): a stuck joint
    whose load reached its limit slides in the load's direction (and is not re-stuck at the
    restart: returned as ``released``); a sliding joint that stopped is left for the restart's
    stick test (mode 0)."""
    mode = mode.copy()
    released = []
    q = pin.integrate(plant.model, q_a, y_end[:nv])
    v = y_end[nv:2 * nv]
    hold = None
    stuck = list(plant.coulomb_index[mode[plant.coulomb_index] == 0])
    for k in fired:
        i = int(plant.coulomb_index[k])
        if mode[i] != 0:
            mode[i] = 0.0           # stopped: the restart decides stick or reverse
        else:
            if hold is None:
                hold = plant.evaluate_stick(q, v, u_fn(t, q, v), t, mode)[4]
            mode[i] = -np.sign(hold[stuck.index(i)]) or 1.0
            released.append(i)
    return mode, tuple(released)


def _check_rk4_stiffness(plant, q0, dt):
    """Refuse an RK4 step beyond its stability limit for the joint friction (stiff with Coulomb's
    regularised law: rate ~ mu / (v_eps M)); it would chatter at ~v_eps instead of resting."""
    if not plant.friction:
        return
    D = plant.rest_damping() if hasattr(plant, "rest_damping") else None   # friction elements included
    if D is None:
        D = -dynamics.friction_law_jacobian(np.zeros(plant.model.nv), np.asarray(plant.model.damping),
                                            np.asarray(plant.model.friction), plant.v_eps)
    if not np.any(D):
        return
    basis = None
    if getattr(plant, "constraints", None):  # the constrained motion's inertia (see friction_stiffness)
        import scipy.linalg
        basis = scipy.linalg.null_space(plant.constraint_matrix(q0))
    rate = dynamics.friction_stiffness(plant.model, plant.data, q0, plant.v_eps, basis, D=D)
    if dt * rate > dynamics.RK4_STABILITY:
        raise ZooError(f"dt = {dt:g} s is beyond RK4's stability limit {dynamics.RK4_STABILITY / rate:.3g} s for "
                       f"this joint friction (rate {rate:.3g} 1/s); use a smaller dt, the adaptive integrator, "
                       f"or a larger Coulomb width v_eps")


def segment_end(segment, k) -> int:
    """The step index where the held input segment of step k ends (the next segment's first step,
    or the last index of the grid)."""
    n = len(segment)
    k_end = k + 1
    while k_end < n - 1 and segment[k_end] == segment[k]:
        k_end += 1
    return k_end


def _kernel_segment(compiled, plant, steps, segment, on_grid, k, u_held, state, record):
    """RK4 steps k, k+1, ... of one held input segment in the compiled kernel (``kernel``). Records
    the samples on the grid before each step, as the Python loop does. Returns the index of the
    segment's last step end (the next loop index), or None when a step diverged: the state and record
    are then those before that step (state["step"]), which the Python loop redoes to report it."""
    k_end = segment_end(segment, k)
    damping, coulomb, v_eps = kernel.friction_arrays(plant)
    desc = kernel.describe(plant)
    tau = (plant.B @ u_held)[None]
    Q = np.ascontiguousarray(state["q"], dtype=float)[None].copy()
    V = np.ascontiguousarray(state["v"], dtype=float)[None].copy()
    W = np.ascontiguousarray(state["W"], dtype=float)[None].copy()
    while k < k_end:
        k1 = min(k_end, k + kernel.CHUNK)
        hs = np.diff(steps[k:k1 + 1])
        ts = steps[k:k1]
        rel = np.flatnonzero(on_grid[k:k1])
        pm = kernel.prescribed_table(plant, ts, hs) if desc.prescribed else None
        Qr, Vr, Wr, Er, fail = compiled.rk4(Q, V, W, tau, damping[None], None if coulomb is None else coulomb[None],
                                            v_eps, hs, rel, energy=True, max_speed=MAX_SPEED, desc=desc, ts=ts,
                                            pm=pm)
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


def _integrate(plant, q0, v0, t_final, inputs, dt, integrator, rtol, atol, max_step, input_breaks, step_breaks,
               box=None):
    grid, steps, on_grid = _time_grid(t_final, dt, step_breaks)
    # index of the input segment (held value) each step starts in
    segment = np.searchsorted(np.array([0.0] + input_breaks), steps + TIME_EPS, side="right") - 1

    rhs = _RHS(plant)
    nv = plant.nv
    box = {} if box is None else box
    record = box["record"] = _Record(len(grid), plant.nq, nv, plant.nu)
    state = box["state"] = {"q": q0.copy(), "v": v0.copy(), "W": np.zeros(3)}
    u_held = None

    def u_of(t, q, v):
        u = inputs(t, q, v)
        try:
            return plant.check_input(u)
        except StateError:
            if np.all(np.isfinite(q)) and np.all(np.isfinite(v)) and np.max(np.abs(v)) < MAX_SPEED:
                raise
            names, shown = _offending(plant.model, np.zeros(plant.nv), v)
            raise _Stop(t, f"the inputs are not finite; {shown}", names) from None

    def push(t, q, v, W, u):
        record.push(t, q, v, u, W)

    def current_u(t, q, v):
        if inputs.hold:
            return u_held
        return u_of(t, q, v)

    if integrator == "rk4":
        current_seg = -1
        compiled = kernel.for_plant(plant, inputs.hold)   # None: the Python loop below does every step
        box["path"] = ("compiled RK4 kernel" if compiled is not None
                       else f"Python RK4 ({kernel.why_not(plant, inputs.hold)})")
        k = -1
        while k < len(steps) - 1:
            k += 1
            t = steps[k]
            state["t"], state["step"] = t, k
            q, v, W = state["q"], state["v"], state["W"]
            if inputs.hold and segment[k] != current_seg:
                u_held = u_of(t, q, v)
                current_seg = segment[k]
                if compiled is not None and k < len(steps) - 1:
                    done = _kernel_segment(compiled, plant, steps, segment, on_grid, k, u_held, state, record)
                    if done is not None:       # else it diverged at step k: the Python step below reports it
                        k = done - 1
                        continue
                    k, t = state["step"], state["t"]
                    q, v, W = state["q"], state["v"], state["W"]
            if on_grid[k] or k == len(steps) - 1:
                push(t, q, v, W, current_u(t, q, v))
            if k == len(steps) - 1:
                break
            h = steps[k + 1] - t
            y = np.concatenate([np.zeros(nv), v, W])
            f = lambda tt, yy: rhs(tt, yy, q, current_u)  # noqa: E731
            k1 = f(t, y)
            k2 = f(t + h / 2, y + h / 2 * k1)
            k3 = f(t + h / 2, y + h / 2 * k2)
            # the last stage at the step's end, seen from inside the step: a force element that
            # switches there (a push starting at a breakpoint) must not act on the step before it
            k4 = f(np.nextafter(t + h, t), y + h * k3)
            y1 = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            if _diverging(y1, nv):  # the state stays the one before this step
                names, shown = _offending(plant.model, y1[:nv], y1[nv:2 * nv])
                raise _Stop(t, f"the step of h = {h:.3g} s from t = {t:.6g} s ends not finite or faster "
                            f"than {MAX_SPEED:g} rad/s or m/s: {shown}", names)
            state["q"] = pin.integrate(plant.model, q, y1[:nv])
            state["v"] = y1[nv:2 * nv]
            state["W"] = y1[2 * nv:]
    else:
        # scipy's DOP853 drives the compiled right-hand side when the plant is eligible
        compiled = kernel.for_plant(plant)
        if compiled is not None:
            rhs = _RHS(plant, compiled)
        box["path"] = ("Python DOP853, compiled right-hand side" if compiled is not None
                       else f"Python DOP853 ({kernel.why_not(plant)})")
        exact = getattr(plant, "exact_coulomb", False)
        mode = np.sign(v0) if exact else None  # stuck (0) where v0 = 0: decided at the first restart
        if exact:
            mode[np.setdiff1d(np.arange(nv), plant.coulomb_index)] = 0.0
        n_events, n_same = 0, 0
        n_switch = plant.switching(q0, v0).size
        # the side (+1 / -1) of each switching surface the state is on; flipped when it is crossed
        sides = np.where(plant.switching(q0, v0) < 0, -1.0, 1.0) if n_switch else np.zeros(0)
        crossed = ()
        bounds = np.concatenate([[0.0], step_breaks, [t_final]])
        bound_segment = np.searchsorted(np.array([0.0] + input_breaks), bounds + TIME_EPS, side="right") - 1
        current_seg = -1
        for s in range(len(bounds) - 1):
            ta, tb = bounds[s], bounds[s + 1]
            if inputs.hold and bound_segment[s] != current_seg:
                u_held = u_of(ta, state["q"], state["v"])
                current_seg = bound_segment[s]
            rec = grid[(grid >= ta - TIME_EPS) & (grid < tb - TIME_EPS)]
            if s == len(bounds) - 2:
                rec = grid[(grid >= ta - TIME_EPS)]
            t = ta
            released = ()
            while True:
                state["t"], state["step"] = t, len(record["t"])
                if exact:  # (re)decide the stick-slip mode: stuck joints re-checked at every restart
                    stuck = [i for i in plant.coulomb_index if mode[i] == 0 and i not in released]
                    state["v"][stuck] = 0.0
                    mode = plant.stick_slip_mode(state["q"], state["v"], current_u(t, state["q"], state["v"]),
                                                 t, mode, candidates=stuck)
                    released = ()
                q_a = state["q"]
                y0 = np.concatenate([np.zeros(nv), state["v"], state["W"]])
                events = []
                if rhs.chart_jac:  # revolute/continuous/prismatic charts are global: no restart needed
                    def leave_chart(tt, yy):
                        return CHART_RADIUS - np.max(np.abs(yy[:nv]))
                    leave_chart.terminal = True
                    events.append(leave_chart)
                if n_switch:
                    sides = _surface_sides(plant, q_a, state["v"], sides, crossed)
                    events += _switching_events(plant, q_a, sides)
                n_chart = len(events)
                if exact:
                    events += _stick_slip_events(plant, rhs, q_a, mode, current_u)
                m = mode if exact else None
                inside = np.nextafter(tb, ta)  # stages at tb are the left limit (see the RK4 step)
                sol = solve_ivp(lambda tt, yy: rhs(min(tt, inside), yy, q_a, current_u, m), (t, tb), y0,
                                method="DOP853", rtol=rtol, atol=atol, dense_output=True, events=events or None,
                                max_step=max_step)
                yend = sol.y[:, -1]
                failed = sol.status < 0 or _diverging(yend, nv)
                t_end = sol.t[-1]
                crossed = ()
                if n_switch and sol.status == 1:
                    first = n_chart - n_switch
                    crossed = tuple(k - first for k in range(first, n_chart) if len(sol.t_events[k]))
                    sides[list(crossed)] *= -1.0
                    n_same = n_same + 1 if crossed and t_end - t <= TIME_EPS else (0 if crossed else n_same)
                    if n_same > MAX_EVENTS_AT_ONE_TIME:
                        raise ZooError(f"a force element switches {n_same} times at t = {t_end:.9g} s without "
                                       f"advancing (a Zeno point of a contact or end stop); use the RK4 integrator")
                if exact and sol.status == 1:
                    fired = [k - n_chart for k in range(n_chart, len(events)) if len(sol.t_events[k])]
                    mode, released = _switch_mode(plant, mode, fired, sol.y[:, -1], q_a, t_end, current_u, nv)
                    n_events += 1
                    if t_end - t <= TIME_EPS:
                        n_same += 1
                        if n_same > MAX_EVENTS_AT_ONE_TIME:
                            raise ZooError(f"stick-slip friction switches mode {n_same} times at t = {t_end:.9g} s "
                                           f"without advancing (a Zeno point); use the regularised law")
                    else:
                        n_same = 0
                for tr in rec[(rec >= t - TIME_EPS) & (rec <= t_end + TIME_EPS)]:
                    if len(record["t"]) and tr <= record["t"][-1] + TIME_EPS:
                        continue
                    yy = sol.sol(tr)
                    if failed and _diverging(yy, nv):  # a failed solve: keep its good samples only
                        break
                    qq = pin.integrate(plant.model, q_a, yy[:nv])
                    push(tr, qq, yy[nv:2 * nv], yy[2 * nv:], current_u(tr, qq, yy[nv:2 * nv]))
                if failed:
                    state["step"] = len(record["t"])
                    names, shown = _offending(plant.model, yend[:nv], yend[nv:2 * nv])
                    why = sol.message if sol.status < 0 else f"not finite or faster than {MAX_SPEED:g} rad/s or m/s"
                    raise _Stop(t_end, f"the adaptive integration failed ({why}); {shown}", names)
                state["q"] = pin.integrate(plant.model, q_a, yend[:nv])
                state["v"] = yend[nv:2 * nv]
                state["W"] = yend[2 * nv:]
                t = t_end
                if t >= tb - TIME_EPS:
                    break
    out = _finish(plant, record)
    if integrator != "rk4" and getattr(plant, "exact_coulomb", False):
        out["stick_slip_events"] = n_events
    return out
