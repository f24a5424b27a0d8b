"""The plant: a Pinocchio model with everything ABA leaves out, as one right-hand side.

    M a + h = B u + tau_friction(v) + sum(element forces) + A^T lambda,   A v = 0 (if constrained)

``Plant.evaluate`` is the right-hand side the integrators call (unchecked, with the powers of the
work integrals); ``Plant.acceleration`` is its checked public form, used by the linearisation and the
controllers. Kinematics needed by force elements are computed once per call.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from . import dynamics
from .constraints import constrained_acceleration, independent_rows
from .coordinates import as_vector
from .errors import StateError, unknown

# Coulomb friction models: "regularised" -mu tanh(v / v_eps) (default, any integrator) or "exact"
# stick-slip (adaptive integrator only; see ``Plant.stick_slip_mode`` and simulate/adaptive_events.py).
COULOMB_MODELS = ("regularised", "exact")
# a holding force may exceed the friction limit by this relative margin before the joint slips:
# round-off of the KKT solve (~1e-15 relative) must not make a joint held at exactly mu chatter
STICK_RTOL = 1e-9


class Plant:
    """model, data and the forces ABA does not know about.

    B: (nv x nu) input map from actuator inputs u to generalised forces.
    friction: apply the URDF's damping/friction (see ``dynamics.joint_friction``) and the friction
    elements (those with ``is_friction``, e.g. ``forces.RelativeJointFriction``).
    elements: force elements (``lagrangian_zoo.forces``); constraints: velocity constraints.
    coulomb: "regularised" (default): Coulomb friction -mu tanh(v / v_eps), smooth, for both
    integrators; "exact": set-valued Coulomb friction with stick-slip, integrated only by the
    adaptive integrator, which tracks a mode per Coulomb velocity (mu > 0): sliding (+1 / -1,
    friction -mu * mode) or stuck (0: the velocity is held at exactly zero by a constraint whose
    holding force must stay within [-mu, mu]). Static and kinetic limits are the same mu (the
    URDF's ``friction``, as in the paper's eqs. 30-33).
    """

    def __init__(self, model, B=None, friction=True, elements=(), constraints=(), v_eps=dynamics.COULOMB_V_EPS,
                 coulomb: str = "regularised", prescribed=None):
        self.model = model
        self.data = model.createData()
        self.B = np.eye(model.nv) if B is None else np.asarray(B, dtype=float)
        self.friction = friction
        self.v_eps = v_eps
        # friction elements (``is_friction``: bearing friction between two joints) follow ``friction``
        # and take the plant's Coulomb width when they state none
        self.elements = [_with_v_eps(e, v_eps).bind(model) for e in elements
                         if friction or not getattr(e, "is_friction", False)]
        self.constraints = [c.bind(model) for c in constraints]
        self.nu = self.B.shape[1]
        # snapshot of the URDF's coefficients: reading model.damping converts from Eigen each time
        self._damping = np.array(model.damping)
        self._coulomb = np.array(model.friction) if np.any(model.friction) else None
        if coulomb not in COULOMB_MODELS:
            raise unknown("Coulomb friction model", coulomb, COULOMB_MODELS)
        self.coulomb = coulomb
        # velocity indices with Coulomb friction: the ones an exact model tracks a mode for
        self.coulomb_index = (np.flatnonzero(self._coulomb > 0) if (friction and self._coulomb is not None)
                              else np.zeros(0, dtype=int))
        self.prescribed = None if prescribed is None else prescribed.bind(model)
        if self.prescribed is not None and (self.constraints or self.exact_coulomb):
            from .errors import ZooError
            raise ZooError("a plant with prescribed coordinates cannot also have velocity constraints or exact "
                           "Coulomb friction")

    def rest_damping(self) -> np.ndarray:
        """The friction's damping matrix at rest (nv x nv) [N m s/rad or N s/m]: the URDF joints'
        diag(b + mu / v_eps) and the friction elements' (``rest_damping``); zero without friction."""
        D = np.zeros((self.nv, self.nv))
        if not self.friction:
            return D
        D -= dynamics.friction_law_jacobian(np.zeros(self.nv), self._damping, self._coulomb, self.v_eps)
        for e in self.elements:
            if getattr(e, "is_friction", False):
                D += e.rest_damping(self.nv)
        return D

    @property
    def exact_coulomb(self) -> bool:
        """True when Coulomb friction is the exact stick-slip law and some joint has mu > 0."""
        return self.coulomb == "exact" and self.coulomb_index.size > 0

    @property
    def nq(self):
        return self.model.nq

    @property
    def nv(self):
        return self.model.nv

    def check_state(self, q, v):
        """Finite vectors of the right sizes, q on the configuration manifold (unit quaternions,
        unit (cos, sin) pairs of continuous joints) to 1e-6: Pinocchio would otherwise renormalise
        it silently, or integrate garbage for a zero pair."""
        q = as_vector(q, self.nq, "configuration q")
        v = as_vector(v, self.nv, "velocity v")
        if not pin.isNormalized(self.model, q, 1e-6):
            raise StateError(f"configuration q = {np.round(q, 6).tolist()} is not on the model's configuration "
                             f"manifold (unit quaternions, unit (cos, sin) pairs for continuous joints); build "
                             f"it with mechanism.to_model(p, pd) or pin.normalize")
        return q, v

    def check_input(self, u):
        try:
            u = np.asarray(u, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise StateError(f"input u must be {self.nu} numbers, got {u!r}") from None
        if u.size != self.nu:
            raise StateError(f"input u has {u.size} entries; this plant has {self.nu} actuated inputs")
        if not np.isfinite(u).all():      # the method: np.all's dispatch costs more, once per control sample
            raise StateError(f"input u has non-finite entries: {u.tolist()}")
        return u

    def friction_force(self, v, mode=None) -> np.ndarray:
        """Joint friction [N m or N] at v: ``dynamics.friction_law`` with the URDF's coefficients.

        Exact Coulomb model: -b v - mu * mode, mode (nv,) the sliding direction of each velocity
        (+1 / -1) or 0 (stuck: its friction is the holding force of the stick constraint, not
        included here); mode None: mode = sign(v) (a joint at exactly v = 0 gets no Coulomb force)."""
        if not self.friction:
            return np.zeros(self.nv)
        if self.coulomb == "exact" and self._coulomb is not None:
            s = np.sign(v) if mode is None else mode
            return -self._damping * v - self._coulomb * s
        return dynamics.friction_law(v, self._damping, self._coulomb, self.v_eps)

    def friction_jacobian(self, v) -> np.ndarray:
        """d(friction_force)/dv (nv x nv, diagonal): -diag(b + mu / v_eps sech^2(v / v_eps)) [N m s/rad or N s/m].
        Exact Coulomb model: -diag(b) (the Coulomb force is piecewise constant in v)."""
        if not self.friction:
            return np.zeros((self.nv, self.nv))
        if self.coulomb == "exact":
            return -np.diag(self._damping)
        return dynamics.friction_law_jacobian(v, self._damping, self._coulomb, self.v_eps)

    def element_force(self, q, v, t=0.0) -> np.ndarray:
        return self._elements(q, v, t)[0] if self.elements else np.zeros(self.nv)

    def acceleration(self, q, v, u, t=0.0) -> np.ndarray:
        """a for input u (nu,), friction and force elements included; constraints enforced.
        Arguments are checked (sizes, finite, q normalised); ``evaluate`` is the unchecked hot path."""
        q, v = self.check_state(q, v)
        return self.evaluate(q, v, self.check_input(u), t)[0]

    def evaluate(self, q, v, u, t=0.0, mode=None):
        """(a, input power, friction power, non-conservative element power) in one pass: the
        integrators' right-hand side, unchecked (see ``acceleration``).

        Friction and element forces are computed once and serve both the dynamics and the powers
        (the work integrals), so the bookkeeping costs no second evaluation.
        mode: exact Coulomb model only, the stick-slip mode (see ``friction_force``).
        """
        if self.prescribed is not None:
            return self._evaluate_prescribed(q, v, u, t)
        return self.evaluate_stick(q, v, u, t, mode)[:4]

    def evaluate_stick(self, q, v, u, t=0.0, mode=None):
        """``evaluate`` plus the holding forces [N m or N] of the stuck velocities (those with
        mode 0 among ``coulomb_index``, in that order; empty when none is stuck).

        A stuck velocity i is held by the constraint v_i = 0 (row e_i added to the KKT system of
        ``constraints``): its acceleration is exactly 0 and its multiplier is the friction force
        that holds it, which does no work (v_i = 0)."""
        tau_in = self.B @ u
        tau_fr = self.friction_force(v, mode)
        tau = tau_in + tau_fr
        p_ext = 0.0
        if self.elements:
            f_el, p_ext = self._elements(q, v, t)
            tau = tau + f_el
        stuck = self.coulomb_index[mode[self.coulomb_index] == 0] if mode is not None else self.coulomb_index[:0]
        hold = np.zeros(0)
        if not self.constraints and stuck.size == 0:
            a = dynamics.forward_dynamics(self.model, self.data, q, v, tau)
        else:
            M = dynamics.mass_matrix(self.model, self.data, q)
            h = dynamics.nonlinear_effects(self.model, self.data, q, v)
            rows = [c.matrix(self.model, self.data, q) for c in self.constraints]
            drift = [c.drift(self.model, self.data, q, v) for c in self.constraints]
            if stuck.size:
                rows.append(np.eye(self.nv)[stuck])
                drift.append(np.zeros(stuck.size))
            a, lam = constrained_acceleration(M, tau - h, np.vstack(rows), np.concatenate(drift))
            hold = lam[lam.size - stuck.size:]
            a[stuck] = 0.0  # the stick rows' solution exactly (the solve leaves round-off, ~1e-17)
        return a, float(tau_in @ v), float(tau_fr @ v), p_ext, hold

    def stick_slip_mode(self, q, v, u, t=0.0, mode=None, candidates=()):
        """The exact Coulomb model's mode after an event: each velocity index in ``candidates``
        (Coulomb velocities at v_i = 0: a sliding joint that just stopped, or a stuck one) sticks
        if the holding force that keeps it at rest is within its limit mu_i, else slides in the
        direction the other forces push it (mode -sign(holding force)).

        Several candidates: all are stuck first; while some holding force exceeds its limit, the
        one exceeding it most (relative to mu) is released and the rest re-solved. For one joint
        this is exact; for several it is the usual release-one-at-a-time heuristic for the
        Coulomb contact problem (the exact answer is a complementarity problem), stated here.
        Returns the new mode (nv,), 0 outside ``coulomb_index``."""
        mode = np.zeros(self.nv) if mode is None else np.array(mode, dtype=float)
        mode[np.asarray(list(candidates), dtype=int)] = 0.0
        mu = self._coulomb if self._coulomb is not None else np.zeros(self.nv)
        while True:
            stuck = self.coulomb_index[mode[self.coulomb_index] == 0]
            if stuck.size == 0:
                return mode
            hold = self.evaluate_stick(q, v, u, t, mode)[4]
            excess = np.abs(hold) / mu[stuck] - 1.0
            k = int(np.argmax(excess))
            if excess[k] <= STICK_RTOL:
                return mode
            mode[stuck[k]] = -np.sign(hold[k])

    def _evaluate_prescribed(self, q, v, u, t):
        """``evaluate`` with prescribed coordinates b: their (q, v, a) are the given functions of t
        (the integrated state's b part is replaced by them, so round-off cannot drift), and the
        others l obey M_ll a_l = tau_l - h_l - M_lb a_b. The drive's force f_b = (M a + h - tau)_b
        does work f_b . v_b, counted as external work (work_external: the drive is an agent outside
        the model, like a push) so that the energy balance holds."""
        pm = self.prescribed
        qb, vb, ab = pm.motion(t)
        q, v = q.copy(), v.copy()
        q[pm.idx_q], v[pm.idx_v] = qb, vb
        tau_in = self.B @ u
        tau_fr = self.friction_force(v)
        tau = tau_in + tau_fr
        p_ext = 0.0
        if self.elements:
            f_el, p_ext = self._elements(q, v, t)
            tau = tau + f_el
        M = dynamics.mass_matrix(self.model, self.data, q)
        h = dynamics.nonlinear_effects(self.model, self.data, q, v)
        b, free = pm.idx_v, pm.free
        a = np.empty(self.nv)
        a[b] = ab
        a[free] = np.linalg.solve(M[np.ix_(free, free)], tau[free] - h[free] - M[np.ix_(free, b)] @ ab)
        f_b = M[b] @ a + h[b] - tau[b]
        return a, float(tau_in @ v), float(tau_fr @ v), p_ext + float(f_b @ v[b])

    def drive_force(self, q, v, u, t=0.0) -> np.ndarray:
        """The generalised force (len idx_v) the drive of the prescribed coordinates exerts [N, N m]."""
        pm = self.prescribed
        a = self.evaluate(q, v, u, t)[0]
        qb, vb, _ = pm.motion(t)
        q, v = np.array(q, dtype=float), np.array(v, dtype=float)
        q[pm.idx_q], v[pm.idx_v] = qb, vb
        tau = self.B @ u + self.friction_force(v) + (self._elements(q, v, t)[0] if self.elements else 0.0)
        M = dynamics.mass_matrix(self.model, self.data, q)
        h = dynamics.nonlinear_effects(self.model, self.data, q, v)
        return M[pm.idx_v] @ a + h[pm.idx_v] - tau[pm.idx_v]

    def breakpoints(self, t0, t1) -> list:
        """Times in (t0, t1) where a force element switches (e.g. a timed push): the integrators
        end a step there, as they do at input switches."""
        return sorted({b for e in self.elements if hasattr(e, "breakpoints") for b in e.breakpoints(t0, t1)})

    @property
    def switching_elements(self) -> list:
        """The force elements whose law is not smooth in the state (``switching`` in forces/)."""
        return [e for e in self.elements if hasattr(e, "switching")]

    def switching(self, q, v) -> np.ndarray:
        """The switching functions of all non-smooth force elements, stacked (forces/); their sign
        changes are where the right-hand side changes branch."""
        els = self.switching_elements
        if not els:
            return np.zeros(0)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        return np.concatenate([np.asarray(e.switching(self.model, self.data, q, v), dtype=float) for e in els])

    def _elements(self, q, v, t):
        """(total element force, power of its non-conservative part)."""
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        total = np.zeros(self.nv)
        power = 0.0
        for e in self.elements:
            if not getattr(e, "stores_energy", False):
                f = e.generalized_force(self.model, self.data, q, v, t)
                total += f
                power += float(f @ v)
                continue
            # the conservative part is in the energy; only dissipative work is power
            split = getattr(e, "generalized_forces", None)
            if split is not None:
                f, f_cons = split(self.model, self.data, q, v, t)
            else:
                f = e.generalized_force(self.model, self.data, q, v, t)
                f_cons = _conservative_part(e, self.model, self.data, q, t)
            total += f
            power += float((f - f_cons) @ v)
        return total, power

    def constraint_matrix(self, q) -> np.ndarray:
        """A(q) (m x nv) of all velocity constraints, stacked; (0 x nv) without constraints."""
        if not self.constraints:
            return np.zeros((0, self.nv))
        return np.vstack([c.matrix(self.model, self.data, q) for c in self.constraints])

    def project_velocity(self, q, v) -> np.ndarray:
        """The velocity satisfying A(q) v = 0 nearest to v in the kinetic-energy metric:
        v - M^-1 A^T (A M^-1 A^T)^-1 A v (what a perfectly plastic constraint impulse leaves)."""
        A = self.constraint_matrix(q)
        if A.shape[0] == 0:
            return np.array(v, dtype=float)
        A = independent_rows(A, np.zeros(A.shape[0]))[0]  # redundant rows (one axle, two wheels)
        M = dynamics.mass_matrix(self.model, self.data, q)
        MinvAT = np.linalg.solve(M, A.T)
        return v - MinvAT @ np.linalg.solve(A @ MinvAT, A @ v)

    def powers(self, q, v, u, t=0.0):
        """(input power u.B^T v, friction power, element power excluding stored energy) [W]."""
        return self.evaluate(q, v, u, t)[1:]

    def energy(self, q, v) -> float:
        """Kinetic + gravity potential + energy stored in force elements [J]."""
        e = dynamics.kinetic_energy(self.model, self.data, q, v) + dynamics.potential_energy(self.model, self.data, q)
        if self.elements:
            pin.forwardKinematics(self.model, self.data, q)
            pin.updateFramePlacements(self.model, self.data)
            e += sum(el.potential_energy(self.model, self.data, q) for el in self.elements)
        return e


def _conservative_part(element, model, data, q, t):
    """The force at zero velocity of an element with ``stores_energy``: -dV/dq of its potential."""
    return element.generalized_force(model, data, q, np.zeros(model.nv), t)


class PrescribedMotion:
    """Joints whose motion is a given function of time (a rheonomic drive), e.g. a vehicle body's
    6 DOF on its free-flyer root joint, or a cart pushed along a rail.

    joints: joint names (any kind: free-flyer, revolute, ...); motion(t [s]) -> (q_b, v_b, a_b), the
    joints' configuration entries (their nq, in model order), velocities and accelerations (their nv;
    for a free-flyer the time derivative of its body-frame twist). The initial state's b part should
    equal motion(0); the dynamics use motion(t) whatever the integrated b part is.
    """

    def __init__(self, joints, motion):
        self.joints = tuple([joints] if isinstance(joints, str) else joints)
        self.motion_fn = motion

    def bind(self, model):
        from .errors import unknown
        iq, iv = [], []
        for name in self.joints:
            if not model.existJointName(name):
                raise unknown("joint", name, list(model.names[1:]))
            j = model.joints[model.getJointId(name)]
            iq += range(j.idx_q, j.idx_q + j.nq)
            iv += range(j.idx_v, j.idx_v + j.nv)
        self.idx_q, self.idx_v = np.array(iq), np.array(iv)
        self.free = np.setdiff1d(np.arange(model.nv), self.idx_v)
        self._nq, self._nv = len(iq), len(iv)
        return self

    def motion(self, t):
        qb, vb, ab = (np.asarray(x, dtype=float).reshape(-1) for x in self.motion_fn(t))
        if qb.size != self._nq or vb.size != self._nv or ab.size != self._nv:
            raise StateError(f"prescribed motion of {', '.join(self.joints)} must give {self._nq} positions and "
                             f"{self._nv} velocities and accelerations; got {qb.size}, {vb.size}, {ab.size}")
        return qb, vb, ab

    def apply(self, q, v, t=0.0):
        """(q, v) with the prescribed joints' entries set to their values at t."""
        qb, vb, _ = self.motion(t)
        q, v = np.array(q, dtype=float), np.array(v, dtype=float)
        q[self.idx_q], v[self.idx_v] = qb, vb
        return q, v


def _with_v_eps(element, v_eps):
    """A friction element with the plant's Coulomb width when it states none (a copy)."""
    if getattr(element, "is_friction", False) and getattr(element, "v_eps", 0.0) is None:
        import dataclasses
        return dataclasses.replace(element, v_eps=v_eps)
    return element
