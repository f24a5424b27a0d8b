"""Divergence of a single-trajectory run (``simulate``): what counts as divergence (a non-finite
state, a speed above MAX_SPEED, a singular constraint system, an energy balance off by more than
BALANCE_LIMIT), and the one error, or partial result, that reports it with the time, the step and
the offending coordinates."""
from __future__ import annotations

import numpy as np

from .. import dynamics
from ..errors import DivergenceError
from .recording import finish

# [rad/s or m/s] A speed beyond this is taken as divergence: no mechanism of the zoo comes within
# orders of magnitude of it (a wheel at 1e6 rad/s turns 160,000 times a second), and a state that
# reaches it has left the accuracy of any step the integrators take.
MAX_SPEED = 1e6
REMEDY = "reduce dt, use the adaptive integrator, or check the inputs and parameters"


class Stop(Exception):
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


def diverging(y, nv) -> bool:
    return not np.all(np.isfinite(y)) or np.abs(y[nv:2 * nv]).max() > MAX_SPEED


def offending(model, delta, v):
    """(names, text) of the velocity coordinates whose chart step or velocity is non-finite or whose
    speed exceeds MAX_SPEED; the three fastest when none is (a collapse without a blow-up)."""
    names = velocity_names(model)
    bad = ~np.isfinite(delta) | ~np.isfinite(v) | (np.abs(np.nan_to_num(v, nan=np.inf)) > MAX_SPEED)
    idx = np.flatnonzero(bad)
    if idx.size == 0:
        idx = np.argsort(-np.abs(np.nan_to_num(v)))[:3]
    return [names[i] for i in idx], ", ".join(f"{names[i]} (v = {v[i]:.3g})" for i in idx)


def stopped(plant, box, exc, keep_partial):
    """A diverged run: the partial result (keep_partial), or DivergenceError carrying it."""
    record, state = box["record"], box["state"]
    t, step = state.get("t", 0.0), state.get("step", 0)
    if isinstance(exc, Stop):
        t, what, names, remedy = exc.t, exc.what, exc.names, REMEDY
    else:  # LinAlgError / LinAlgWarning from the constraint solve
        names = _singular_coordinates(plant, state["q"])
        what = (f"the constrained dynamics are singular: the motion of {', '.join(names)} meets no inertia "
                "within the constraints (the KKT matrix [[M, A^T], [A, 0]] has a null vector there)")
        remedy = "give the bodies these coordinates move a mass and an inertia, or constrain them"
    partial = finish(plant, record) if len(record["t"]) else None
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


def check_balance(plant, res, keep_partial, kinetic=None):
    """The result, or (from the first sample past BALANCE_LIMIT) a DivergenceError / partial result."""
    found = _breach(plant, res, kinetic)
    if found is None:
        return res
    k, balance, scale = found
    names, shown = offending(plant.model, np.zeros(plant.nv), res["v"][k])
    message = (f"simulation diverged at t = {res['t'][k]:.6g} s (sample {k}): the energy balance broke down, "
               f"|E - E(0) - W| = {balance:.3g} J against an energy scale of {scale:.3g} J (more than "
               f"{BALANCE_LIMIT:.0%}); fastest: {shown}; {REMEDY}")
    partial = _head(res, k)
    partial["diverged"] = message
    if keep_partial:
        return partial
    raise DivergenceError(message + f"; keep_partial=True (--keep-partial) keeps the trajectory up to "
                          f"t = {res['t'][k - 1]:.6g} s", t=float(res["t"][k]), step=k, coordinates=names,
                          partial=partial)
