"""Euler-Lagrange terms derived symbolically (sympy) from a kinetic and a potential energy.

For generalised coordinates p with velocities pd, a kinetic energy
T = 1/2 pd^T M(p) pd + b(p) . pd + T0(p) (quadratic, linear and velocity-free parts; b and T0 arise
in rotating frames and with moving constraints), a potential V(p), a Rayleigh dissipation function
D(p, pd) and the virtual power of the inputs P(p, pd, u), the equations of motion are

    M(p) pdd + C(p, pd) pd + G(p) + Fv(p, pd) = Q(p, u)

with M = d2T/dpd2, G = dV/dp - dT0/dp, Fv = dD/dpd, Q = dP/dpd and
C = sum_k Gamma_ijk pd_k + Gy_ij: the Christoffel form, Gamma_ijk = 1/2 (dM_ij/dp_k + dM_ik/dp_j -
dM_jk/dp_i), plus the gyroscopic matrix of the linear part, Gy_ij = db_i/dp_j - db_j/dp_i
(skew-symmetric: d/dt(b_i) - d(b . pd)/dp_i = Gy_ij pd_j). Without linear terms C is the Christoffel
form. (Any other C with the same product C pd is an equally valid factorization; this one keeps
dM/dt - 2C skew-symmetric.)

Expressions are written as strings in sympy syntax (``"m3*l3**2*sin(q3)**2"``) over named symbols;
``parse`` turns them into sympy expressions without letting sympy's own names (I, E, S, N, beta,
gamma, ...) capture a parameter's name, and ``numeric`` lambdifies them for vectorised evaluation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from .errors import ModelError


def symbols(names) -> dict[str, sp.Symbol]:
    """Real sympy symbols by name."""
    return {name: sp.Symbol(name, real=True) for name in names}


def state_namespace(parameters=(), coordinates=(), extra=()) -> dict[str, sp.Symbol]:
    """Real symbols for a paper's formulas over a state, named as the cross-check samples one:
    ``parameters`` (names, or objects with a ``name`` such as ``spec.Parameter``), the coordinates q,
    their rates "d" + q and accelerations "dd" + q, then ``extra`` names (inputs, constants)."""
    names = [getattr(p, "name", p) for p in parameters] + list(coordinates)
    names += ["d" + c for c in coordinates] + ["dd" + c for c in coordinates] + list(extra)
    return symbols(names)


def parse(text: str, namespace: dict, what: str = "expression") -> sp.Expr:
    """Parse ``text`` with exactly the names in ``namespace`` (symbols or sub-expressions) plus
    sympy's functions (sin, cos, sqrt, ...) and pi. An unknown name is a ModelError naming it."""
    try:
        expr = sp.sympify(text, locals=dict(namespace))
    except (sp.SympifyError, SyntaxError, TypeError) as exc:
        raise ModelError(f"{what}: cannot parse {text!r}: {exc}") from None
    allowed = {s for s in namespace.values() if isinstance(s, sp.Symbol)}
    for sub in namespace.values():
        if isinstance(sub, sp.Basic):
            allowed |= sub.free_symbols
    stray = sorted(str(s) for s in expr.free_symbols - allowed)
    if stray:
        raise ModelError(f"{what}: unknown name(s) {', '.join(stray)} in {text!r}; "
                         f"allowed: {', '.join(sorted(namespace))}")
    return expr


@dataclass
class EulerLagrange:
    """The terms of the equations of motion as sympy objects (see the module docstring).

    q, qd: coordinate and velocity symbols; M: n x n Matrix; Gamma[i][j][k]: Christoffel symbols
    of the first kind; C: Christoffel-form Coriolis matrix plus ``gyroscopic``; Mdot: dM/dt =
    sum_k dM/dp_k pd_k; G, Fv, Q: n-vectors (Matrix); b: the linear part's coefficients (n-vector),
    gyroscopic: Gy_ij = db_i/dp_j - db_j/dp_i; T0: the velocity-free part of T (its -dT0/dp is in G).
    """
    q: tuple
    qd: tuple
    T: sp.Expr
    V: sp.Expr
    M: sp.Matrix
    Gamma: list
    C: sp.Matrix
    Mdot: sp.Matrix
    G: sp.Matrix
    Fv: sp.Matrix
    Q: sp.Matrix
    b: sp.Matrix = None
    gyroscopic: sp.Matrix = None
    T0: sp.Expr = 0


