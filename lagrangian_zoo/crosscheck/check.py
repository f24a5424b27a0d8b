"""``run_check``: evaluate every source at the sampled states, compare, classify, report."""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, ZooError
from .classify import TOLERANCE, Verdict, classify_term, compare, error, scale
from .paper_model import PaperModel
from .pinocchio_terms import PinocchioTerms, urdf_terms
from .report import AssumptionSize, CoriolisForm, CrossCheckReport, EntryForm, TermResult
from .sampling import States, sample_states
from .terms import Assumption, PrintedTerms, Term

# all states are evaluated at once in memory: ~2.6 kB each (measured at 2e4 states), so 1e5 is ~0.3 GB, ~30 s
MAX_STATES = 100_000


@dataclass
class Evaluated:
    """One compared quantity over the states (reference state removed, energies offset by their
    value there): printed, corrected, the paper's energy (None: no energy reference) and the URDF
    (variant -> values, "consistent" first); group: the terms sharing a scale."""
    name: str
    kind: str
    group: str
    printed: np.ndarray
    corrected: np.ndarray
    energy: np.ndarray | None
    urdf: dict
    note: str
    equation: str
    printed_text: str | None
    corrected_text: str | None
    source_term: str
    has_correction: bool
    unreadable: str = ""


def _strip(a):
    """Drop the appended reference state."""
    return a[:-1]


def _source(t: Term) -> str:
    return t.same_as or t.name


def _printed_text(t: Term) -> str:
    if t.same_as:
        return f"= {t.same_as}"
    if t.unreadable:
        return f"(unreadable: {t.unreadable})"
    return "(not printed)" if t.printed is None else t.printed


def _unreadable(pt: PrintedTerms, t: Term) -> str:
    return pt.term(t.same_as).unreadable if t.same_as else t.unreadable


def assemble(sym: PaperModel, pt: PrintedTerms, X: States, urdf: dict) -> dict:
    """name -> Evaluated for all but the C terms."""
    out = {}

    def entry(t: Term, printed, corrected, energy, urdf_values, group=None):
        out[t.name] = Evaluated(t.name, t.kind, group or t.kind, printed, corrected, energy, urdf_values,
                                t.note, t.equation, _printed_text(t), sym.text.get(t.name), _source(t),
                                pt.correction(_source(t)) is not None, _unreadable(pt, t))

    def ev(expr):
        return sym.evaluate(expr, X)
    urdf_terms_: dict[str, PinocchioTerms] = urdf
    for t in pt.terms:
        i = t.index[0] - 1 if t.index else None
        if t.kind == "M":
            j = t.index[1] - 1
            energy = _strip(ev(sym.el.M[i, j])) if sym.has_energy else None
            entry(t, _strip(ev(sym.printed[t.name])), _strip(ev(sym.corrected[t.name])),
                  energy, {v: _strip(u.M[:, i, j]) for v, u in urdf_terms_.items()})
        elif t.kind in ("G", "Fv", "Q"):
            absent = (t.kind == "Fv" and pt.dissipation is None) or (t.kind == "Q" and pt.input_power is None) \
                or (t.kind == "G" and not sym.has_energy)
            e = None if absent else getattr(sym.el, t.kind)[i]
            entry(t, _strip(ev(sym.printed[t.name])), _strip(ev(sym.corrected[t.name])),
                  None if absent else _strip(ev(e)),
                  {v: _strip(getattr(u, t.kind)[:, i]) for v, u in urdf_terms_.items()})
        elif t.kind == "quantity":
            ref = pt.term(t.same_as).reference if t.same_as else t.reference
            entry(t, _strip(ev(sym.printed[t.name])), _strip(ev(sym.corrected[t.name])), None,
                  {v: _strip(u.quantities[ref]) for v, u in urdf_terms_.items()},
                  # terms naming a group (the entries of one printed matrix) share its scale, as M's
                  # entries do: an entry that is 0 is judged against the matrix, not its own round-off
                  group=f"quantity {t.group}" if t.group else f"quantity {t.name}")
        elif t.kind == "energy":
            if t.energy not in ("kinetic", "potential", "lagrangian"):
                raise ModelError(f"energy term {t.name}: energy must be kinetic, potential or lagrangian")

            def offset(a):
                return a[:-1] - a[-1]
            if t.name in pt.kinetic or t.name in pt.potential:
                energy = sym.corrected[t.name]
            elif t.energy == "lagrangian":
                energy = sym.el.T - sym.el.V
            else:
                energy = sym.el.T if t.energy == "kinetic" else sym.el.V
            entry(t, offset(ev(sym.printed[t.name])), offset(ev(sym.corrected[t.name])),
                  offset(ev(energy)) if sym.has_energy else None,
                  {v: offset(u.energy(t.energy, t.bodies)) for v, u in urdf_terms_.items()})
    return out


