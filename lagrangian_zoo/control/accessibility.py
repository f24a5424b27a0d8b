"""Nonlinear controllability: Lie brackets of a control-affine system x' = f(x) + sum_i g_i(x) u_i
and the rank of its accessibility distribution.

The accessibility distribution is spanned by f, the g_i and all their iterated Lie brackets
[X, Y](x) = DY(x) X(x) - DX(x) Y(x). If its rank at x is n (the state dimension), the system is
locally accessible there (the reachable set from x has nonempty interior; Sussmann and Jurdjevic's
rank condition). The brackets generated here are left-nested, [X1, [X2, ... [X_{k-1}, X_k]]] with
each X_j one of f, g_1, ..., which span the same distribution as all brackets (Jacobi identity).

Two evaluations:
  ``numeric``: vector fields as Python functions (e.g. a mechanism's flow from Pinocchio); the
      directional derivative DY(x) X(x) by a central difference along X(x)/|X(x)| with a step that
      grows with the nesting depth (each level differentiates the previous one's round-off; see
      ``STEPS``); ranks are decided on singular values relative to the largest, with the gap shown;
  ``symbolic``: sympy matrices of expressions in the state symbols; exact brackets (the test case:
      the chained form of the slides, rank 5).
"""
from __future__ import annotations

import itertools

import numpy as np

from ..errors import ZooError

# Step of the fourth-order central difference per nesting depth (depth 2 = one bracket): truncation
# ~ step^4 (fifth derivative), round-off ~ (error of the level below) / step. Fields of order one
# (scale the state and time: ``scaled_fields``) then have brackets accurate to ~1e-12, 1e-8 and
# 1e-6 at depths 2, 3 and 4.
STEPS = {2: 1e-3, 3: 1e-2, 4: 3e-2, 5: 6e-2}
RANK_RTOL = 1e-5
ZERO_RTOL = 1e-7  # a bracket below this times the largest of its depth is taken as zero


def _directional(Y, X, x, step):
    """DY(x) X(x): fourth-order central difference along X(x)/|X(x)|, times |X(x)|."""
    d = X(x)
    nd = np.linalg.norm(d)
    if nd == 0:
        return np.zeros_like(d)
    e = d / nd
    return nd * (8 * (Y(x + step * e) - Y(x - step * e)) - (Y(x + 2 * step * e) - Y(x - 2 * step * e))) / (12 * step)


def bracket(X, Y, step: float):
    """The vector field [X, Y] (a function of x), by central differences of step ``step``."""
    return lambda x: _directional(Y, X, x, step) - _directional(X, Y, x, step)


def _name(parts):
    s = parts[-1]
    for p in reversed(parts[:-1]):
        s = f"[{p},{s}]"
    return s


def _levels(fields, x, max_depth, steps):
    """Yield (depth, {key: value at x}) for depth 1, 2, ..., max_depth (left-nested brackets)."""
    names = list(fields)
    funcs = {(k,): fields[k] for k in names}
    values = {(k,): np.asarray(fields[k](x), dtype=float) for k in names}
    yield 1, dict(values)
    level = [(k,) for k in names]
    for depth in range(2, max_depth + 1):
        if depth not in steps:
            raise ZooError(f"bracket depth {depth} is beyond what central differences resolve (max {max(steps)})")
        new_level = {}
        for head, tail in itertools.product(names, level):
            if len(tail) == 1 and head == tail[0]:
                continue  # [X, X] = 0
            key = (head,) + tail
            funcs[key] = bracket(fields[head], funcs[tail], steps[depth])
            new_level[key] = np.asarray(funcs[key](x), dtype=float)
        level = list(new_level)
        yield depth, new_level


