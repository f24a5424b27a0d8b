"""Velocity constraints A(q) v = 0 (holonomic after differentiation, or nonholonomic such as
rolling without slipping), enforced by Lagrange multipliers.

Pinocchio's constrained dynamics (``RigidConstraintModel``) bind fixed frames on bodies; a rolling
contact point moves over the wheel, so this module solves the KKT system itself:
    [M  A^T] [a      ]   [tau - h ]
    [A  0  ] [-lambda] = [-Adot v ]
i.e. M a = tau - h + A^T lambda, A a + Adot v = 0. A constraint supplies ``matrix(model, data, q)``
(m x nv) and ``drift(model, data, q, v)`` (Adot v). The constraint holds at acceleration level only
(no Baumgarte stabilisation): along a simulation A v keeps its initial value up to the integrator's
error, so the initial velocity must satisfy A v = 0 (``simulate`` checks it).

``RollingWheel`` is the rolling-without-slipping contact of a wheel on flat ground (A from
Pinocchio's frame Jacobian at the moving contact point, analytic drift); stacked constraints may be
redundant (``independent_rows``). The null-space route (v = S(q) nu, reduced dynamics) is
``lagrangian_zoo.nullspace``.
"""
from __future__ import annotations

import numpy as np


RANK_RTOL = 1e-10  # singular values of A below this (relative to the largest) count as zero


def independent_rows(A, drift):
    """(A', drift', U) with A' = U^T A of full row rank spanning A's row space, drift' = U^T drift.

    Stacked constraints may be redundant: two wheels on one axle both forbid the axle's lateral
    slip, so A has equal rows and the KKT matrix is singular. The motion is still unique; the
    multipliers are not, and the minimum-norm ones (lam = U lam') are returned. A of full row rank
    is returned unchanged (U = None), so such systems are solved exactly as before.
    """
    if A.shape[0] == 0:
        return A, drift, None
    U, s, _ = np.linalg.svd(A, full_matrices=False)
    rank = int(np.sum(s > RANK_RTOL * s[0])) if s[0] > 0 else 0
    if rank == A.shape[0]:
        return A, drift, None
    U = U[:, :rank]
    return U.T @ A, U.T @ drift, U


def constrained_acceleration(M, rhs, A, drift):
    """Solve the KKT system; returns (a, lam): M a = rhs + A^T lam, A^T lam the generalised
    constraint force. Redundant rows of A are allowed (``independent_rows``)."""
    A, drift, U = independent_rows(A, drift)
    if U is not None:
        a, lam = constrained_acceleration(M, rhs, A, drift)
        return a, U @ lam
    try:
        return _range_space(M, rhs, A, drift)
    except np.linalg.LinAlgError:
        pass  # M singular (a massless body the constraints hold): the KKT matrix may still be regular
    m = A.shape[0]
    n = M.shape[0]
    K = np.zeros((n + m, n + m))
    K[:n, :n] = M
    K[:n, n:] = A.T
    K[n:, :n] = A
    import scipy.linalg  # here, not at the top: `lagrangian-zoo list` imports this module (0.5 s saved)
    sol = scipy.linalg.solve(K, np.concatenate([rhs, -drift]), assume_a="sym")
    return sol[:n], -sol[n:]  # the unknown is -lambda (keeps K symmetric)


def _range_space(M, rhs, A, drift):
    """The KKT solution by the range-space method: Cholesky factors of M and of the Schur complement
    S = A M^-1 A^T (both symmetric positive definite when M is and A has full row rank), then
    lam = S^-1 (-drift - A M^-1 rhs), a = M^-1 (rhs + A^T lam). Each factor is conditioned like its
    own matrix, not like the indefinite [[M, A^T], [A, 0]], whose condition is about
    cond(M) * cond(S): a payload far out on its slider (M's largest eigenvalue 1e13 next to 1e-4)
    made scipy's symmetric-indefinite solve of the whole matrix report rcond 4e-17 at a regular state.
    Pinocchio's ``forwardDynamics(model, data, q, v, tau, J, gamma)`` is the same method; it is not
    called here because it recomputes M and h (``computeAllTerms``), which the plant already has.
    Raises LinAlgError when M or S is not positive definite."""
    import scipy.linalg  # here, not at the top: `lagrangian-zoo list` imports this module
    cM = scipy.linalg.cho_factor(M, check_finite=False)
    Minv_rhs = scipy.linalg.cho_solve(cM, rhs, check_finite=False)
    Minv_AT = scipy.linalg.cho_solve(cM, A.T, check_finite=False)
    S = A @ Minv_AT
    cS = scipy.linalg.cho_factor(S, check_finite=False)
    lam = scipy.linalg.cho_solve(cS, -drift - A @ Minv_rhs, check_finite=False)
    return Minv_rhs + Minv_AT @ lam, lam