def coriolis(sym: PaperModel, pt: PrintedTerms, X: States, urdf: dict, tol: float, labels):
    """Values of the rows C(p, p')p' and of the printed C entries, and the form of the paper's C.

    The corrected entries are compared with the Christoffel entries of the paper's energy (and with
    dM/dt, the other common choice). If they all equal the Christoffel entries, entries are compared
    one by one with the Christoffel entries of the energy and of the URDF; otherwise an entry C_ij is
    judged by its row: sum_l C_il p'_l with C_ij as printed and the other entries corrected.
    """
    cterms = [t for t in pt.terms if t.kind == "C"]
    if not cterms:
        return {}, CoriolisForm(None, "no C terms printed")
    if not sym.has_energy:
        raise ModelError("C terms need the paper's energies (PrintedTerms.kinetic, potential) as their reference")
    E = _c_entries(sym, pt, X, cterms)
    sc = scale(list(E.christ.values()) + [_strip(u.Chr[:, i, j]) for (i, j) in E.by_index for u in urdf.values()])

    def same(a, b):
        return error(a, b, sc, labels).max_rel <= tol
    flags = {k: EntryForm(christoffel=same(E.corrected[k], E.christ[k]), dM_dt=same(E.corrected[k], E.mdot[k]),
                          printed_christoffel=same(E.printed[k], E.christ[k])) for k in E.christ}
    christoffel = all(f.christoffel for f in flags.values())
    values = _c_rows(sym, pt, X, urdf, E, cterms)
    for (i, j), t in sorted(E.by_index.items()):
        values[t.name] = _c_entry(sym, pt, urdf, E, values, christoffel, i, j, t)
    if christoffel:
        summary = "Christoffel form: every printed entry is compared with Gamma_ijk q'_k"
    else:
        chr_names = [k for k, f in flags.items() if f.christoffel]
        mdot_names = [k for k, f in flags.items() if f.dM_dt]
        summary = ("not the Christoffel form (corrected entries equal to Christoffel entries: "
                   f"{', '.join(chr_names) or 'none'}; equal to dM/dt entries: {', '.join(mdot_names) or 'none'}); "
                   "entries are judged by their rows' products")
    u_chr = {v: max(error(_strip(u.Chr[:, i, j]), E.christ[t.name], sc, labels).max_rel
                    for (i, j), t in E.by_index.items()) for v, u in urdf.items()}
    return values, CoriolisForm("christoffel" if christoffel else "other factorization", summary, flags, u_chr)


@dataclass
class _CEntries:
    """The printed C entries at the states: by (row, column) from 0, their printed and corrected
    values, the Christoffel and dM/dt entries of the paper's energy, the rates, the C symbol."""
    by_index: dict
    rows: list
    printed: dict
    corrected: dict
    christ: dict
    mdot: dict
    PD: np.ndarray
    symbol: str