def accessibility(fields: dict, x, max_depth: int = 4, rtol: float = RANK_RTOL, stop_at_full: bool = True):
    """Rank of the accessibility distribution at x, from numeric brackets.

    fields: {name: fn(x) -> (n,)}, the drift first (e.g. {"f": f, "g1": g1, "g2": g2}).
    Brackets that vanish to round-off (|value| < ZERO_RTOL x the largest bracket of the same depth:
    analytically zero ones, such as [g1, g2] for inputs that do not depend on the velocities) are
    left out; the others are scaled to unit length and each state row to unit largest entry
    (neither changes the rank) before the singular values are taken; those above ``rtol``
    (relative to the largest) count. With ``stop_at_full`` no deeper level is computed once the
    rank is n.
    Returns a dict: rank, n, depth (the depth at which that rank was first reached),
    singular_values (relative to the largest) and brackets (name -> value at x, those kept).
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    kept = {}
    rank, sv, depth_reached = 0, np.zeros(0), 1
    for depth, level in _levels(fields, x, max_depth, STEPS):
        biggest = max((np.linalg.norm(v) for v in level.values()), default=0.0)
        for k, v in level.items():
            nv_ = np.linalg.norm(v)
            if nv_ > 0 and nv_ > ZERO_RTOL * biggest:
                kept[k] = v
        if kept:
            r, sv = _rank(list(kept.values()), rtol)
            if r > rank:
                rank, depth_reached = r, depth
        if stop_at_full and rank == n:
            break
    return {"rank": rank, "n": n, "depth": depth_reached, "singular_values": sv.tolist(),
            "brackets": {_name(k): v for k, v in kept.items()}}


def _rank(vectors, rtol):
    """Rank of the vectors after scaling each to unit length and each state row to unit largest
    entry (neither changes the rank; both keep fields of very different sizes, e.g. a yaw
    acceleration per N m of 1e3 next to a position rate of 1, from hiding each other)."""
    V = np.column_stack(vectors)
    norms = np.linalg.norm(V, axis=0)
    V = V[:, norms > 0] / norms[norms > 0]
    rows = np.abs(V).max(axis=1) if V.size else np.ones(0)
    V = V[rows > 0] / rows[rows > 0, None]
    s = np.linalg.svd(V, compute_uv=False) if V.size else np.zeros(0)
    if s.size == 0 or s[0] == 0:
        return 0, s
    rel = s / s[0]
    return int(np.sum(rel > rtol)), rel


def scaled_fields(fields: dict, scales, time_scale: float = 1.0, input_scales=None) -> dict:
    """The same system in y = x / scales and tau = t / time_scale, inputs u = input_scales * w:
    f~(y) = time_scale f(scales y) / scales, g~_k = time_scale input_scales[k] g_k(scales y) / scales.
    A diagonal change of coordinates and of time and input units: the ranks do not change, but
    fields of order one make the central differences of ``accessibility`` accurate."""
    sc = np.asarray(scales, dtype=float)
    names = list(fields)
    ins = np.ones(len(names) - 1) if input_scales is None else np.asarray(input_scales, dtype=float)
    out = {}
    for i, k in enumerate(names):
        factor = time_scale * (1.0 if i == 0 else ins[i - 1])
        out[k] = (lambda F, a: (lambda y: a * F(y * sc) / sc))(fields[k], factor)
    return out


# ---- symbolic (sympy) ------------------------------------------------------------------------

def lie_bracket_symbolic(X, Y, state):
    """[X, Y] = (dY/dx) X - (dX/dx) Y for sympy column matrices X, Y over the symbols ``state``."""
    import sympy as sp
    xs = sp.Matrix(state)
    return sp.simplify(Y.jacobian(xs) * X - X.jacobian(xs) * Y)


def accessibility_symbolic(fields: dict, state, at: dict | None = None, max_depth: int = 4):
    """(rank at the point ``at`` (or generic rank if None), {name: bracket}) of sympy fields."""
    import sympy as sp
    names = list(fields)
    exprs = {(k,): sp.Matrix(fields[k]) for k in names}
    level = [(k,) for k in names]
    for _ in range(2, max_depth + 1):
        new = []
        for head, tail in itertools.product(names, level):
            if len(tail) == 1 and head == tail[0]:
                continue
            key = (head,) + tail
            exprs[key] = lie_bracket_symbolic(exprs[(head,)], exprs[tail], state)
            new.append(key)
        level = new
    D = sp.Matrix.hstack(*exprs.values())
    if at is not None:
        D = D.subs(at)
    return D.rank(), {_name(k): v for k, v in exprs.items()}


# ---- mechanisms ------------------------------------------------------------------------------

def mechanism_fields(mech, coordinates=None, friction: bool = False):
    """(fields, state names, to_state, C) of a mechanism's flow in x = (z, nu), z = C p (all paper
    coordinates by default, or combinations as ``control.reduced_linearization.coordinate_selection`` takes):
    drift f(x) = flow at u = 0 and input fields g_k(x) = flow(e_k) - flow(0) (exact: the flow is
    affine in u). p is rebuilt from z by the pseudo-inverse of C: valid when the left-out
    directions do not enter the flow (``linearize_reduced`` checks this at the equilibrium)."""
    from .reduced_linearization import ReducedModel, coordinate_selection
    rm = ReducedModel(mech, friction)
    names, C = coordinate_selection(rm.cmap, coordinates)
    Cp = np.linalg.pinv(C)
    nz, nu_n = C.shape[0], rm.plant.nu

    def split(x):
        return Cp @ x[:nz], x[nz:]

    def flow(x, u):
        p, nu = split(x)
        pd, nud = rm.flow(p, nu, u)
        return np.concatenate([C @ pd, nud])
    zero = np.zeros(nu_n)
    fields = {"f": lambda x: flow(x, zero)}
    for k in range(nu_n):
        e = np.zeros(nu_n)
        e[k] = 1.0
        fields[f"g{k + 1}"] = (lambda e: (lambda x: flow(x, e) - flow(x, zero)))(e)

    def to_state(p, nu):
        return np.concatenate([C @ np.asarray(p, dtype=float), np.asarray(nu, dtype=float)])
    return fields, tuple(names) + tuple(rm.basis.names), to_state, C


def controllability_report(mech, at: str | None = None, n_states: int = 3, seed: int = 0, max_depth: int = 4,
                           friction: bool = False) -> dict:
    """Linear and nonlinear controllability of a mechanism (what ``lagrangian-zoo controllability``
    prints).

    linear: the Kalman rank at the equilibrium ``at`` (default: the control target or the first
    equilibrium) of (a) the full linearisation in Pinocchio's (dq, v) (``linearize``), (b) the
    paper coordinates and reduced velocities (``linearize_reduced``, all coordinates) with the
    functionals no input moves, and (c) the controller's coordinates (``SPEC.extras["control"]
    ["reduced"]["coordinates"]``) if declared.
    nonlinear: the rank of the accessibility distribution at the equilibrium (at rest) and at
    ``n_states`` random states (numpy default_rng(seed): coordinates uniform in +-1, reduced
    velocities normal with deviation 0.5), with the mechanism's accessibility model
    (``extras["control"]["accessibility"]``: fields, names, to_state, scales, time_scale,
    input_scales) if it has one, else central differences of its flow from Pinocchio.
    """
    data = mech.spec.extras.get("control") or {}
    at = at or data.get("target") or (sorted(mech.spec.equilibria)[0] if mech.spec.equilibria else None)
    if at is None:
        raise ZooError(f"{mech.name} declares no equilibria (SPEC.equilibria)")
    linear, red = _linear_ranks(mech, at, data, friction)
    make = data.get("accessibility")
    model = make(mech) if make is not None else _flow_model(mech, red, friction)
    samples = _accessibility_samples(mech, model, at, n_states, seed, max_depth)
    return {"mechanism": mech.name, "variant": mech.variant, "equilibrium": at, "linear": linear,
            "nonlinear": {"states": list(model["names"]), "source": model.get("source", ""), "max_depth": max_depth,
                          "samples": samples}}


def _linear_ranks(mech, at: str, data: dict, friction: bool) -> tuple[dict, object]:
    """The Kalman ranks at equilibrium ``at`` (full, reduced, and the controller's coordinates if
    declared; see ``controllability_report``), and the reduced linearisation."""
    from .linearize import linearize_mechanism
    from .reduced_linearization import linearize_reduced
    full = linearize_mechanism(mech, at, friction=friction)
    red = linearize_reduced(mech, at, friction=friction)
    linear = {"full": {"states": [f"dq{i}" for i in range(mech.model.nv)] + [f"v{i}" for i in range(mech.model.nv)],
                       "rank": full.controllability_rank(), "n": full.nx},
              "reduced": {"states": list(red.state_names), "rank": red.controllability_rank(), "n": red.nx,
                          "uncontrollable": red.uncontrollable_directions()}}
    coords = (data.get("reduced") or {}).get("coordinates")
    if coords is not None:
        coords = coords(mech) if callable(coords) else coords
        ctl = linearize_reduced(mech, at, coordinates=coords, friction=friction)
        linear["controller"] = {"states": list(ctl.state_names), "rank": ctl.controllability_rank(), "n": ctl.nx,
                                "uncontrollable": ctl.uncontrollable_directions(),
                                "open_loop_poles": [[float(z.real), float(z.imag)] for z in ctl.poles()]}
    return linear, red


def _flow_model(mech, red, friction: bool) -> dict:
    """The accessibility model of a mechanism that declares none: central differences of its flow
    from Pinocchio (``mechanism_fields``), scaled from the reduced linearisation ``red``."""
    fields, names, to_state, _ = mechanism_fields(mech, None, friction)
    # scales from the linearisation (ranks do not depend on them; the differences' accuracy does):
    # time 1 / (fastest open-loop pole), coordinates 1, velocities 1/time, inputs giving unit
    # accelerations in the scaled time
    poles = np.abs(red.poles())
    T = 1.0 / poles.max() if poles.max() > 1e-9 else 1.0
    n_z = len(names) - _nu_size(mech)
    col = np.linalg.norm(red.B[n_z:], axis=0)
    return {"fields": fields, "names": names, "to_state": to_state,
            "scales": np.concatenate([np.ones(n_z), np.full(len(names) - n_z, 1.0 / T)]), "time_scale": T,
            "input_scales": np.where(col > 0, 1.0 / (T * T * np.maximum(col, 1e-300)), 1.0),
            "source": "central differences of the Pinocchio flow"}


def _accessibility_samples(mech, model: dict, at: str, n_states: int, seed: int, max_depth: int) -> list[dict]:
    """The accessibility rank at the equilibrium ``at`` (at rest) and at ``n_states`` random states
    (default_rng(seed): coordinates uniform in +-1, reduced velocities normal, deviation 0.5)."""
    sf = scaled_fields(model["fields"], model["scales"], model["time_scale"], model.get("input_scales"))
    rng = np.random.default_rng(seed)
    n_p = len(mech.coordinates.names)
    k = _nu_size(mech)
    states = [("equilibrium " + at + " (at rest)", np.asarray(mech.spec.equilibria[at], dtype=float), np.zeros(k))]
    for i in range(n_states):
        states.append((f"random state {i + 1}", rng.uniform(-1, 1, n_p), rng.normal(0, 0.5, k)))
    samples = []
    for label, p, nu in states:
        x = model["to_state"](p, nu) / model["scales"]
        res = accessibility(sf, x, max_depth=max_depth)
        samples.append({"state": label, "paper_coordinates": p.tolist(), "reduced_velocities": nu.tolist(),
                        "rank": res["rank"], "n": res["n"], "depth": res["depth"],
                        "smallest_singular_values": res["singular_values"][-3:]})
    return samples


def _nu_size(mech) -> int:
    return len(mech.spec.reduced_velocities) if mech.spec.reduced_velocities else mech.model.nv