class LinearVelocityConstraint:
    """A constant constraint matrix A (m x nv): A v = 0. Used for tests and simple couplings."""

    def __init__(self, A):
        self.A = np.atleast_2d(np.asarray(A, dtype=float))

    def bind(self, model):
        if self.A.shape[1] != model.nv:
            from .errors import ModelError
            raise ModelError(f"constraint matrix has {self.A.shape[1]} columns; model nv = {model.nv}")
        return self

    def matrix(self, model, data, q):
        return self.A

    def drift(self, model, data, q, v):
        return np.zeros(self.A.shape[0])


class FunctionConstraint:
    """A(q) from a function; Adot v by a directional finite difference along q_dot = v.

    The finite difference (step h, central) is used because A(q) comes from the mechanism's own
    formula; mechanisms with analytic Adot v should pass ``drift_fn``.
    """

    def __init__(self, matrix_fn, drift_fn=None, h: float = 1e-6):
        self.matrix_fn, self.drift_fn, self.h = matrix_fn, drift_fn, h

    def bind(self, model):
        return self

    def matrix(self, model, data, q):
        return np.atleast_2d(self.matrix_fn(model, q))

    def drift(self, model, data, q, v):
        if self.drift_fn is not None:
            return np.asarray(self.drift_fn(model, q, v))
        import pinocchio as pin
        qp = pin.integrate(model, q, v * self.h)
        qm = pin.integrate(model, q, -v * self.h)
        dA = (np.atleast_2d(self.matrix_fn(model, qp)) - np.atleast_2d(self.matrix_fn(model, qm))) / (2 * self.h)
        return dA @ v


# ---------------------------------------------------------------------------------------------
# Rolling without slipping of a wheel on flat ground
# ---------------------------------------------------------------------------------------------

def _tangent_basis(n):
    """Two orthonormal vectors spanning the plane normal to the unit vector n (right-handed with n)."""
    e = np.eye(3)[int(np.argmin(np.abs(n)))]
    t1 = e - (e @ n) * n
    t1 /= np.linalg.norm(t1)
    return np.vstack([t1, _cross(n, t1)])


