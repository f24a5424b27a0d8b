"""Sources 1 and 2: the printed (and corrected) expressions, and the paper's model derived from its
own typo-corrected energies (sympy Euler-Lagrange, ``lagrangian_zoo.symbolic``)."""
from __future__ import annotations

import numpy as np

from ..errors import ModelError, ZooError
from .sampling import States, extra_symbols
from .terms import KINDS, Assumption, PrintedTerms


class PaperModel:
    """Printed and corrected expressions of every term and the Euler-Lagrange terms of the paper's
    corrected energies, all as vectorised numpy functions of the sampled symbols.

    An unreadable term (``Term.unreadable``) has no printed expression: its "printed" value is its
    reconstruction (the correction), so that its row and energy sums use what the paper meant.
    """

    def __init__(self, pt: PrintedTerms, coord_names, params: dict):
        from .. import symbolic   # sympy is imported only when a check runs, not with every mechanism
        self._symbolic = symbolic
        self.pt = pt
        self.coords = tuple(coord_names)
        self.vels = tuple("d" + c for c in self.coords)
        self.accs = tuple("dd" + c for c in self.coords)
        self.inputs = tuple(pt.inputs)
        self.params = dict(params)
        self.extra = extra_symbols(pt, self.coords, self.params)
        self.sampled = self.coords + self.vels + self.accs + self.inputs + self.extra
        ns = symbolic.symbols(self.sampled + tuple(self.params))
        self.q = [ns[c] for c in self.coords]
        self.qd = [ns[c] for c in self.vels]
        self.args = [ns[c] for c in self.sampled] + [ns[p] for p in self.params]
        names = {t.name for t in pt.terms}
        for c in pt.corrections:
            if c.term not in names:
                raise ModelError(f"correction for unknown term {c.term!r}")
        self.printed, self.corrected, self.text = {}, {}, {}
        for t in pt.terms:
            if t.kind not in KINDS:
                raise ModelError(f"term {t.name}: unknown kind {t.kind!r}; allowed: {', '.join(KINDS)}")
            if t.kind == "quantity" and t.same_as is None and t.reference not in pt.references:
                raise ModelError(f"quantity term {t.name}: reference {t.reference!r} is not in the printed "
                                 f"terms' references; allowed: {', '.join(sorted(pt.references)) or '(none)'}")
            if t.unreadable and t.printed is not None:
                raise ModelError(f"term {t.name}: an unreadable term has printed=None (what can be read goes "
                                 "in unreadable=)")
            if t.same_as is not None:
                if t.same_as not in self.printed:
                    raise ModelError(f"term {t.name} = {t.same_as}: {t.same_as} must be declared before it")
                self.printed[t.name] = self.printed[t.same_as]
                self.corrected[t.name] = self.corrected[t.same_as]
                self.text[t.name] = self.text[t.same_as]
                continue
            corr = pt.correction(t.name)
            printed = 0 if t.printed is None else symbolic.parse(t.printed, ns, f"{t.name} as printed")
            text = corr.apply(t.printed) if corr else t.printed
            self.text[t.name] = text
            corrected = printed if corr is None else symbolic.parse(text, ns, f"{t.name} corrected")
            self.printed[t.name] = corrected if t.unreadable else printed
            self.corrected[t.name] = corrected
        for group in (pt.kinetic, pt.potential):
            for k in group:
                if k not in self.corrected:
                    raise ModelError(f"energy {k!r} of kinetic/potential is not a printed term")
        T = sum((self.corrected[k] for k in pt.kinetic), 0)
        V = sum((self.corrected[k] for k in pt.potential), 0)
        D = 0 if pt.dissipation is None else symbolic.parse(pt.dissipation, ns, "dissipation")
        P = 0 if pt.input_power is None else symbolic.parse(pt.input_power, ns, "input power")
        self.has_energy = bool(pt.kinetic or pt.potential)
        self._energies = (T, V, D, P)
        self._el = None
        self.ns = ns
        self._cache = {}
        self._values = {}       # expr -> values at the states self._values_of (precompute)
        self._values_of = None

    @property
    def el(self):
        """The Euler-Lagrange terms of the corrected energies, derived on first use: a paper whose
        terms are all quantities (no energies) never needs them, and their Christoffel symbols
        cost O(n^3) sympy operations (seconds for a 37-coordinate model)."""
        if self._el is None:
            T, V, D, P = self._energies
            self._el = self._symbolic.euler_lagrange(T, V, self.q, self.qd, D, P)
        return self._el

    def f(self, expr):
        if expr not in self._cache:
            self._cache[expr] = self._symbolic.numeric(expr, self.args)
        return self._cache[expr]

    def precompute(self, exprs, X: States) -> None:
        """Evaluate ``exprs`` at the states X with one lambdified function (one code generation
        for all of them: ~5x cheaper than one per expression); ``evaluate`` then returns these
        values for X. They are those ``evaluate`` would compute up to round-off (the common
        subexpressions are shared across the expressions, so sums may be taken in another order)."""
        exprs = list(dict.fromkeys(e for e in exprs if e not in self._values))
        if self._values_of is not X:
            self._values, self._values_of = {}, X
        if not exprs:
            return
        fs = self._symbolic.numeric_many(exprs, self.args)
        cols = X.columns()
        for e, v in zip(exprs, fs(*(cols[s] for s in self.sampled), *self.params.values())):
            self._values[e] = np.array(v, dtype=float)

    def evaluate(self, expr, X: States) -> np.ndarray:
        """expr at the states X."""
        if self._values_of is X and expr in self._values:
            return self._values[expr].copy()
        cols = X.columns()
        return np.array(self.f(expr)(*(cols[s] for s in self.sampled), *self.params.values()), dtype=float)

    def neglected(self, a: Assumption):
        return self._symbolic.parse(a.neglected, self.ns, f"neglected quantity of {a.name!r}")


