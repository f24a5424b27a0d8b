"""twip_extender's paper: the citation, the constants C3 ... C22 inferred from the printed
energies, and the list of printed terms with their corrections for the cross-check.
"""
from __future__ import annotations

from functools import lru_cache

from ...spec import Citation
from .derivation import exact_reduced_eom
from .model import NAMES
from .paper_terms import (COM_PRINTED, CONSTANTS, ENERGY_CORRECTIONS, ENERGY_PRINTED, EOM_PRINTED, EOM_UNREADABLE,
                          KINETIC_PARTS, L2UT, L_CORRECTED, L_PRINTED, LMT, NONHOLONOMIC_NOTE, POTENTIAL_PARTS,
                          Q3_NOTE, Q_CROSS_NOTE, Q_CROSS_OMITTED, Q_PRINTED, T_CORRECTED, T_CROSS, T_PRINTED,
                          V_PRINTED, YAW_CORRECTION, sympy_namespace)

CITATION = Citation(
    title="A New Configuration of Two-Wheeled Inverted Pendulum: A Lagrangian-Based Mathematical Approach",
    authors=("Goher, K. M.", "Tokhi, M. O."), kind="conference paper",
    note="venue and year are not given in the transcription the model was built from (its reference [1] is the "
         "authors' 4th IEEE International Systems Conference paper, San Diego, 2010); no DOI is known")


@lru_cache(maxsize=None)
def infer_constants(corrected: bool = False) -> dict:
    """Infer C3, C8 ... C22 by matching eqs. 21-22 to the sum of the component energies (eqs. 5-20,
    as printed, or with ``corrected`` energies), coefficient by coefficient of the monomials in the
    rates, Q and the sines and cosines of theta1, theta2 (sympy, exact).

    The yaw rate is kept as its own symbol dphi, as the paper writes it (eqs. 6, 21).
    Returns {"values": {C: sympy expression} for the constants the match determines consistently,
    "conflicts": {C: [the different values demanded by different coefficients]},
    "unmatched": [residual monomials no choice of constants can absorb (missing terms in eq. 21)],
    "undetermined": constants that appear in no matched equation}.
    C13 and C14 (eqs. 47-48) come from eq. 45 (the COM moment) the same way.
    """
    ns = sympy_namespace()
    consts = [ns[c] for c in CONSTANTS]
    eqs, gens = _coefficient_equations(ns, corrected)
    values, pending = _solve_one_at_a_time([(m, e, e) for m, e in eqs if e != 0], consts)
    conflicts, unmatched = _conflicts(pending, values, consts, gens)
    for name in conflicts:
        values.pop(ns[name], None)
    used = {str(c) for c in values} | set(conflicts)
    return {"values": {str(k): v for k, v in values.items()}, "conflicts": conflicts,
            "unmatched": unmatched, "undetermined": [c for c in CONSTANTS if c not in used]}


def _coefficient_equations(ns, corrected):
    """[(monomial exponents, coefficient)] of (component energies - eqs. 21-22) and of (eq. 45 -
    eq. 47's moment) as polynomials in the rates, Q, the sines and cosines and g; and those gens."""
    import sympy as sp
    from ...symbolic import parse
    table = dict(ENERGY_PRINTED)
    if corrected:
        table.update({k: (table[k][0], v[0]) for k, v in ENERGY_CORRECTIONS.items()})
    T = sum(parse(table[k][1], ns) for k in KINETIC_PARTS)
    V = sum(parse(table[k][1], ns) for k in POTENTIAL_PARTS)
    c1, s1, c2, s2 = sp.symbols("c1 s1 c2 s2")
    trig = {sp.cos(ns["theta1"]): c1, sp.sin(ns["theta1"]): s1, sp.cos(ns["theta2"]): c2, sp.sin(ns["theta2"]): s2}
    gens = [ns["d" + n] for n in NAMES] + [ns["dphi"], ns["Q"], c1, s1, c2, s2, ns["g"]]
    # eq. 45 (and 46 by cos): the IB's moment about the axle as printed, against C13, C14 of eq. 47
    moment = parse(f"(M1*L1 + Mm*(2*L1) + 2*L1*(M2l + Ma + M2u + M))*sin(theta1)"
                   f" + (L2l*M2l + 2*L2l*Ma + M2u*{L2UT} + M*{LMT})*sin(theta2)", ns)
    moment_c = parse("C13*sin(theta1) + (C14 + C8*Q)*sin(theta2)", ns)
    eqs = []
    for lhs, rhs in ((T, parse(T_PRINTED, ns)), (V, parse(V_PRINTED, ns)), (moment, moment_c)):
        diff = sp.expand(sp.expand(sp.expand_trig(lhs - rhs)).subs(trig).subs({s1**2: 1 - c1**2, s2**2: 1 - c2**2}))
        poly = sp.Poly(diff, *gens)
        eqs += [(mon, sp.expand(coef)) for mon, coef in poly.terms()]
    return eqs, gens