def _cross(a, b):
    """a x b of two 3-vectors (np.cross is ~20 times slower on single vectors: the integrators'
    inner loop calls this several times per evaluation)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


class RollingWheel:
    """A rigid disc of radius ``radius`` rolling without slipping on a flat ground of unit normal
    ``normal`` (world frame, default +z): the material point of the wheel at the contact has zero
    velocity along the ground (2 rows; with ``normal_row`` also along the normal, 3 rows).

    One line per wheel: ``RollingWheel("wheel_left_joint", 0.04)``. The wheel's centre is the
    origin of ``joint``'s frame and its axle is the joint's rotation axis (read from the joint's
    motion subspace; give ``axis`` (joint frame) for a joint that does not turn about the axle).
    The contact point is the point of the rim nearest the ground: p_c = o - radius u, with u the
    unit vector in the wheel's plane closest to the ground normal, u = (n - (n.a) a)/|n - (n.a) a|
    (a the axle in the world). It moves over the wheel as it turns; the constraint is on the
    material point there (a Pinocchio frame Jacobian at the contact placement).

    Rows are expressed on a fixed tangent basis (t1, t2) of the ground (for n = +z: world x, y), so
    A(q) v = (t1.v_c, t2.v_c) and the drift is Adot v = T (p_o'' + w' x r + w x r')|_{a=0}, with
    r = p_c - o and r' = -radius u' (the contact point sliding over the rim).

    The ground's height is not constrained by the tangential rows: a mechanism whose base keeps
    the wheel on the ground (a planar root at the axle height) needs no normal row (its normal row
    would vanish identically and make the KKT system singular). Use ``normal_row=True`` for a
    floating base (it then also keeps the contact on the ground, at velocity level).
    """

    def __init__(self, joint: str, radius: float, normal=(0.0, 0.0, 1.0), axis=None, normal_row: bool = False):
        from .errors import ParameterError
        try:
            radius = float(radius)
        except (TypeError, ValueError):
            raise ParameterError(f"wheel radius {radius!r} is not a number (unit m)") from None
        if not (np.isfinite(radius) and radius > 0):
            raise ParameterError(f"wheel radius {radius!r} m is not physical; allowed: > 0")
        n = np.asarray(normal, dtype=float).reshape(-1)
        if n.size != 3 or not np.all(np.isfinite(n)) or np.linalg.norm(n) < 1e-12:
            raise ParameterError(f"ground normal {normal!r} must be a nonzero 3-vector")
        self.joint, self.radius, self.normal_row = joint, radius, bool(normal_row)
        self.n = n / np.linalg.norm(n)
        self.axis_local = None if axis is None else np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        rows = _tangent_basis(self.n)
        self.T = np.vstack([rows, self.n]) if self.normal_row else rows
        self.joint_id = None

    @property
    def rows(self) -> int:
        return self.T.shape[0]

    def bind(self, model):
        """A copy bound to ``model``: the joint resolved, the axle read from its motion subspace."""
        import copy

        import pinocchio as pin

        from .errors import ModelError, unknown
        if not model.existJointName(self.joint):
            raise unknown("joint (wheel of a RollingWheel)", self.joint, list(model.names[1:]))
        bound = copy.copy(self)
        bound.joint_id = model.getJointId(self.joint)
        if bound.axis_local is None:
            joint = model.joints[bound.joint_id]
            if joint.nv != 1:
                raise ModelError(f"wheel joint {self.joint!r} has {joint.nv} velocities; give the axle as "
                                 f"RollingWheel(..., axis=(x, y, z)) in its frame")
            data = model.createData()
            q = pin.neutral(model)
            pin.computeJointJacobians(model, data, q)
            J = pin.getJointJacobian(model, data, bound.joint_id, pin.LOCAL)[:, joint.idx_v]
            if np.linalg.norm(J[3:]) < 1e-12:
                raise ModelError(f"wheel joint {self.joint!r} does not rotate (prismatic?); "
                                 f"a wheel turns about its axle")
            bound.axis_local = J[3:] / np.linalg.norm(J[3:])
        return bound

    # -- geometry -------------------------------------------------------------------------------
    def _geometry(self, data):
        """(R, a, u, |w|, r) from data.oMi (kinematics already computed): the wheel joint's rotation,
        the axle in the world, the in-plane unit vector towards the ground normal, the norm of its
        unnormalised form, and r = p_c - o."""
        M = data.oMi[self.joint_id]
        a = M.rotation @ self.axis_local
        w = self.n - (self.n @ a) * a
        nw = np.linalg.norm(w)
        if nw < 1e-9:
            from .errors import StateError
            raise StateError(f"wheel {self.joint!r} lies flat (axle along the ground normal): its contact point "
                             f"is undefined")
        u = w / nw
        return M.rotation, a, u, nw, -self.radius * u

    def contact_point(self, model, data, q) -> np.ndarray:
        """World position of the contact point [m]."""
        import pinocchio as pin
        pin.forwardKinematics(model, data, q)
        r = self._geometry(data)[4]
        return data.oMi[self.joint_id].translation + r

    def contact_jacobian(self, model, data, q) -> np.ndarray:
        """(6 x nv) Pinocchio frame Jacobian (LOCAL_WORLD_ALIGNED) of the wheel's material point at the
        contact: rows 0-2 its world velocity, rows 3-5 the wheel's angular velocity."""
        import pinocchio as pin
        pin.computeJointJacobians(model, data, q)     # also places the joints (data.oMi)
        R, _, _, _, r = self._geometry(data)
        placement = pin.SE3(np.eye(3), R.T @ r)        # the contact point, in the wheel joint's frame
        return pin.getFrameJacobian(model, data, self.joint_id, placement, pin.LOCAL_WORLD_ALIGNED)

    def contact_velocity(self, model, data, q, v) -> np.ndarray:
        """World velocity of the wheel's material point at the contact [m/s] (zero when rolling)."""
        return self.contact_jacobian(model, data, q)[:3] @ v

    def matrix(self, model, data, q):
        return self.T @ self.contact_jacobian(model, data, q)[:3]

    def drift(self, model, data, q, v):
        import pinocchio as pin
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        R, a, u, nw, r = self._geometry(data)
        vel, acc = data.v[self.joint_id], data.a[self.joint_id]    # spatial, joint frame; acc at a = 0
        w = R @ vel.angular
        wdot = R @ acc.angular
        pddot = R @ (acc.linear + _cross(vel.angular, vel.linear))  # classical acceleration of o
        # the contact point slides over the rim: u' from a' = w x a
        adot = _cross(w, a)
        wv_dot = -(self.n @ adot) * a - (self.n @ a) * adot
        udot = (wv_dot - u * (u @ wv_dot)) / nw
        rdot = -self.radius * udot
        return self.T @ (pddot + _cross(wdot, r) + _cross(w, rdot))