def _c_entries(sym: PaperModel, pt: PrintedTerms, X: States, cterms) -> _CEntries:
    """The C entries evaluated (``_CEntries``); a ModelError if a printed row lacks an entry."""
    el = sym.el
    n = len(sym.coords)
    rows = sorted({t.index[0] - 1 for t in cterms})
    by_index = {(t.index[0] - 1, t.index[1] - 1): t for t in cterms}
    missing = [f"({i + 1},{j + 1})" for i in rows for j in range(n) if (i, j) not in by_index]
    if missing:
        raise ModelError(f"C entries {', '.join(missing)} are not declared; declare every entry of a "
                         "printed row (printed=None for entries the paper does not print)")

    def ev(expr):
        return _strip(sym.evaluate(expr, X))
    return _CEntries(by_index=by_index, rows=rows,
                     printed={t.name: ev(sym.printed[t.name]) for t in cterms},
                     corrected={t.name: ev(sym.corrected[t.name]) for t in cterms},
                     christ={t.name: ev(el.C[i, j]) for (i, j), t in by_index.items()},
                     mdot={t.name: ev(el.Mdot[i, j]) for (i, j), t in by_index.items()},
                     PD=_strip(X.pd), symbol=cterms[0].name.rstrip("0123456789_"))


def _c_rows(sym: PaperModel, pt: PrintedTerms, X: States, urdf: dict, E: _CEntries, cterms) -> dict:
    """name -> Evaluated of each printed row's product C(q, q') q' (printed, corrected, energy, URDF)."""
    import sympy as sp
    n = len(sym.coords)
    Cqd = sym.el.C * sp.Matrix(sym.qd)
    values = {}
    for i in E.rows:
        entries = [E.by_index[i, j] for j in range(n)]
        fixed = [t.name for t in entries if pt.correction(_source(t))]
        name = f"{E.symbol}qdot{i + 1}"
        values[name] = Evaluated(
            name, "Cqdot", "Cqdot",
            printed=sum(E.printed[t.name] * E.PD[:, j] for j, t in enumerate(entries)),
            corrected=sum(E.corrected[t.name] * E.PD[:, j] for j, t in enumerate(entries)),
            energy=_strip(sym.evaluate(Cqd[i], X)), urdf={v: _strip(u.Cqd[:, i]) for v, u in urdf.items()},
            note=f"row {i + 1} of C(q,q')q'", equation=cterms[0].equation,
            printed_text=" + ".join(f"{t.name}*d{sym.coords[j]}" for j, t in enumerate(entries)),
            corrected_text=("with corrected " + ", ".join(fixed)) if fixed else None,
            source_term=name, has_correction=bool(fixed))
    return values


def _c_entry(sym: PaperModel, pt: PrintedTerms, urdf: dict, E: _CEntries, values: dict, christoffel: bool,
             i: int, j: int, t) -> Evaluated:
    """The Evaluated of entry C_ij: against the Christoffel entries if the paper's C is in that form,
    else judged by its row's product (the entry as printed, the others corrected)."""
    common = dict(name=t.name, kind="C", equation=t.equation, printed_text=_printed_text(t),
                  corrected_text=sym.text.get(t.name), source_term=_source(t),
                  has_correction=pt.correction(_source(t)) is not None, unreadable=_unreadable(pt, t))
    if christoffel:
        return Evaluated(group="C", printed=E.printed[t.name], corrected=E.corrected[t.name],
                         energy=E.christ[t.name], urdf={v: _strip(u.Chr[:, i, j]) for v, u in urdf.items()},
                         note=t.note, **common)
    row = values[f"{E.symbol}qdot{i + 1}"]
    return Evaluated(group="Cqdot", corrected=row.corrected, energy=row.energy,
                     printed=row.corrected + (E.printed[t.name] - E.corrected[t.name]) * E.PD[:, j],
                     urdf=dict(row.urdf), note="; ".join(x for x in (t.note, f"judged by row {i + 1}'s product") if x),
                     **common)


def assumption_size(sym: PaperModel, a: Assumption, X: States, urdf: dict, labels) -> AssumptionSize:
    """Size of the neglected kinetic energy at the sampled states, and whether it is exactly the
    difference between the consistent model and the variant."""
    if not a.neglected:
        return AssumptionSize(a.name, a.variant, a.neglected, a.description)
    neg = _strip(sym.evaluate(sym.neglected(a), X))
    ke_c = urdf["consistent"].KE[:-1].sum(axis=1)
    ke_a = urdf[a.variant].KE[:-1].sum(axis=1)
    moving = ke_c > 0
    frac = np.abs(neg[moving]) / ke_c[moving]
    return AssumptionSize(a.name, a.variant, a.neglected, a.description,
                          median_J=float(np.median(np.abs(neg))), max_J=float(np.max(np.abs(neg))),
                          median_fraction_of_T=float(np.median(frac)), max_fraction_of_T=float(np.max(frac)),
                          explained_max_rel_err=error(ke_c - ke_a, neg, scale([ke_c]), labels).max_rel)


