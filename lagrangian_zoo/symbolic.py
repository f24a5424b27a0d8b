"""Euler-Lagrange terms derived symbolically (sympy) from a kinetic and a potential energy.

For generalised coordinates p with velocities pd, a scleronomic kinetic energy T = 1/2 pd^T M(p) pd,
a potential V(p), a Rayleigh dissipation function D(p, pd) and the virtual power of the inputs
P(p, pd, u), the equations of motion are

    M(p) pdd + C(p, pd) pd + G(p) + Fv(p, pd) = Q(p, u)

with M = d2T/dpd2, G = dV/dp, Fv = dD/dpd, Q = dP/dpd and C the Christoffel form
C_ij = sum_k Gamma_ijk pd_k, Gamma_ijk = 1/2 (dM_ij/dp_k + dM_ik/dp_j - dM_jk/dp_i).
(Any other C with the same product C pd is an equally valid factorization; the Christoffel one is
the one with dM/dt - 2C skew-symmetric and Gamma symmetric in j, k.)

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
    of the first kind; C: Christoffel-form Coriolis matrix; Mdot: dM/dt = sum_k dM/dp_k pd_k;
    G, Fv, Q: n-vectors (Matrix).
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


def euler_lagrange(T, V, q, qd, D=0, P=0) -> EulerLagrange:
    """Derive M, Gamma, C, dM/dt, G, Fv, Q from T(q, qd), V(q), D(q, qd) and P(q, qd, u).

    T must be a homogeneous quadratic form in qd (no moving constraints); M is its Hessian in qd.
    """
    n = len(q)
    M = sp.Matrix(n, n, lambda i, j: sp.diff(T, qd[i], qd[j]))
    if any(s in qd for s in M.free_symbols):
        raise ModelError("the kinetic energy is not quadratic in the velocities: its Hessian "
                         "still depends on them")
    dM = [M.diff(q[k]) for k in range(n)]
    Gamma = [[[sp.Rational(1, 2) * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) for k in range(n)]
              for j in range(n)] for i in range(n)]
    C = sp.Matrix(n, n, lambda i, j: sum(Gamma[i][j][k] * qd[k] for k in range(n)))
    Mdot = sp.Matrix(n, n, lambda i, j: sum(dM[k][i, j] * qd[k] for k in range(n)))
    G = sp.Matrix([sp.diff(V, qi) for qi in q])
    Fv = sp.Matrix([sp.diff(D, v) for v in qd])
    Q = sp.Matrix([sp.diff(P, v) for v in qd])
    return EulerLagrange(tuple(q), tuple(qd), T, V, M, Gamma, C, Mdot, G, Fv, Q)


def numeric(expr, args):
    """Vectorised numpy function f(*arrays) of ``expr`` over the symbols ``args``; the result is
    always an array of the broadcast shape of the arguments (constants included)."""
    f = sp.lambdify(args, expr, modules="numpy", cse=True)

    def evaluate(*values):
        shape = np.broadcast(*values).shape if values else ()
        return np.broadcast_to(np.asarray(f(*values), dtype=float), shape)
    return evaluate
