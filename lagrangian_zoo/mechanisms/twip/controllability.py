"""twip: the fast model of ``lagrangian-zoo controllability twip`` (the hand-derived flow)."""
from __future__ import annotations

import math

import numpy as np

from .derivation import symbolic_parameters, symbolic_reduced_model
from .model import TAU_MAX

_SYMBOLIC = {}


def accessibility_model(mech) -> dict:
    """The controllability CLI's fast model: the hand-derived flow (checked against Pinocchio in
    tests/test_twip.py) in the state (x, y, theta, s, alpha, v, omega, alpha_dot), s = r (theta_r +
    theta_l)/2 the distance rolled. theta - r (theta_r - theta_l)/d is conserved by every motion (an
    integral of the rolling constraints), so it is not a state. Scales (for the central
    differences): lengths l, time 1/sqrt(g/l), inputs the torque limit."""
    import sympy as sp
    key = (mech.variant, tuple(sorted(mech.params.items())))
    if key not in _SYMBOLIC:
        Mr, br, Br, sy = symbolic_reduced_model(mech.variant)
        vals = {sp.Symbol(k): v for k, v in symbolic_parameters(mech).items()}
        Minv = Mr.subs(vals).inv()
        drift = -(Minv * br.subs(vals))
        inp = Minv * Br.subs(vals)
        args = [sy["theta"], sy["alpha"], sy["v"], sy["omega"], sy["alpha_dot"]]
        _SYMBOLIC[key] = (sp.lambdify(args, drift, "numpy"), sp.lambdify(args, inp, "numpy"))
    fdrift, finp = _SYMBOLIC[key]

    def drift(x):
        th, al, v, w, ad = x[2], x[4], x[5], x[6], x[7]
        return np.concatenate([[v * np.cos(th), v * np.sin(th), w, v, ad],
                               np.asarray(fdrift(th, al, v, w, ad), dtype=float).ravel()])

    def input_field(k):
        def gk(x):
            col = np.asarray(finp(x[2], x[4], x[5], x[6], x[7]), dtype=float)[:, k]
            return np.concatenate([np.zeros(5), col])
        return gk
    p = mech.params
    tscale = math.sqrt(p["l"] / p["g"])
    L = p["l"]
    r = p["r"]

    def to_state(pp, nu):
        return np.array([pp[0], pp[1], pp[2], r * (pp[3] + pp[4]) / 2, pp[5], *nu], dtype=float)
    return {"fields": {"f": drift, "g1": input_field(0), "g2": input_field(1)},
            "names": ("x", "y", "theta", "s", "alpha", "v", "omega", "alpha_dot"), "to_state": to_state,
            "scales": np.array([L, L, 1.0, L, 1.0, L / tscale, 1 / tscale, 1 / tscale]), "time_scale": tscale,
            "input_scales": np.array([TAU_MAX, TAU_MAX]),
            "source": "hand-derived flow (sympy), checked against Pinocchio's reduced dynamics"}