def _group_scales(values: dict) -> dict:
    """group -> per-state scale from the reference values (energy and every URDF variant) of all
    the group's terms."""
    refs = {}
    for v in values.values():
        refs.setdefault(v.group, []).extend(([v.energy] if v.energy is not None else []) + list(v.urdf.values()))
    return {g: scale(r) for g, r in refs.items()}


def reference_mechanisms(mech, pt: PrintedTerms, overrides: dict) -> dict:
    """variant -> mechanism: "consistent" first, then each assumption's variant, all with the same
    parameters (the mechanism's own overrides plus ``overrides``), whatever variant ``mech`` is."""
    from ..mechanism import Mechanism, load
    if overrides:
        if not isinstance(mech, Mechanism):
            raise ZooError("parameter overrides need a mechanism name or a loaded Mechanism")
        merged = {k: mech.params[k] for k in mech._overrides}
        merged.update(overrides)
        consistent = load(mech.spec, variant="consistent", **merged)
    elif mech.variant != "consistent":
        consistent = mech.with_variant("consistent")
    else:
        consistent = mech
    out = {"consistent": consistent}
    for a in pt.assumptions:
        if a.variant == "consistent":
            raise ModelError(f"assumption {a.name!r}: its variant must differ from 'consistent'")
        out[a.variant] = consistent.with_variant(a.variant)
    return out


def run_check(mech_or_name, n_states: int = 200, seed: int = 0, tolerance: float = TOLERANCE,
              printed_terms: PrintedTerms | None = None, progress=None, **overrides) -> CrossCheckReport:
    """Cross-check a mechanism's printed terms (``SPEC.printed_terms``) at ``n_states`` seeded random
    states plus its special states; parameter ``overrides`` as for ``load``.

    ``mech_or_name``: a registered name or a loaded mechanism (its parameter overrides are kept,
    ``overrides`` applied on top). Whatever variant it was loaded as, the reference is always the
    consistent variant with the same parameters, and each assumption's variant is compared beside it.
    ``printed_terms``: check these instead of ``SPEC.printed_terms`` (another reading of the paper).
    ``progress(stage: str)``, if given, is called as each stage starts (the command line prints it
    on stderr: a check takes up to a minute, most of it in sympy).
    """
    step = progress or (lambda stage: None)
    from ..mechanism import load
    _check_sampling(n_states, seed)
    start = time.perf_counter()
    if isinstance(mech_or_name, str):
        mech, overrides = load(mech_or_name, **overrides), {}
    else:
        mech = mech_or_name
    pt = _printed_terms_of(mech, printed_terms)
    step("loading the model and its assumption variants")
    variants = reference_mechanisms(mech, pt, overrides)
    mech = variants["consistent"]
    cmap = mech.coordinates
    step("deriving the paper's equations from its energies (sympy)")
    sym = PaperModel(pt, cmap.names, mech.params)
    S = sample_states(pt, cmap, len(pt.inputs), n_states, seed, mech.params)
    labels = S.labels
    ref = np.zeros(cmap.size) if pt.reference is None else np.asarray(pt.reference, dtype=float)
    # the reference state (at rest, no input) is appended last: energies are compared up to a constant
    X = S.with_reference(ref)
    used = {t.reference for t in pt.terms if t.kind == "quantity" and t.reference}
    refs = {k: fn for k, fn in pt.references.items() if k in used}
    christoffel = any(t.kind == "C" for t in pt.terms)     # only printed C terms use it
    step(f"Pinocchio terms at {len(labels)} states ({', '.join(variants)})")
    urdf = {v: urdf_terms(m, X, refs, christoffel=christoffel) for v, m in variants.items()}
    # every term's printed and corrected expression in one lambdified function (one code generation)
    sym.precompute([e for t in pt.terms for e in (sym.printed[t.name], sym.corrected[t.name])], X)
    assumption_of = {a.variant: a.name for a in pt.assumptions}
    step(f"evaluating the {len(pt.terms)} printed terms and their references")
    values = assemble(sym, pt, X, urdf)
    step("comparing the Coriolis terms")
    c_values, cform = coriolis(sym, pt, X, urdf, tolerance, labels)
    values.update(c_values)
    values = _in_paper_order(values, pt, c_values)
    step("classifying")
    scales = _group_scales(values)
    results = [_term_result(name, v, pt, scales[v.group], labels, assumption_of, tolerance)
               for name, v in values.items()]
    assumptions = [assumption_size(sym, a, X, urdf, labels) for a in pt.assumptions]
    report = CrossCheckReport(mech.name, pt.source, n_states, len(labels) - n_states, seed, tolerance,
                              dict(mech.params), results, cform, assumptions)
    report.elapsed_s = time.perf_counter() - start
    return report