def paper_equations(mech):
    """The paper's equations of motion, from its typo-corrected energies (source 2), as a function
    pdd = f(p, pd, u) in the paper's coordinates [rad, m, per s, per s^2]: M pdd + C pd + G + Fv = Q.

    Independent of Pinocchio (sympy derivation, lambdified): integrating it reproduces the paper's
    own model, to compare with the URDF's variant that makes the paper's assumptions.
    """
    import sympy as sp

    pt = mech.spec.printed_terms
    if pt is None:
        raise ZooError(f"{mech.name} has no printed terms, so no paper equations")
    if pt.equations is not None:
        if callable(pt.equations):
            return pt.equations(mech)
        return _equations_of_terms(mech, pt, tuple(pt.equations["lhs"]), tuple(pt.equations["rhs"]),
                                   tuple(pt.equations.get("as_printed", ())))
    if not (pt.kinetic or pt.potential):
        raise ZooError(f"{mech.name}: the printed terms give no energies (kinetic, potential), so no paper equations")
    sym = PaperModel(pt, mech.coordinates.names, mech.params)
    el = sym.el
    u = [sym.ns[i] for i in pt.inputs]
    params = [sym.ns[k] for k in sym.params]
    rest = sp.Matrix(el.Q) - el.C * sp.Matrix(el.qd) - el.G - el.Fv
    M_f = sp.lambdify([el.q, params], el.M, modules="numpy", cse=True)
    r_f = sp.lambdify([el.q, el.qd, u, params], rest, modules="numpy", cse=True)
    values = list(sym.params.values())

    def acceleration(p, pd, uu):
        M = np.asarray(M_f(list(p), values), dtype=float)
        return np.linalg.solve(M, np.asarray(r_f(list(p), list(pd), list(uu), values), dtype=float).ravel())
    return acceleration


def _equations_of_terms(mech, pt, lhs_names, rhs_names, as_printed=()):
    """pdd = M(p)^-1 (rhs(p, pd, u) - rest(p, pd)) from printed EOM rows lhs = M pdd + rest (their
    corrected texts, linear in the accelerations) and generalised forces rhs (corrected texts; the
    terms in ``as_printed`` as printed: the paper's assumptions its equations keep)."""
    import sympy as sp
    sym = PaperModel(pt, mech.coordinates.names, mech.params)
    if len(lhs_names) != len(sym.coords) or len(rhs_names) != len(sym.coords):
        raise ModelError(f"{mech.name}: paper equations need one EOM row and one force per coordinate "
                         f"({len(sym.coords)}); got {len(lhs_names)} and {len(rhs_names)}")
    accs = [sym.ns[a] for a in sym.accs]
    def text(n):
        return sym.printed[n] if n in as_printed else sym.corrected[n]
    lhs = sp.Matrix([text(n) for n in lhs_names])
    rhs = sp.Matrix([text(n) for n in rhs_names])
    M = lhs.jacobian(accs)
    rest = lhs.subs({a: 0 for a in accs})
    if any(e.has(*accs) for e in M):
        raise ModelError(f"{mech.name}: the EOM rows {list(lhs_names)} are not linear in the accelerations")
    q, qd, u = [sym.ns[c] for c in sym.coords], [sym.ns[c] for c in sym.vels], [sym.ns[i] for i in pt.inputs]
    params = [sym.ns[k] for k in sym.params]
    free = (M.free_symbols | rest.free_symbols | rhs.free_symbols) - set(q + qd + u + params)
    if free:
        raise ModelError(f"{mech.name}: the paper equations use symbols that are not coordinates, rates, inputs "
                         f"or parameters: {sorted(map(str, free))}")
    M_f = sp.lambdify([q, params], M, modules="numpy", cse=True)
    r_f = sp.lambdify([q, qd, u, params], rhs - rest, modules="numpy", cse=True)
    values = list(sym.params.values())

    def acceleration(p, pd, uu):
        Mv = np.asarray(M_f(list(p), values), dtype=float)
        return np.linalg.solve(Mv, np.asarray(r_f(list(p), list(pd), list(uu), values), dtype=float).ravel())
    return acceleration
