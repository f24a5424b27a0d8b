"""walking_leg: the paper's kinematics (eqs. 9, 11-17) and dynamics terms (eqs. 21, 23, 24) against
Pinocchio, in the cross-check's "quantity" shape (term, printed, reference function), classified
here directly: agrees / paper typo / unreadable / unexplained (the generic cross-check of branch i7
classifies the same data once it is merged).

Tolerance 1e-9 relative to each term's scale (max |reference| over the states, floor 1e-3 of the
group's): both sides are double-precision evaluations of the same geometry (~1e-15); the
smallest real discrepancy here (a printed 0 for L4 S234 ~ 0.01 m) is ~1e-2."""
import math

import numpy as np
import pytest
import sympy as sp

import lagrangian_zoo as lz
from lagrangian_zoo.mechanisms import walking_leg as W

TOL = 1e-9
N_STATES = 12


def _classify():
    mech = lz.load("walking_leg")
    rows, refs = W.printed_term_data()
    rng = np.random.default_rng(17)
    names = W.COORDINATES.names
    states = []
    for _ in range(N_STATES):
        values = {}
        for n in names:
            lo, hi = W.TERM_RANGES.get(n, (-1.0, 1.0) if n.startswith("R0") else (-math.pi, math.pi))
            values[n] = rng.uniform(lo, hi)
            values["d" + n] = rng.uniform(-5, 5)
        states.append(values)
    params = {k: float(v) for k, v in mech.params.items()}
    out = {}
    for name, printed, eq, ref, unreadable, corrected, _reason in rows:
        reference = np.array([refs[ref](mech, v) for v in states])
        scale = max(np.abs(reference).max(), 1e-3)

        def err(text):
            if text is None:
                return math.inf
            expr = sp.sympify(text)
            syms = sorted(expr.free_symbols, key=str)
            f = sp.lambdify(syms, expr, "numpy")
            vals = np.array([float(f(*[{**params, **v}[str(s)] for s in syms])) for v in states])
            return np.abs(vals - reference).max() / scale

        e_printed, e_corrected = err(printed), err(corrected)
        if printed is not None and e_printed < TOL:
            status = "agrees"
        elif printed is not None and e_corrected < TOL:
            status = "paper typo"
        elif printed is None and unreadable and e_corrected < TOL:
            status = "unreadable"
        else:
            status = "unexplained"
        out[name] = (status, e_printed, e_corrected, eq)
    return out


@pytest.fixture(scope="module")
def table():
    return _classify()


EXPECTED = {
    "paper typo": {"A_41", "G_11", "G_22", "b12", "b13", "b14", "b31", "b41", "b25", "b36", "b37"},
    "unreadable": {"A10_31", "A10_32", "A10_33", "h11", "h22", "h23", "h24", "h33", "h34",
                   "A_21", "A_22", "A_31", "A_32", "A_42", "G_23", "G_32", "G_42", "G_43",
                   "b26", "b27", "b35", "b45", "b46", "b47"},
}


def test_every_term_is_explained(table):
    statuses = {k: v[0] for k, v in table.items()}
    assert "unexplained" not in statuses.values(), {k: v for k, v in table.items() if v[0] == "unexplained"}
    for status, names in EXPECTED.items():
        assert {k for k, s in statuses.items() if s == status} == names, status
    assert len(table) == 9 + 3 + 9 + 27 + 12 + 12 + 10 + 12 + 12 + 28
    print("\n".join(f"{k:10s} {v[0]:12s} printed {v[1]:.1e} corrected {v[2]:.1e}  {v[3]}" for k, v in table.items()))


def test_typos_are_real_discrepancies(table):
    """Each paper typo's printed form is far from the reference (not round-off): > 1e-3 relative."""
    for name, (status, e_printed, _, _) in table.items():
        if status == "paper typo":
            assert e_printed > 1e-3, name