def _check_sampling(n_states, seed) -> None:
    """The number of random states (1 to MAX_STATES) and the seed (>= 0), or a ZooError."""
    if isinstance(n_states, bool) or not isinstance(n_states, (int, np.integer)) or not 1 <= n_states <= MAX_STATES:
        raise ZooError(f"number of random states (--states) must be an integer from 1 to {MAX_STATES:,}, "
                       f"got {n_states!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ZooError(f"seed (--seed) must be a non-negative integer, got {seed!r}")


def _printed_terms_of(mech, printed_terms: PrintedTerms | None) -> PrintedTerms:
    """``printed_terms`` if given, else the mechanism's; a ZooError naming the mechanisms that have some."""
    from ..mechanisms import get, names
    pt = mech.spec.printed_terms if printed_terms is None else printed_terms
    if pt is None:
        have = [n for n in names() if get(n).printed_terms is not None]
        raise ZooError(f"mechanism {mech.name!r} has no printed terms to cross-check (its SPEC.printed_terms "
                       f"is not set); mechanisms with printed terms: {', '.join(have) or '(none)'}")
    return pt


def _in_paper_order(values: dict, pt: PrintedTerms, c_values: dict) -> dict:
    """``values`` in the paper's order, the rows C q' right after the last C entry."""
    order = [t.name for t in pt.terms]
    rows = [k for k, v in c_values.items() if v.kind == "Cqdot"]
    if rows:
        last = max(i for i, t in enumerate(pt.terms) if t.kind == "C")
        order[last + 1:last + 1] = rows
    return {k: values[k] for k in order}


def _term_result(name: str, v, pt: PrintedTerms, group_scale, labels, assumption_of: dict,
                 tolerance: float) -> TermResult:
    """The comparison and verdict of one evaluated term."""
    c = compare(v.printed, v.corrected, v.energy, v.urdf, group_scale, labels)
    verdict = classify_term(c, v.has_correction, assumption_of, tolerance, unreadable=bool(v.unreadable))
    corr = pt.correction(v.source_term) if v.has_correction else None
    if verdict.status == "paper typo" and corr is not None and corr.kind == "modelling assumption":
        # the printed form is the paper's model, not a slip of its pen: the correction is what
        # the zoo's model does instead (its reason says why)
        verdict = Verdict("modelling assumption", verdict.variant,
                          verdict.why + " (the printed form is a modelling assumption of the paper)")
    shown_corrected = verdict.status in ("paper typo", "unreadable") or (
        verdict.status == "modelling assumption" and corr is not None and corr.kind == "modelling assumption")
    return TermResult(
        term=name, kind=v.kind, status=verdict.status, max_abs_err=c.printed_urdf.max_abs,
        max_rel_err=c.printed_urdf.max_rel, note="; ".join(x for x in (v.note, verdict.why) if x),
        printed=v.printed_text, corrected=v.corrected_text if shown_corrected else None, comparisons=c,
        equation=v.equation, assumption=assumption_of.get(verdict.variant), variant=verdict.variant,
        worst_state=c.printed_urdf.worst_state,
        fragments=tuple(corr.replace) if corr is not None and corr.expr is None else (),
        reason=corr.reason if corr is not None else "", unreadable=v.unreadable)