def euler_lagrange(T, V, q, qd, D=0, P=0) -> EulerLagrange:
    """Derive M, Gamma, C, dM/dt, G, Fv, Q from T(q, qd), V(q), D(q, qd) and P(q, qd, u).

    T must be a polynomial of degree at most 2 in qd (refused otherwise: its Hessian in qd would
    depend on qd); M is its Hessian, terms linear in qd give gyroscopic forces (in C) and the
    velocity-free part T0 acts as the potential -T0 (in G).
    """
    n = len(q)
    T = sp.sympify(T)
    M = sp.Matrix(n, n, lambda i, j: sp.diff(T, qd[i], qd[j]))
    if any(s in qd for s in M.free_symbols):
        raise ModelError("the kinetic energy is not quadratic in the velocities: its Hessian "
                         "still depends on them")
    at_rest = {v: 0 for v in qd}
    b = sp.Matrix([sp.diff(T, v).subs(at_rest) for v in qd])
    T0 = T.subs(at_rest)
    if any(s in qd for s in b.free_symbols):   # cannot happen when M is free of qd; kept as a guard
        raise ModelError("the kinetic energy's linear part depends on the velocities")
    gyro = sp.Matrix(n, n, lambda i, j: sp.diff(b[i], q[j]) - sp.diff(b[j], q[i]))
    dM = [M.diff(q[k]) for k in range(n)]
    Gamma = [[[sp.Rational(1, 2) * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) for k in range(n)]
              for j in range(n)] for i in range(n)]
    C = sp.Matrix(n, n, lambda i, j: sum(Gamma[i][j][k] * qd[k] for k in range(n)) + gyro[i, j])
    Mdot = sp.Matrix(n, n, lambda i, j: sum(dM[k][i, j] * qd[k] for k in range(n)))
    G = sp.Matrix([sp.diff(V, qi) - sp.diff(T0, qi) for qi in q])
    Fv = sp.Matrix([sp.diff(D, v) for v in qd])
    Q = sp.Matrix([sp.diff(P, v) for v in qd])
    return EulerLagrange(tuple(q), tuple(qd), T, V, M, Gamma, C, Mdot, G, Fv, Q, b, gyro, T0)


def numeric(expr, args):
    """Vectorised numpy function f(*arrays) of ``expr`` over the symbols ``args``; the result is
    always an array of the broadcast shape of the arguments (constants included)."""
    f = sp.lambdify(args, expr, modules="numpy", cse=True)

    def evaluate(*values):
        # broadcast_shapes, not np.broadcast: the latter takes at most 64 arrays (a 37-DOF paper has more)
        shape = np.broadcast_shapes(*(np.shape(v) for v in values)) if values else ()
        return np.broadcast_to(np.asarray(f(*values), dtype=float), shape)
    return evaluate


def numeric_many(exprs, args):
    """One vectorised numpy function f(*arrays) of all ``exprs`` over the symbols ``args``: it
    returns a list of arrays, each of the broadcast shape of the arguments (as ``numeric``'s)."""
    exprs = list(exprs)
    f = sp.lambdify(args, exprs, modules="numpy", cse=True)

    def evaluate(*values):
        shape = np.broadcast_shapes(*(np.shape(v) for v in values)) if values else ()
        return [np.broadcast_to(np.asarray(x, dtype=float), shape) for x in f(*values)]
    return evaluate