def _solve_one_at_a_time(pending, consts):
    """Solve the equations with one unknown first, substitute, repeat (the system is triangular in
    practice). pending: [(monomial, equation as matched, equation now)]; returns (values, the rest)."""
    import sympy as sp
    values = {}
    for _ in range(len(consts) + 1):
        progress = False
        rest = []
        for mon, e0, e in pending:
            e = sp.expand(e.subs(values))
            if e == 0:
                continue
            unknowns = [c for c in consts if e.has(c)]
            if len(unknowns) == 1 and unknowns[0] not in values:
                sol = sp.solve(e, unknowns[0])
                if len(sol) == 1:
                    values[unknowns[0]] = sp.factor(sol[0])
                    progress = True
                    continue
            rest.append((mon, e0, e))
        pending = rest
        if not progress:
            break
    return values, pending


def _conflicts(pending, values, consts, gens):
    """({C: [values demanded]} for the equations left unsatisfied, [monomials no constant can absorb])."""
    import sympy as sp
    conflicts, unmatched = {}, []
    for mon, e0, _ in pending:
        involved = [c for c in consts if e0.has(c)]
        if not involved:   # a term of the energies that eqs. 21-22 have no place for
            unmatched.append(sp.Mul(*[g ** k for g, k in zip(gens, mon)]))
            continue
        for c in involved:  # the value this coefficient demands, the others as determined
            sol = sp.solve(e0.subs({k: v for k, v in values.items() if k != c}), c)
            conflicts.setdefault(str(c), [values.get(c)]).extend(sp.factor(x) for x in sol)
    return conflicts, unmatched


def printed_terms() -> list[dict]:
    """Every printed quantity, as the generic "quantity" kind wants it: name (the paper's symbol),
    equation, printed (sympy text; None: unreadable), corrected (text or None), reason, status if
    the correction agrees ("paper typo" or "modelling assumption"), and the sampling ("all" states,
    or "straight": delta_L' = delta_R', delta_L'' = delta_R'', where the yaw terms vanish)."""
    rows = []
    for name, (eq, text) in ENERGY_PRINTED.items():
        corr, reason = ENERGY_CORRECTIONS.get(name, (None, ""))
        kind = "modelling assumption" if name in Q_CROSS_OMITTED else "paper typo"
        if name == "T_vphi":
            corr, reason, kind = YAW_CORRECTION[0], YAW_CORRECTION[1], "modelling assumption"
        rows.append(dict(name=name, equation=eq, printed=text, corrected=corr, reason=reason, status=kind))
    rows.append(dict(name="T", equation="eq. 21", printed=T_PRINTED, corrected=T_CORRECTED, status="paper typo",
                     reason="With the constants of the corrected energies (C21 with 1/2 J_W, C15 = C10) eq. 21 still "
                            "lacks the payload's Q' cross terms " + T_CROSS +
                            " (no constants can supply them) and has eq. 6's constant yaw inertia."))
    rows.append(dict(name="V", equation="eq. 22", printed=V_PRINTED, corrected=V_PRINTED, status="paper typo",
                     reason="Form right; with the constants of the printed energies C15 carries the doubled "
                            "L_2u(t), L_M(t) of eqs. 17-18 and C8 is demanded twice as large as eq. 21's."))
    rows.append(dict(name="L", equation="eq. 39", printed=L_PRINTED, corrected=L_CORRECTED, status="paper typo",
                     reason="T - V of eqs. 21-22, corrected as those."))
    el = exact_reduced_eom()
    for k, (name, (eq, text)) in enumerate(EOM_PRINTED.items()):
        rows.append(dict(name=name, equation=eq, printed=text, corrected=str(el[k]),
                         status="modelling assumption" if name in Q_CROSS_OMITTED else "paper typo",
                         unreadable=EOM_UNREADABLE.get(name),
                         reason=("Reconstructed by Lagrange-d'Alembert from the corrected energies (eqs. 5-20 "
                                 "corrected, the exact yaw inertia) with the rolling constraint: "
                                 "exact_reduced_eom()." + {
                                     "EOM1": " As printed: the C9 theta1'' term lacks L1, the (R_W/2) C8 (Q' theta2' "
                                             "+ Q theta2'') cos theta2 - Q theta2'^2 sin theta2 group is garbled "
                                             "(terms without C8, R_W), the yaw (C16) terms are dropped. "
                                             + NONHOLONOMIC_NOTE,
                                     "EOM2": " As eq. 40. " + NONHOLONOMIC_NOTE,
                                     "EOM5": " As printed it is eq. 39's Euler-Lagrange equation exactly, so it "
                                             "inherits eq. 11-12's missing Q' cross terms: C8 (s' sin theta2 + 2 L1 "
                                             "(theta1'' sin(theta2 - theta1) - theta1'^2 cos(theta2 - theta1))). "
                                             + Q_CROSS_NOTE}
                                 .get(name, ""))))
    for name, text in Q_PRINTED.items():
        corr, reason = None, ""
        kind = "paper typo"
        if name == "Q3":
            corr, reason, kind = "-(TL + TR + Tm)", Q3_NOTE, "modelling assumption"
        rows.append(dict(name=name, equation="eq. 25", printed=text, corrected=corr, reason=reason,
                         status=kind))
    for name, (eq, text) in COM_PRINTED.items():
        rows.append(dict(name=name, equation=eq, printed=text, corrected=None, reason="", status="agrees"))
    for r in rows:
        r.setdefault("unreadable", None)
        r["sampling"] = "all"
    return rows
