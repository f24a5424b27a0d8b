"""Cross-check of a paper's printed equations of motion, term by term, against two references.

At the same states, in the paper's own coordinates, three sources are evaluated:

1. ``printed``: the paper's terms as transcribed, typos and all (and, where a typo is found, the
   corrected expression the mechanism module supplies);
2. ``energy``: the Euler-Lagrange terms derived with sympy from the paper's own energies after
   correcting only the listed transcription typos (``lagrangian_zoo.symbolic``);
3. ``urdf``: Pinocchio on the mechanism's model (CRBA, nonlinear effects, generalised gravity, RNEA
   derivatives, per-body energies, the library's friction model and input matrix), mapped to the
   paper's coordinates by the mechanism's coordinate map: M_p = J^T M J, forces f_p = J^T f. It is
   evaluated for the physically consistent model and for every variant that reproduces a named
   assumption of the paper.

Each term is classified:
  agrees               printed = energy = urdf (consistent model), within ``TOLERANCE``;
  paper typo           printed differs; the corrected expression agrees with the energy and the urdf
                       (the consistent model, or the variant of a named assumption);
  modelling assumption printed = energy, but energy != urdf (consistent) and the variant that
                       reproduces a named assumption of the paper agrees;
  unexplained          anything else.

Errors are relative to a scale per group of terms (all entries of M; all G; all C q' rows; all
energies; ...): at each state, max(the largest magnitude of the group's reference values (energy
and urdf) at that state, the median of that over the states), so that states where the whole
group vanishes (zero velocity, upright, q = 0 for C q') compare with the group's typical magnitude
instead of dividing round-off by ~0. ``TOLERANCE`` = 1e-9 relative:
double-precision evaluation of both references agrees to ~1e-15; the smallest physical discrepancy
seen so far (the axial inertia of the rotary pendulum's rod) is ~1e-4.

The Coriolis matrix is not unique. The printed C entries are first compared with the Christoffel
form derived from the paper's energy; if the (corrected) entries all equal it, entries are compared
one by one. Otherwise the paper uses another factorization: an entry C_ij is then judged by its
row's product, sum_l C_il q'_l with the other entries of the row corrected, and the rows
``<C>qdot<i>`` themselves are compared with the references.

A mechanism supplies only data: a ``PrintedTerms`` as ``SPEC.printed_terms``; its coordinate map
(``SPEC.coordinates``) must give ``jacobian`` and, unless it is a ``JointCoordinateMap`` (affine, so
dJ/dp = 0), ``jacobian_derivatives(model, p) -> (nv, n, n)`` with [:, :, k] = dJ/dp_k.
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from . import dynamics
from .coordinates import JointCoordinateMap
from .errors import ModelError, ZooError

TOLERANCE = 1e-9
SCALE_FLOOR = 1.0   # times the median magnitude of the group: see the module docstring
STATUSES = ("agrees", "paper typo", "modelling assumption", "unexplained")
KINDS = ("M", "C", "G", "Fv", "Q", "energy")
DEFAULT_RANGES = {"rad": (-math.pi, math.pi), "m": (-1.0, 1.0), "velocity": (-5.0, 5.0), "input": (-1.0, 1.0)}


# ----------------------------------------------------------------------------------------------
# What a mechanism supplies
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Term:
    """One printed term, named as in the paper (M11, C23, T1_22, G3, Ek2).

    kind: "M" (mass matrix entry), "C" (Coriolis/centrifugal matrix entry), "G" (gravity), "Fv"
    (friction), "Q" (generalised input force, right-hand side), "energy".
    index: 1-based (row, col) for M and C, (row,) for vectors, () for energies.
    printed: the expression as printed, in sympy syntax over the coordinate names, the velocity
    names (``d`` + coordinate: dq1), the input names and the parameter names; None if the paper does
    not print it (then it counts as 0, e.g. a C entry the paper uses but never defines).
    same_as: printed as "= <other term>" (e.g. M21 = M12); it then takes that term's expressions.
    energy: for kind "energy": "kinetic", "potential" or "lagrangian"; bodies: the URDF joints whose
    bodies it covers (() = all). Energies are compared up to a constant: each source minus its value
    at the reference state (at rest).
    """
    name: str
    kind: str
    index: tuple = ()
    printed: str | None = None
    equation: str = ""
    same_as: str | None = None
    energy: str = ""
    bodies: tuple = ()
    note: str = ""


@dataclass(frozen=True)
class Correction:
    """The corrected form of a printed term: ``replace`` pairs (printed fragment, corrected fragment),
    each fragment occurring exactly once in the printed text, or a whole expression ``expr``.
    reason: why this is a transcription error (which equation or argument shows it)."""
    term: str
    reason: str
    replace: tuple = ()
    expr: str | None = None

    def apply(self, printed: str | None) -> str:
        if self.expr is not None:
            return self.expr
        if printed is None:
            raise ModelError(f"correction of {self.term}: the term is not printed, give expr=")
        text = printed
        for old, new in self.replace:
            count = text.count(old)
            if count != 1:
                raise ModelError(f"correction of {self.term}: fragment {old!r} occurs {count} times "
                                 f"in {text!r}; it must occur exactly once")
            text = text.replace(old, new)
        return text


@dataclass(frozen=True)
class Assumption:
    """A simplification of the paper's energy that the consistent rigid-body model does not make.

    variant: the model variant that reproduces it; neglected: the kinetic energy the paper leaves
    out (sympy syntax), checked against Pinocchio's kinetic energy of the consistent model minus
    that of the variant."""
    name: str
    variant: str
    neglected: str
    description: str = ""


@dataclass(frozen=True)
class PrintedTerms:
    """Everything the cross-check needs from a mechanism's paper.

    kinetic, potential: names of the energy terms whose corrected expressions sum to the paper's T
    and V (the energies the Euler-Lagrange terms are derived from). dissipation: the paper's Rayleigh
    function D (Fv = dD/dq'); input_power: virtual power of the inputs (Q = dP/dq'); inputs: the
    input symbols in the order of the mechanism's actuators. special_states: name -> configuration
    (each is checked at rest and moving). reference: configuration at which energies are matched
    (default 0). ranges: symbol -> (low, high) for the random states (defaults: angles +-pi, lengths
    +-1 m, velocities +-5 /s, inputs +-1).
    """
    source: str
    terms: tuple
    kinetic: tuple
    potential: tuple
    dissipation: str | None = None
    input_power: str | None = None
    inputs: tuple = ()
    corrections: tuple = ()
    assumptions: tuple = ()
    special_states: dict = field(default_factory=dict)
    reference: tuple | None = None
    ranges: dict = field(default_factory=dict)

    def term(self, name: str) -> Term:
        for t in self.terms:
            if t.name == name:
                return t
        raise ZooError(f"no printed term {name!r}; terms: {', '.join(t.name for t in self.terms)}")

    def correction(self, name: str) -> Correction | None:
        found = [c for c in self.corrections if c.term == name]
        return found[0] if found else None


# ----------------------------------------------------------------------------------------------
# Source 1 and 2: parsing and the symbolic derivation
# ----------------------------------------------------------------------------------------------

class _Symbolic:
    """Printed and corrected expressions of every term and the Euler-Lagrange terms of the paper's
    corrected energies, all as vectorised numpy functions of (coordinates, velocities, inputs)."""

    def __init__(self, pt: PrintedTerms, coord_names, params: dict):
        from . import symbolic   # sympy is imported only when a check runs, not with every mechanism
        self._symbolic = symbolic
        self.pt = pt
        self.coords = tuple(coord_names)
        self.vels = tuple("d" + c for c in self.coords)
        self.inputs = tuple(pt.inputs)
        self.params = dict(params)
        ns = symbolic.symbols(self.coords + self.vels + self.inputs + tuple(self.params))
        self.q = [ns[c] for c in self.coords]
        self.qd = [ns[c] for c in self.vels]
        args = [ns[c] for c in self.coords + self.vels + self.inputs] + [ns[p] for p in self.params]
        names = {t.name for t in pt.terms}
        for c in pt.corrections:
            if c.term not in names:
                raise ModelError(f"correction for unknown term {c.term!r}")
        self.printed, self.corrected, self.text = {}, {}, {}
        for t in pt.terms:
            if t.kind not in KINDS:
                raise ModelError(f"term {t.name}: unknown kind {t.kind!r}; allowed: {', '.join(KINDS)}")
            if t.same_as is not None:
                if t.same_as not in self.printed:
                    raise ModelError(f"term {t.name} = {t.same_as}: {t.same_as} must be declared before it")
                self.printed[t.name] = self.printed[t.same_as]
                self.corrected[t.name] = self.corrected[t.same_as]
                self.text[t.name] = self.text[t.same_as]
                continue
            printed = 0 if t.printed is None else symbolic.parse(t.printed, ns, f"{t.name} as printed")
            corr = pt.correction(t.name)
            text = corr.apply(t.printed) if corr else t.printed
            self.text[t.name] = text
            self.printed[t.name] = printed
            self.corrected[t.name] = printed if corr is None else symbolic.parse(text, ns, f"{t.name} corrected")
        T = sum((self.corrected[k] for k in pt.kinetic), 0)
        V = sum((self.corrected[k] for k in pt.potential), 0)
        D = 0 if pt.dissipation is None else symbolic.parse(pt.dissipation, ns, "dissipation")
        P = 0 if pt.input_power is None else symbolic.parse(pt.input_power, ns, "input power")
        self.el = symbolic.euler_lagrange(T, V, self.q, self.qd, D, P)
        self.args = args
        self.ns = ns
        self._cache = {}

    def f(self, expr):
        if expr not in self._cache:
            self._cache[expr] = self._symbolic.numeric(expr, self.args)
        return self._cache[expr]

    def evaluate(self, expr, X) -> np.ndarray:
        """expr at the states X = (P, PD, U) (arrays N x n, N x n, N x nu)."""
        P, PD, U = X
        cols = [P[:, i] for i in range(P.shape[1])] + [PD[:, i] for i in range(PD.shape[1])]
        cols += [U[:, i] for i in range(U.shape[1])]
        return np.array(self.f(expr)(*cols, *self.params.values()), dtype=float)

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
    sym = _Symbolic(pt, mech.coordinates.names, mech.params)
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


# ----------------------------------------------------------------------------------------------
# Source 3: Pinocchio, mapped to the paper's coordinates
# ----------------------------------------------------------------------------------------------

def _jacobian_derivatives(cmap, model, p) -> np.ndarray:
    """dJ/dp as (nv, n, n), [:, :, k] = dJ/dp_k."""
    if hasattr(cmap, "jacobian_derivatives"):
        return np.asarray(cmap.jacobian_derivatives(model, p), dtype=float)
    if isinstance(cmap, JointCoordinateMap):   # affine in the joint coordinates: J is constant
        return np.zeros((model.nv, cmap.size, cmap.size))
    raise ModelError(f"coordinate map {type(cmap).__name__} is not affine and has no "
                     "jacobian_derivatives(model, p); the cross-check needs dJ/dp to map C and dM/dq")


def _body_potentials(model, data, q) -> np.ndarray:
    """-m_i g . c_i of each body (Pinocchio gives only the total, computePotentialEnergy)."""
    pin.forwardKinematics(model, data, q)
    g = model.gravity.linear
    return np.array([-model.inertias[i].mass * float(g @ data.oMi[i].act(model.inertias[i].lever))
                     for i in range(1, model.njoints)])


def urdf_terms(mech, X) -> dict:
    """Pinocchio's terms in the paper's coordinates at the states X = (P, PD, U).

    Returns arrays over the N states: M (N,n,n); Cqd = C(p,p')p' (N,n); Chr, the Christoffel C from
    dM/dq (N,n,n); G, Fv (= minus the library's friction force), Q = J^T B u (N,n); KE, PE per body
    (N, bodies), with the body (joint) names in "bodies".

    dM/dq is exact: with gravity switched off and v = 0, RNEA gives tau = M(q) a, so the derivative
    of RNEA at a = e_j (computeRNEADerivatives' dtau/dq) is dM[:, j]/dq.
    """
    model = mech.model
    data = model.createData()
    model0 = pin.Model(model)
    model0.gravity.setZero()
    data0 = model0.createData()
    cmap, B = mech.coordinates, mech.input_matrix()
    P, PD, U = X
    N, n, nv = P.shape[0], P.shape[1], model.nv
    out = {k: np.empty((N, n, n)) for k in ("M", "Chr")}
    out.update({k: np.empty((N, n)) for k in ("Cqd", "G", "Fv", "Q")})
    out["KE"] = np.empty((N, model.njoints - 1))
    out["PE"] = np.empty((N, model.njoints - 1))
    out["bodies"] = list(model.names[1:])
    zero, eye = np.zeros(nv), np.eye(nv)
    for k in range(N):
        q, v = cmap.to_model(model, P[k], PD[k])
        J = cmap.jacobian(model, P[k])
        dJ = _jacobian_derivatives(cmap, model, P[k])
        Mq = dynamics.mass_matrix(model, data, q)
        h = dynamics.nonlinear_effects(model, data, q, v)
        g = dynamics.gravity(model, data, q)
        dMq = np.empty((nv, nv, nv))        # [a, j, i] = dM_aj / dq_i
        for j in range(nv):
            dMq[:, j, :] = pin.computeRNEADerivatives(model0, data0, q, zero, eye[j])[0]
        dMp = np.empty((n, n, n))           # [i, j, k] = dM_p,ij / dp_k
        for c in range(n):
            dMp[:, :, c] = J.T @ (dMq @ J[:, c]) @ J + dJ[:, :, c].T @ Mq @ J + J.T @ Mq @ dJ[:, :, c]
        gamma = 0.5 * (dMp + np.einsum("ikj->ijk", dMp) - np.einsum("jki->ijk", dMp))
        Jdot = dJ @ PD[k]
        out["M"][k] = J.T @ Mq @ J
        out["Chr"][k] = gamma @ PD[k]
        out["Cqd"][k] = J.T @ (h - g + Mq @ Jdot @ PD[k])
        out["G"][k] = J.T @ g
        out["Fv"][k] = J.T @ -dynamics.joint_friction(model, v)
        out["Q"][k] = J.T @ (B @ U[k])
        out["KE"][k] = list(dynamics.body_kinetic_energies(model, data, q, v).values())
        out["PE"][k] = _body_potentials(model, data, q)
    return out


# ----------------------------------------------------------------------------------------------
# States
# ----------------------------------------------------------------------------------------------

def sample_states(pt: PrintedTerms, cmap, n_inputs: int, n_states: int, seed: int):
    """(P, PD, U, labels): the special states (zero and each named configuration, at rest and
    moving), then ``n_states`` uniform random states, all from ``numpy.random.default_rng(seed)``."""
    rng = np.random.default_rng(seed)
    n = cmap.size
    names = cmap.names
    units = getattr(cmap, "units", ("rad",) * n)

    def bounds(symbol, default):
        return pt.ranges.get(symbol, default)
    lo_p, hi_p = np.array([bounds(c, DEFAULT_RANGES.get(u, DEFAULT_RANGES["m"])) for c, u in zip(names, units)]).T
    lo_v, hi_v = np.array([bounds("d" + c, DEFAULT_RANGES["velocity"]) for c in names]).T
    lo_u, hi_u = np.array([bounds(s, DEFAULT_RANGES["input"]) for s in pt.inputs]).reshape(-1, 2).T
    specials = {"zero": np.zeros(n)}
    specials.update({k: np.asarray(v, dtype=float) for k, v in pt.special_states.items()})
    P, PD, U, labels = [], [], [], []
    for name, p in specials.items():
        for moving in (False, True):
            P.append(p)
            PD.append(rng.uniform(lo_v, hi_v) if moving else np.zeros(n))
            U.append(rng.uniform(lo_u, hi_u))
            labels.append(f"{name} ({'moving' if moving else 'at rest'})")
    for k in range(n_states):
        P.append(rng.uniform(lo_p, hi_p))
        PD.append(rng.uniform(lo_v, hi_v))
        U.append(rng.uniform(lo_u, hi_u))
        labels.append(f"random #{k}")
    return np.array(P), np.array(PD), np.array(U).reshape(len(P), n_inputs), labels


# ----------------------------------------------------------------------------------------------
# The report
# ----------------------------------------------------------------------------------------------

@dataclass
class TermResult:
    """One term's verdict. max_abs_err, max_rel_err: the printed term against the URDF's consistent
    model (the size of the discrepancy); errors: every comparison, name -> (max abs, max rel, worst
    state)."""
    term: str
    kind: str
    status: str
    max_abs_err: float
    max_rel_err: float
    note: str
    printed: str | None
    corrected: str | None
    equation: str = ""
    assumption: str | None = None
    variant: str | None = None    # the URDF variant the (corrected) term agrees with, if not consistent
    worst_state: str = ""
    errors: dict = field(default_factory=dict)
    fragments: tuple = ()
    reason: str = ""

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in ("term", "status", "max_abs_err", "max_rel_err", "note",
                                           "corrected", "printed", "equation", "assumption", "variant", "worst_state")}
        d["errors"] = {k: {"max_abs_err": a, "max_rel_err": r, "worst_state": w}
                       for k, (a, r, w) in self.errors.items()}
        return d


@dataclass
class CrossCheckReport:
    mechanism: str
    source: str
    n_states: int
    n_special: int
    seed: int
    tolerance: float
    parameters: dict
    terms: list
    coriolis: dict
    assumptions: list
    elapsed_s: float = 0.0

    @property
    def totals(self) -> dict:
        out = {s: 0 for s in STATUSES}
        for t in self.terms:
            out[t.status] += 1
        out["terms"] = len(self.terms)
        return out

    def result(self, name: str) -> TermResult:
        for t in self.terms:
            if t.term == name:
                return t
        raise ZooError(f"no term {name!r} in the report; terms: {', '.join(t.term for t in self.terms)}")

    def to_dict(self) -> dict:
        return {"mechanism": self.mechanism, "source": self.source, "n_states": self.n_states,
                "n_special_states": self.n_special, "seed": self.seed, "tolerance": self.tolerance,
                "relative_error": "abs error / max(group magnitude at the state, its median over the states)",
                "totals": self.totals, "terms": [t.to_dict() for t in self.terms],
                "coriolis": self.coriolis, "assumptions": self.assumptions,
                "elapsed_s": self.elapsed_s}

    def to_json(self, indent: int = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    def to_table(self) -> str:
        rows = [(t.term, t.status, f"{t.max_abs_err:.3g}", f"{t.max_rel_err:.3g}", t.note) for t in self.terms]
        head = ("term", "status", "max abs err", "max rel err", "note")
        w = [max(len(r[i]) for r in rows + [head]) for i in range(4)]
        fmt = "  ".join(f"{{:<{x}}}" for x in w) + "  {}"
        lines = [f"{self.mechanism}: {self.source}",
                 f"{self.n_states} random + {self.n_special} special states, seed {self.seed}; "
                 f"agrees = within {self.tolerance:g} relative; errors: printed vs the URDF (consistent model)",
                 fmt.format(*head), fmt.format(*("-" * x for x in w), "-" * 4)]
        lines += [fmt.format(*r) for r in rows]
        tot = self.totals
        lines.append("totals: " + ", ".join(f"{tot[s]} {s}" for s in STATUSES) + f" ({tot['terms']} terms)")
        lines.append(f"Coriolis form: {self.coriolis['summary']}")
        for a in self.assumptions:
            lines.append(f"assumption {a['name']!r} (variant {a['variant']}): neglected {a['neglected']}; "
                         f"median {a['median_fraction_of_T']:.2g} of T, max {a['max_fraction_of_T']:.2g}")
        return "\n".join(lines)


def _scale(refs: list) -> np.ndarray:
    s = np.max(np.abs(np.array(refs)), axis=0)
    med = float(np.median(s))
    floor = SCALE_FLOOR * med if med > 0 else (float(s.max()) if s.max() > 0 else 1.0)
    return np.maximum(s, floor)


def _err(a, b, scale, labels):
    d = np.abs(np.asarray(a) - np.asarray(b))
    rel = d / scale
    k = int(np.argmax(rel))
    return float(d.max()), float(rel.max()), labels[k]


def _group_scales(values: dict) -> dict:
    """group -> per-state scale from the reference values (energy and every URDF variant) of all
    the group's terms."""
    refs = {}
    for v in values.values():
        refs.setdefault(v["group"], []).extend(
            ([v["energy"]] if v["energy"] is not None else []) + list(v["urdf"].values()))
    return {g: _scale(r) for g, r in refs.items()}


def _classify(e: dict, has_correction: bool, assumption_of: dict, tol: float):
    """(status, variant that reproduces the paper or None, note) from the comparisons in ``e``."""
    def ok(key):
        return key in e and e[key][1] <= tol
    agree_a = [v for v in assumption_of if ok(f"energy~urdf:{v}")]
    if ok("printed~energy"):
        if ok("energy~urdf"):
            return "agrees", None, "printed = paper's energy = URDF"
        if agree_a:
            v = agree_a[0]
            return "modelling assumption", v, (f"printed = paper's energy; the consistent URDF differs "
                                               f"(paper neglects {assumption_of[v]}); variant {v} agrees")
        return "unexplained", None, "printed = paper's energy, but the URDF differs (no named assumption explains it)"
    if not has_correction:
        return "unexplained", None, "printed differs from the paper's energy; no correction given"
    if not ok("corrected~energy"):
        return "unexplained", None, "printed differs from the paper's energy and so does the correction"
    if ok("corrected~urdf"):
        return "paper typo", None, "corrected = paper's energy = URDF"
    fixed = [v for v in agree_a if ok(f"corrected~urdf:{v}")]
    if fixed:
        v = fixed[0]
        return "paper typo", v, (f"corrected = paper's energy = URDF variant {v} "
                                 f"(paper also neglects {assumption_of[v]})")
    return "unexplained", None, "corrected agrees with the paper's energy, but the URDF differs"


# all states are evaluated at once in memory: ~2.6 kB each (measured at 2e4 states), so 1e5 is ~0.3 GB, ~30 s
MAX_STATES = 100_000

def run_check(mech_or_name, n_states: int = 200, seed: int = 0, tolerance: float = TOLERANCE,
              **overrides) -> CrossCheckReport:
    """Cross-check a mechanism's printed terms (``SPEC.printed_terms``) at ``n_states`` seeded random
    states plus its special states; parameter ``overrides`` as for ``load``."""
    from .mechanism import load
    from .mechanisms import get, names

    if isinstance(n_states, bool) or not isinstance(n_states, (int, np.integer)) or not 1 <= n_states <= MAX_STATES:
        raise ZooError(f"number of random states (--states) must be an integer from 1 to {MAX_STATES:,}, "
                       f"got {n_states!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ZooError(f"seed (--seed) must be a non-negative integer, got {seed!r}")
    start = time.perf_counter()
    mech = load(mech_or_name, **overrides) if isinstance(mech_or_name, str) else mech_or_name
    pt = mech.spec.printed_terms
    if pt is None:
        have = [n for n in names() if get(n).printed_terms is not None]
        raise ZooError(f"mechanism {mech.name!r} has no printed terms to cross-check (its SPEC.printed_terms "
                       f"is not set); mechanisms with printed terms: {', '.join(have) or '(none)'}")
    cmap = mech.coordinates
    sym = _Symbolic(pt, cmap.names, mech.params)
    P, PD, U, labels = sample_states(pt, cmap, len(pt.inputs), n_states, seed)
    ref = np.zeros(cmap.size) if pt.reference is None else np.asarray(pt.reference, dtype=float)
    # the reference state (at rest, no input) is appended last: energies are compared up to a constant
    X = (np.vstack([P, ref]), np.vstack([PD, np.zeros(cmap.size)]), np.vstack([U, np.zeros(U.shape[1])]))
    variants = {"consistent": mech}
    variants.update({a.variant: mech.with_variant(a.variant) for a in pt.assumptions})
    urdf = {v: urdf_terms(m, X) for v, m in variants.items()}
    assumption_of = {a.variant: a.name for a in pt.assumptions}
    values = _assemble(sym, pt, X, urdf)
    c_values, coriolis = _coriolis(sym, pt, X, urdf, tolerance, labels)
    values.update(c_values)
    # report in the paper's order, the rows C q' right after the last C entry
    order = [t.name for t in pt.terms]
    rows = [k for k, v in c_values.items() if v["kind"] == "Cqdot"]
    if rows:
        last = max(i for i, t in enumerate(pt.terms) if t.kind == "C")
        order[last + 1:last + 1] = rows
    values = {k: values[k] for k in order}
    scales = _group_scales(values)
    results = []
    for name, v in values.items():
        scale = scales[v["group"]]
        S = v["energy"] if v["energy"] is not None else v["urdf"]["consistent"]
        e = {"printed~energy": _err(v["printed"], S, scale, labels),
             "corrected~energy": _err(v["corrected"], S, scale, labels),
             "printed~urdf": _err(v["printed"], v["urdf"]["consistent"], scale, labels),
             "corrected~urdf": _err(v["corrected"], v["urdf"]["consistent"], scale, labels),
             "energy~urdf": _err(S, v["urdf"]["consistent"], scale, labels)}
        for var in assumption_of:
            e[f"energy~urdf:{var}"] = _err(S, v["urdf"][var], scale, labels)
            e[f"corrected~urdf:{var}"] = _err(v["corrected"], v["urdf"][var], scale, labels)
            e[f"printed~urdf:{var}"] = _err(v["printed"], v["urdf"][var], scale, labels)
        status, variant, why = _classify(e, v["has_correction"], assumption_of, tolerance)
        corr = pt.correction(v["source_term"]) if v["has_correction"] else None
        a, r, w = e["printed~urdf"]
        results.append(TermResult(
            term=name, kind=v["kind"], status=status, max_abs_err=a, max_rel_err=r,
            note="; ".join(x for x in (v["note"], why) if x),
            printed=v["printed_text"], corrected=v["corrected_text"] if status == "paper typo" else None,
            equation=v["equation"], assumption=assumption_of.get(variant), variant=variant,
            worst_state=w, errors=e,
            fragments=tuple(corr.replace) if corr is not None and corr.expr is None else (),
            reason=corr.reason if corr is not None else ""))
    assumptions = [_assumption_size(sym, a, X, urdf, labels) for a in pt.assumptions]
    report = CrossCheckReport(mech.name, pt.source, n_states, len(labels) - n_states, seed, tolerance,
                              dict(mech.params), results, coriolis, assumptions)
    report.elapsed_s = time.perf_counter() - start
    return report


def _strip(a):
    """Drop the appended reference state."""
    return a[:-1]


def _assemble(sym: _Symbolic, pt: PrintedTerms, X, urdf) -> dict:
    """name -> {"printed", "corrected", "energy", "urdf": {variant: array}, ...} over the states
    (reference state removed; energies offset by their reference values), for all but C terms."""
    el = sym.el
    out = {}

    def entry(t: Term, printed, corrected, energy, urdf_values):
        out[t.name] = dict(kind=t.kind, group=t.kind, printed=printed, corrected=corrected, energy=energy,
                           urdf=urdf_values, note=t.note, equation=t.equation, printed_text=_printed_text(t),
                           corrected_text=sym.text.get(t.name), source_term=_source(t),
                           has_correction=pt.correction(_source(t)) is not None)

    ev = sym.evaluate
    for t in pt.terms:
        i = t.index[0] - 1 if t.index else None
        if t.kind == "M":
            j = t.index[1] - 1
            entry(t, _strip(ev(sym.printed[t.name], X)), _strip(ev(sym.corrected[t.name], X)),
                  _strip(ev(el.M[i, j], X)), {v: _strip(u["M"][:, i, j]) for v, u in urdf.items()})
        elif t.kind in ("G", "Fv", "Q"):
            e = {"G": el.G, "Fv": el.Fv, "Q": el.Q}[t.kind][i]
            energy = None if (t.kind == "Fv" and pt.dissipation is None) or \
                (t.kind == "Q" and pt.input_power is None) else _strip(ev(e, X))
            entry(t, _strip(ev(sym.printed[t.name], X)), _strip(ev(sym.corrected[t.name], X)), energy,
                  {v: _strip(u[t.kind][:, i]) for v, u in urdf.items()})
        elif t.kind == "energy":
            if t.energy not in ("kinetic", "potential", "lagrangian"):
                raise ModelError(f"energy term {t.name}: energy must be kinetic, potential or lagrangian")

            def offset(a):
                return a[:-1] - a[-1]
            if t.name in pt.kinetic or t.name in pt.potential:
                energy = sym.corrected[t.name]
            elif t.energy == "lagrangian":
                energy = el.T - el.V
            else:
                energy = el.T if t.energy == "kinetic" else el.V
            u_vals = {}
            for v, u in urdf.items():
                idx = [u["bodies"].index(b) for b in t.bodies] if t.bodies else list(range(len(u["bodies"])))
                ke, pe = u["KE"][:, idx].sum(axis=1), u["PE"][:, idx].sum(axis=1)
                u_vals[v] = offset({"kinetic": ke, "potential": pe, "lagrangian": ke - pe}[t.energy])
            entry(t, offset(ev(sym.printed[t.name], X)), offset(ev(sym.corrected[t.name], X)),
                  offset(ev(energy, X)), u_vals)
    return out


def _source(t: Term) -> str:
    return t.same_as or t.name


def _printed_text(t: Term) -> str:
    if t.same_as:
        return f"= {t.same_as}"
    return "(not printed)" if t.printed is None else t.printed


def _coriolis(sym, pt, X, urdf, tol, labels):
    """Values of the rows C(p, p')p' and of the printed C entries, and the form of the paper's C.

    The corrected entries are compared with the Christoffel entries of the paper's energy (and with
    dM/dt, the other common choice). If they all equal the Christoffel entries, entries are compared
    one by one with the Christoffel entries of the energy and of the URDF; otherwise an entry C_ij is
    judged by its row: sum_l C_il p'_l with C_ij as printed and the other entries corrected.
    """
    import sympy as sp
    cterms = [t for t in pt.terms if t.kind == "C"]
    if not cterms:
        return {}, {"form": None, "summary": "no C terms printed", "entries": {}}
    el, ev = sym.el, sym.evaluate
    PD = _strip(X[1])
    n = len(sym.coords)
    rows = sorted({t.index[0] - 1 for t in cterms})
    by_index = {(t.index[0] - 1, t.index[1] - 1): t for t in cterms}
    missing = [f"({i + 1},{j + 1})" for i in rows for j in range(n) if (i, j) not in by_index]
    if missing:
        raise ModelError(f"C entries {', '.join(missing)} are not declared; declare every entry of a "
                         "printed row (printed=None for entries the paper does not print)")
    symbol = cterms[0].name.rstrip("0123456789_")
    Cqd = el.C * sp.Matrix(sym.qd)
    printed = {t.name: _strip(ev(sym.printed[t.name], X)) for t in cterms}
    corrected = {t.name: _strip(ev(sym.corrected[t.name], X)) for t in cterms}
    christ = {t.name: _strip(ev(el.C[i, j], X)) for (i, j), t in by_index.items()}
    mdot = {t.name: _strip(ev(el.Mdot[i, j], X)) for (i, j), t in by_index.items()}
    scale = _scale(list(christ.values()) + [_strip(u["Chr"][:, i, j]) for (i, j) in by_index for u in urdf.values()])

    def same(a, b):
        return _err(a, b, scale, labels)[1] <= tol
    flags = {k: {"christoffel": same(corrected[k], christ[k]), "dM/dt": same(corrected[k], mdot[k]),
                 "printed_christoffel": same(printed[k], christ[k])} for k in christ}
    christoffel = all(f["christoffel"] for f in flags.values())
    values = {}
    for i in rows:
        fixed = [by_index[i, j].name for j in range(n) if pt.correction(_source(by_index[i, j]))]
        name = f"{symbol}qdot{i + 1}"
        values[name] = dict(
            kind="Cqdot", group="Cqdot", equation=cterms[0].equation, note=f"row {i + 1} of C(q,q')q'",
            printed=sum(printed[by_index[i, j].name] * PD[:, j] for j in range(n)),
            corrected=sum(corrected[by_index[i, j].name] * PD[:, j] for j in range(n)),
            energy=_strip(ev(Cqd[i], X)), urdf={v: _strip(u["Cqd"][:, i]) for v, u in urdf.items()},
            printed_text=" + ".join(f"{by_index[i, j].name}*d{sym.coords[j]}" for j in range(n)),
            corrected_text=("with corrected " + ", ".join(fixed)) if fixed else None,
            has_correction=bool(fixed), source_term=name)
    for (i, j), t in sorted(by_index.items()):
        base = dict(kind="C", equation=t.equation, printed_text=_printed_text(t),
                    corrected_text=sym.text.get(t.name), source_term=_source(t),
                    has_correction=pt.correction(_source(t)) is not None)
        if christoffel:
            values[t.name] = dict(base, group="C", printed=printed[t.name], corrected=corrected[t.name],
                                  energy=christ[t.name], urdf={v: _strip(u["Chr"][:, i, j]) for v, u in urdf.items()},
                                  note=t.note)
        else:
            row = values[f"{symbol}qdot{i + 1}"]
            values[t.name] = dict(base, group="Cqdot", corrected=row["corrected"], energy=row["energy"],
                                  printed=row["corrected"] + (printed[t.name] - corrected[t.name]) * PD[:, j],
                                  urdf=dict(row["urdf"]),
                                  note="; ".join(x for x in (t.note, f"judged by row {i + 1}'s product") if x))
    if christoffel:
        summary = "Christoffel form: every printed entry is compared with Gamma_ijk q'_k"
    else:
        chr_names = [k for k, f in flags.items() if f["christoffel"]]
        mdot_names = [k for k, f in flags.items() if f["dM/dt"]]
        summary = ("not the Christoffel form (corrected entries equal to Christoffel entries: "
                   f"{', '.join(chr_names) or 'none'}; equal to dM/dt entries: {', '.join(mdot_names) or 'none'}); "
                   "entries are judged by their rows' products")
    u_chr = {v: max(_err(_strip(u["Chr"][:, i, j]), christ[t.name], scale, labels)[1]
                    for (i, j), t in by_index.items()) for v, u in urdf.items()}
    return values, {"form": "christoffel" if christoffel else "other factorization", "summary": summary,
                    "entries": flags, "energy_vs_urdf_christoffel_max_rel_err": u_chr}


def _assumption_size(sym, a: Assumption, X, urdf, labels) -> dict:
    """Size of the neglected kinetic energy at the sampled states, and whether it is exactly the
    difference between the consistent model and the variant."""
    neg = _strip(sym.evaluate(sym.neglected(a), X))
    ke_c = urdf["consistent"]["KE"][:-1].sum(axis=1)
    ke_a = urdf[a.variant]["KE"][:-1].sum(axis=1)
    moving = ke_c > 0
    frac = np.abs(neg[moving]) / ke_c[moving]
    scale = _scale([ke_c])
    return {"name": a.name, "variant": a.variant, "neglected": a.neglected, "description": a.description,
            "median_J": float(np.median(np.abs(neg))), "max_J": float(np.max(np.abs(neg))),
            "median_fraction_of_T": float(np.median(frac)), "max_fraction_of_T": float(np.max(frac)),
            "explained_max_rel_err": _err(ke_c - ke_a, neg, scale, labels)[1]}


# ----------------------------------------------------------------------------------------------
# Model card and notebook helpers
# ----------------------------------------------------------------------------------------------

def _code(text: str) -> str:
    return f"`{text}`" if text else "(deleted)"


def _rows_corrected(rows, tol: float) -> str:
    """What the corrections achieve on the rows, from the rows' own corrected errors."""
    bad = [t.term for t in rows if t.errors["corrected~energy"][1] > tol]
    if not bad:
        return "with the corrections above every row agrees with the paper's energy."
    return f"even with the corrections, {', '.join(bad)} still differ from the paper's energy."


def _row_verdict(rel_err: float, tol: float) -> str:
    return "agrees" if rel_err <= tol else f"off by up to {rel_err:.2g}"


def errata_markdown(report: CrossCheckReport) -> str:
    """The model card's errata section: typos (term, as printed, corrected, evidence), the modelling
    assumptions and the form of C. Only rounded, seed-determined numbers appear, so the text is
    reproducible."""
    lines = [f"Generated from `lagrangian-zoo check {report.mechanism}` ({report.n_states} random and "
             f"{report.n_special} special states, seed {report.seed}; \"agrees\" = within "
             f"{report.tolerance:g} relative to the magnitude of the term's group). Source: {report.source}.", ""]
    typos = [t for t in report.terms if t.status == "paper typo" and t.kind != "Cqdot"]
    lines += ["| term | as printed | corrected | evidence |", "|---|---|---|---|"]
    for t in typos:
        if t.fragments:
            printed = "; ".join(_code(old) for old, _ in t.fragments)
            corrected = "; ".join(_code(new) for _, new in t.fragments)
        else:
            printed = "(not printed)" if t.printed == "(not printed)" else _code(t.printed)
            corrected = _code(t.corrected)
        against = f"the URDF variant `{t.variant}`" if t.variant else "the URDF"
        off = t.errors[f"printed~urdf:{t.variant}" if t.variant else "printed~urdf"][1]
        evidence = (f"{t.reason} As printed it differs from Pinocchio on {against} by up to {off:.2g} "
                    f"(relative); corrected it agrees with the paper's energy and {against}.")
        where = f" ({t.equation})" if t.equation else ""
        lines.append(f"| {t.term}{where} | {printed} | {corrected} | {evidence} |")
    rows = [t for t in report.terms if t.kind == "Cqdot"]
    if rows:
        lines += ["", "Rows of C(q, q')q' with every entry as printed (not-printed entries as 0): "
                  + ", ".join(f"{t.term} {_row_verdict(t.errors['printed~energy'][1], report.tolerance)}"
                              for t in rows) + "; " + _rows_corrected(rows, report.tolerance) + " "
                  f"Form of the printed C: {report.coriolis['summary']}."]
    if report.assumptions:
        lines += ["", "Modelling assumptions of the paper (not typos: the paper's energy omits them; the named "
                  "variant reproduces them):", "",
                  "| assumption | neglected kinetic energy | size at the random states | variant | terms affected |",
                  "|---|---|---|---|---|"]
        for a in report.assumptions:
            affected = [t.term for t in report.terms if t.assumption == a["name"]]
            lines.append(f"| {a['name']} | `{a['neglected']}` | median {a['median_fraction_of_T']:.2g}, max "
                         f"{a['max_fraction_of_T']:.2g} of the kinetic energy | `{a['variant']}` | "
                         f"{', '.join(affected)} |")
    return "\n".join(lines) + "\n"


def update_model_card(name: str, **kwargs) -> bool:
    """Rewrite the errata section of ``robots/<name>/README.md`` from a fresh check; True if changed."""
    from .model_card import update_section
    return update_section(name, "errata", errata_markdown(run_check(name, **kwargs)))


STATUS_COLORS = {"agrees": "tab:green", "paper typo": "tab:orange", "modelling assumption": "tab:blue",
                 "unexplained": "tab:red"}


def plot_discrepancies(report: CrossCheckReport, ax=None):
    """Bar chart (log scale) of each term's max relative error, printed vs the URDF (consistent),
    coloured by status; dots: the corrected term against the URDF variant that matches the paper.

    Without ``ax`` the figure is made with constrained layout, so that a plain ``savefig`` keeps the
    legend (placed right of the axes); with a caller's ``ax`` the layout is the caller's."""
    import matplotlib.patches
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(max(8, 0.32 * len(report.terms)), 4), layout="constrained")
    floor = 1e-17
    names = [t.term for t in report.terms]
    x = np.arange(len(names))
    ax.bar(x, [max(t.max_rel_err, floor) for t in report.terms],
           color=[STATUS_COLORS[t.status] for t in report.terms])
    best = [min([t.errors["corrected~urdf"][1]]
                + [e[1] for k, e in t.errors.items() if k.startswith("corrected~urdf:")])
            for t in report.terms]
    ax.plot(x, [max(b, floor) for b in best], "k.", label="corrected vs URDF (best variant)")
    ax.axhline(report.tolerance, color="k", lw=0.8, ls="--", label=f"tolerance {report.tolerance:g}")
    ax.set_yscale("log")
    ax.set_xticks(x, names, rotation=90)
    ax.set_ylabel("max relative error, printed vs URDF")
    handles = [matplotlib.patches.Patch(color=c, label=s) for s, c in STATUS_COLORS.items()]
    ax.legend(handles=handles + ax.get_legend_handles_labels()[0], fontsize=7, loc="upper left",
              bbox_to_anchor=(1.01, 1.0))
    ax.set_title(f"{report.mechanism}: printed terms against Pinocchio ({report.n_states + report.n_special} "
                 f"states: {report.n_states} random, {report.n_special} special)")
    return ax
