"""Registration with the generic cross-check (kind "quantity"). The texts with the inferred
constants written out (and the reconstructed equations) take seconds of sympy to build, too
slow for every import of the registry: they are generated once into robots/twip_extender/
printed_terms.json (``write_printed_terms``; a test fails when that file is stale).
"""
from __future__ import annotations

from ...paths import robots_dir
from .paper import infer_constants, printed_terms
from .paper_terms import DPHI, PAPER_MOTORS, Q3_NOTE, jib_definition, sympy_namespace
from .reference import reference_quantities

TERMS_FILE = robots_dir() / "twip_extender" / "printed_terms.json"


def generate_printed_terms() -> dict:
    """{"terms": [...]} with every text in plain symbols: the paper's constants replaced by their
    values inferred from the printed energies (printed texts) or the corrected ones (corrections),
    J_IB and dphi by their definitions."""
    import sympy as sp
    from ...symbolic import parse
    ns = sympy_namespace()
    inf = {w: infer_constants(corrected=(w == "corrected")) for w in ("printed", "corrected")}

    def plain(text, which):
        if text is None:
            return None
        c = {ns[k]: v for k, v in inf[which]["values"].items()}
        c.update({ns[k]: v[0] for k, v in inf[which]["conflicts"].items()})
        e = parse(text, ns).subs(c).subs({ns["JIB"]: parse(jib_definition(), ns), ns["dphi"]: parse(DPHI, ns)})
        return sp.sstr(e)

    out = []
    for r in printed_terms():
        out.append({"name": r["name"], "equation": r["equation"], "printed": plain(r["printed"], "printed"),
                    "corrected": plain(r["corrected"], "corrected"), "reason": r["reason"], "status": r["status"],
                    "unreadable": r["unreadable"] or "", "transcribed": r["printed"]})
    return {"source": "K. M. Goher and M. O. Tokhi, eqs. 5-22, 25-29, 39-48; constants inferred by "
                      "twip_extender.infer_constants", "terms": out}


def write_printed_terms(path=None) -> bool:
    """Write the generated terms file; True if it changed."""
    import json
    path = path or TERMS_FILE
    text = json.dumps(generate_printed_terms(), indent=1, sort_keys=True) + "\n"
    old = path.read_text() if path.exists() else None
    if old != text:
        from ...atomic import write_text
        write_text(path, text)
    return old != text


_REF_CACHE: dict = {}


def _reference(name):
    """fn(mech, values) for the cross-check: one Pinocchio evaluation per state serves every term."""
    def fn(mech, values):
        # one state's symbols, order aside (a frozenset hashes them without sorting: ~30 terms ask per state)
        key = (id(mech), mech.variant, frozenset((k, float(v)) for k, v in values.items()))
        if key not in _REF_CACHE:
            if len(_REF_CACHE) > 5000:
                _REF_CACHE.clear()
            _REF_CACHE[key] = reference_quantities(mech, {**mech.params, **values})
        return _REF_CACHE[key][name]
    fn.__name__ = f"reference_{name}"
    return fn


def build_printed_terms():
    import json
    from ...crosscheck import Assumption, Correction, PrintedTerms, Term
    if not TERMS_FILE.exists():
        return None
    data = json.loads(TERMS_FILE.read_text())
    terms, corrections = [], []
    for r in data["terms"]:
        terms.append(Term(r["name"], "quantity", printed=r["printed"], equation=r["equation"], reference=r["name"],
                          unreadable=r["unreadable"]))
        if r["corrected"] is not None:
            kind = "modelling assumption" if r.get("status") == "modelling assumption" else "paper typo"
            corrections.append(Correction(r["name"], r["reason"], expr=r["corrected"], kind=kind))
    return PrintedTerms(
        source=data["source"], terms=tuple(terms), corrections=tuple(corrections), inputs=("TL", "TR", "Tm", "Fa"),
        assumptions=(Assumption(name=PAPER_MOTORS, variant="paper", description=Q3_NOTE),),
        # the paper's equations (crosscheck.paper_equations): eqs. 40-44 corrected = eq. 25's forces
        # as printed (Q3 = 0: the variant `paper`), friction (eqs. 30-33) left out
        equations={"lhs": ("EOM1", "EOM2", "EOM3", "EOM4", "EOM5"), "rhs": ("Q1", "Q2", "Q3", "Q4", "Q5"),
                   "as_printed": ("Q3",)},
        # near upright, where the paper's arctan (eq. 48) is the COM's angle; Q within the stroke
        ranges={"theta1": (-0.8, 0.8), "theta2": (-0.8, 0.8), "Q": (0.0, 0.2), "deltaL": (-3.0, 3.0),
                "deltaR": (-3.0, 3.0)},
        # eq. 47 is 0/0 at upright: the reference state (energies' zero) is tilted
        reference=(0.0, 0.0, 0.1, -0.05, 0.1),
        references={r["name"]: _reference(r["name"]) for r in data["terms"]})
