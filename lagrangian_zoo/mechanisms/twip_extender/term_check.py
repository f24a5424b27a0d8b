"""twip_extender's own term check: every printed quantity against Pinocchio at random states, and
the count per reading of eq. 9's ambiguous bracket.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .model import NAMES
from .paper import infer_constants, printed_terms
from .paper_terms import DPHI, ENERGY_CORRECTIONS, ENERGY_PRINTED, T_2L_INSIDE, jib_definition, sympy_namespace
from .reference import _inertias, reference_quantities

TERM_TOLERANCE = 1e-9   # relative to the term's largest reference magnitude over the states


@lru_cache(maxsize=None)
def _numeric(text, which: str):
    """A numpy function f(values dict) of a printed or corrected text: the constants are those
    inferred from the printed energies (``which`` = "printed"; C8 takes eq. 21's value, the first of
    its conflict) or from the corrected ones ("corrected"); J_IB and dphi as in the transcription."""
    import sympy as sp
    from ...symbolic import parse
    ns = sympy_namespace()
    inf = infer_constants(corrected=(which == "corrected"))
    consts = {ns[k]: v for k, v in inf["values"].items()}
    consts.update({ns[k]: v[0] for k, v in inf["conflicts"].items()})
    expr = parse(text, ns).subs(consts).subs({ns["JIB"]: parse(jib_definition(), ns),
                                               ns["dphi"]: parse(DPHI, ns)})
    syms = sorted(expr.free_symbols, key=str)
    f = sp.lambdify(syms, expr, "numpy")
    names = [str(s) for s in syms]
    return lambda values: float(f(*[values[n] for n in names])) if names else float(expr)


def sample_values(mech, n: int, seed: int = 0) -> list[dict]:
    """Random states: angles within +-0.8 rad, Q within the stroke, rates within +-2 /s,
    accelerations within +-5 /s^2, inputs within +-5 N m or N (seeded)."""
    rng = np.random.default_rng(seed)
    lo, hi = mech.params["Qmin"], mech.params["Qmax"]
    out = []
    for _ in range(n):
        v = dict(mech.params)
        for name in NAMES:
            v[name] = rng.uniform(lo, hi) if name == "Q" else rng.uniform(-0.8, 0.8)
            v["d" + name] = rng.uniform(-2, 2)
            v["dd" + name] = rng.uniform(-5, 5)
        for u in ("TL", "TR", "Tm", "Fa", "Fd"):
            v[u] = rng.uniform(-5, 5)
        out.append(v)
    return out


def check_terms(mech=None, n_states: int = 40, seed: int = 0) -> list[dict]:
    """Every printed quantity against Pinocchio (``reference_quantities``) at random states.

    Each row: name, equation, status ("agrees" | "paper typo" | "modelling assumption" |
    "unexplained"), err_printed, err_corrected (max relative error over the states; None when
    unreadable / no correction), and the texts. Classification as for the other cross-checks:
    agrees if the printed term agrees; else the correction's kind if the corrected term agrees;
    else unexplained.
    """
    from ...mechanism import load
    mech = mech or load("twip_extender")
    inertias = _inertias(mech)
    samples = {}
    for kind in ("all", "straight"):
        states = sample_values(mech, n_states, seed)
        if kind == "straight":
            for st in states:
                st["ddeltaR"] = st["ddeltaL"]
        samples[kind] = (states, [reference_quantities(mech, st, inertias) for st in states])
    rows = []
    for t in printed_terms():
        states, refs = samples[t["sampling"]]
        ref = np.array([r[t["name"]] for r in refs])
        scale = max(np.abs(ref).max(), 1e-300)

        def err(text, which):
            if text is None:
                return None
            f = _numeric(text, which)
            return float(np.abs(np.array([f(s) for s in states]) - ref).max() / scale)

        ep, ec = err(t["printed"], "printed"), err(t["corrected"], "corrected")
        if ep is not None and ep < TERM_TOLERANCE:
            status = "agrees"
        elif ec is not None and ec < TERM_TOLERANCE:
            status = t["status"] if t["status"] != "agrees" else "paper typo"
            if t["unreadable"]:
                status = "unreadable"
        else:
            status = "unexplained"
        rows.append({**t, "status": status, "err_printed": ep, "err_corrected": ec})
    return rows


def reading_counts(n_states: int = 20) -> dict:
    """The rule for an ambiguous transcription: {reading: {status: count}} of ``check_terms`` for each
    reading of eq. 9's unclosed bracket ("J outside" = the transcription used, "J inside" =
    ``T_2L_INSIDE`` with its correction), so that the model card can list both."""
    outside = ENERGY_PRINTED["T_2l"]
    out = {}
    try:
        for label, text, corr in (("J outside", outside[1], None),
                                  ("J inside", T_2L_INSIDE, (outside[1], "1/2 J_2l theta2'^2 inside M_2l's bracket "
                                                                         "(it would be multiplied by the mass)."))):
            ENERGY_PRINTED["T_2l"] = (outside[0], text)
            if corr is None:
                ENERGY_CORRECTIONS.pop("T_2l", None)
            else:
                ENERGY_CORRECTIONS["T_2l"] = corr
            infer_constants.cache_clear()
            _numeric.cache_clear()
            counts: dict = {}
            for r in check_terms(n_states=n_states):
                counts[r["status"]] = counts.get(r["status"], 0) + 1
            out[label] = counts
    finally:
        ENERGY_PRINTED["T_2l"] = outside
        ENERGY_CORRECTIONS.pop("T_2l", None)
        infer_constants.cache_clear()
        _numeric.cache_clear()
    return out
