"""Source 3: Pinocchio's terms on a model, mapped to the paper's coordinates.

With v = J(p) p' (J = dv/dp', from the mechanism's coordinate map): M_p = J^T M J, forces
f_p = J^T f, and the Coriolis/centrifugal terms pick up J^T M (dJ/dt) p' where the map is not affine
(dJ/dt = sum_k dJ/dp_k p'_k; ``jacobian_derivatives``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .. import dynamics
from ..coordinates import JointCoordinateMap
from ..errors import ModelError
from .sampling import States


def jacobian_derivatives(cmap, model, p) -> np.ndarray:
    """dJ/dp as (nv, n, n), [:, :, k] = dJ/dp_k."""
    if hasattr(cmap, "jacobian_derivatives"):
        return np.asarray(cmap.jacobian_derivatives(model, p), dtype=float)
    if isinstance(cmap, JointCoordinateMap):   # affine in the joint coordinates: J is constant
        return np.zeros((model.nv, cmap.size, cmap.size))
    raise ModelError(f"coordinate map {type(cmap).__name__} is not affine and has no "
                     "jacobian_derivatives(model, p); the cross-check needs dJ/dp to map C and dM/dq")


def body_potentials(model, data, q) -> np.ndarray:
    """-m_i g . c_i of each body [J] (Pinocchio gives only the total, computePotentialEnergy)."""
    pin.forwardKinematics(model, data, q)
    g = model.gravity.linear
    return np.array([-model.inertias[i].mass * float(g @ data.oMi[i].act(model.inertias[i].lever))
                     for i in range(1, model.njoints)])


@dataclass
class PinocchioTerms:
    """Pinocchio's terms in the paper's coordinates over N states.

    M (N,n,n); Cqd = C(p,p')p' (N,n); Chr, the Christoffel C from dM/dp (N,n,n); G, Fv (= minus the
    library's friction force), Q = J^T B u (N,n); KE, PE per body (N, bodies) [J], bodies: the body
    (joint) names; quantities: reference-function name -> (N,) values of the "quantity" terms."""
    M: np.ndarray
    Chr: np.ndarray
    Cqd: np.ndarray
    G: np.ndarray
    Fv: np.ndarray
    Q: np.ndarray
    KE: np.ndarray
    PE: np.ndarray
    bodies: list
    quantities: dict

    def energy(self, which: str, bodies=()) -> np.ndarray:
        """kinetic, potential or lagrangian (T - V) energy of ``bodies`` (() = all), per state [J]."""
        idx = [self.bodies.index(b) for b in bodies] if bodies else list(range(len(self.bodies)))
        ke, pe = self.KE[:, idx].sum(axis=1), self.PE[:, idx].sum(axis=1)
        return {"kinetic": ke, "potential": pe, "lagrangian": ke - pe}[which]


def urdf_terms(mech, X: States, references: dict | None = None, christoffel: bool = True) -> PinocchioTerms:
    """Pinocchio's terms in the paper's coordinates at the states X; ``references`` (name ->
    fn(mech, values) -> float) are evaluated at every state into ``quantities``.

    dM/dq is exact: with gravity switched off and v = 0, RNEA gives tau = M(q) a, so the derivative
    of RNEA at a = e_j (computeRNEADerivatives' dtau/dq) is dM[:, j]/dq. ``christoffel=False``
    skips it (``Chr`` is then NaN): nv RNEA derivatives and an n^3 product per state, which only
    printed C terms need.
    """
    if not isinstance(X, States):          # (P, PD, U) arrays, as before the typed States
        P, PD, U = (np.asarray(a, dtype=float) for a in X)
        X = States(tuple(mech.coordinates.names), tuple(f"u{i}" for i in range(U.shape[1])), P, PD,
                   np.zeros_like(P), U, [f"state #{k}" for k in range(P.shape[0])])
    model = mech.model
    data = model.createData()
    model0 = pin.Model(model)
    model0.gravity.setZero()
    data0 = model0.createData()
    cmap, B = mech.coordinates, mech.input_matrix()
    P, PD, U = X.p, X.pd, X.u
    N, n = P.shape[0], P.shape[1]
    M, Chr = np.empty((N, n, n)), np.empty((N, n, n))
    Cqd, G, Fv, Q = (np.empty((N, n)) for _ in range(4))
    KE, PE = np.empty((N, model.njoints - 1)), np.empty((N, model.njoints - 1))
    # an affine map's J is the same at every state (and dJ/dp = 0): built once, not once per state
    affine = (isinstance(cmap, JointCoordinateMap) and not hasattr(cmap, "jacobian_derivatives")
              and type(cmap).jacobian is JointCoordinateMap.jacobian)
    if affine:
        J_const, dJ_const = cmap.jacobian(model, P[0]), jacobian_derivatives(cmap, model, P[0])
    for k in range(N):
        q, v = cmap.to_model(model, P[k], PD[k])
        J = J_const if affine else cmap.jacobian(model, P[k])
        dJ = dJ_const if affine else jacobian_derivatives(cmap, model, P[k])
        Mq = dynamics.mass_matrix(model, data, q)
        h = dynamics.nonlinear_effects(model, data, q, v)
        g = dynamics.gravity(model, data, q)
        Chr[k] = _christoffel(model0, data0, q, J, dJ, Mq, PD[k]) if christoffel else np.nan
        Jdot = dJ @ PD[k]
        M[k] = J.T @ Mq @ J
        Cqd[k] = J.T @ (h - g + Mq @ Jdot @ PD[k])
        G[k] = J.T @ g
        Fv[k] = J.T @ -dynamics.joint_friction(model, v)
        Q[k] = J.T @ (B @ U[k])
        KE[k] = list(dynamics.body_kinetic_energies(model, data, q, v).values())
        PE[k] = body_potentials(model, data, q)
    # state by state (every reference at one state, then the next): a mechanism's references that
    # share one computation at a state can then memoise just the last state's
    refs = dict(references or {})
    quantities = {name: np.empty(N) for name in refs}
    for k in range(N):
        values = X.values(k)
        for name, fn in refs.items():
            quantities[name][k] = _reference_value(fn, name, mech, values)
    return PinocchioTerms(M, Chr, Cqd, G, Fv, Q, KE, PE, list(model.names[1:]), quantities)


def _christoffel(model0, data0, q, J, dJ, Mq, pd) -> np.ndarray:
    """Christoffel C(p, p') (n, n) in the paper's coordinates from the exact dM/dq (model0: the
    model without gravity)."""
    nv, n = model0.nv, J.shape[1]
    zero, eye = np.zeros(nv), np.eye(nv)
    dMq = np.empty((nv, nv, nv))        # [a, j, i] = dM_aj / dq_i
    for j in range(nv):
        dMq[:, j, :] = pin.computeRNEADerivatives(model0, data0, q, zero, eye[j])[0]
    dMp = np.empty((n, n, n))           # [i, j, k] = dM_p,ij / dp_k
    for c in range(n):
        dMp[:, :, c] = J.T @ (dMq @ J[:, c]) @ J + dJ[:, :, c].T @ Mq @ J + J.T @ Mq @ dJ[:, :, c]
    gamma = 0.5 * (dMp + np.einsum("ikj->ijk", dMp) - np.einsum("jki->ijk", dMp))
    return gamma @ pd


def _reference_value(fn, name, mech, values) -> float:
    value = fn(mech, values)
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ModelError(f"reference {name!r} returned {value!r}; it must return one number") from None
    if not np.isfinite(out):
        raise ModelError(f"reference {name!r} returned {out} at {values}; it must be finite")
    return out
