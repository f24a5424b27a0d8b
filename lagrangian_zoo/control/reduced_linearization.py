"""Linearisation and state feedback in a mechanism's paper coordinates and reduced velocities.

The existing ``linearize`` works in Pinocchio's (pin.difference(q_eq, q), v). Here the state is
x = (z, nu):
  z  = C (p - p_eq): paper coordinates p (``SPEC.coordinates``), or named linear combinations of
       them (e.g. the distance rolled s = r (theta_r + theta_l)/2 of a wheeled robot), angle
       coordinates (unit "rad") wrapped to (-pi, pi] before C is applied;
  nu = the reduced velocities of a constrained mechanism (``SPEC.reduced_velocities``: v = S(q) nu,
       ``lagrangian_zoo.nullspace``), or v itself for an unconstrained one.
The flow is p' = J(p)^+ S(q) nu (J the coordinate map's velocity Jacobian), nu' from the
null-space dynamics S^T M S nu' + S^T (M S' nu + h) = S^T tau; its Jacobians at (p_eq, 0, u_eq)
are central differences (step FD_STEP, error ~1e-10 relative; the KKT route has no analytic
derivatives either). Keeping only some coordinates is allowed when the dropped ones do not feed
back (cyclic coordinates: position on the floor, wheel angles), which is checked.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, ZooError, unknown
from ..nullspace import PartitionBasis, reduced_acceleration, reduced_terms
from .linearize import FD_STEP, Linearization, equilibrium_configuration, holding_input
from .saturation import check_limits, saturate

FEEDBACK_TOL = 1e-7  # |dF/dp| along a dropped coordinate allowed, relative to the largest entry


@dataclass(frozen=True)
class ReducedLinearization(Linearization):
    """x' = A x + B (u - u_eq), x = (C (p - p_eq), nu); names of the states and inputs."""
    state_names: tuple = ()
    input_names: tuple = ()
    C: np.ndarray | None = None
    p_eq: np.ndarray | None = None
    coordinate_names: tuple = ()

    def uncontrollable_directions(self, rtol: float = 1e-9) -> list[dict]:
        """The linear functionals w.x that no input can change (w^T [B, AB, ...] = 0), in reduced
        row-echelon form over the state order (each led by its first state with weight 1), as
        {state name: weight} (|weight| > 1e-9): e.g. {"y": 1} for a lateral position the
        linearisation cannot reach, {"x": 1, "theta_r": -r/2, "theta_l": -r/2} for an invariant."""
        n = self.nx
        scale = max(np.linalg.norm(self.A, 2), 1e-300)
        blocks, block = [], self.B / max(np.linalg.norm(self.B, 2), 1e-300)
        for _ in range(n):
            blocks.append(block)
            block = (self.A / scale) @ block
        U, s, _ = np.linalg.svd(np.hstack(blocks))
        rank = int(np.sum(s > rtol * s[0]))
        W = _rref(U[:, rank:].T)
        return [{self.state_names[i]: float(w[i]) for i in range(n) if abs(w[i]) > 1e-9} for w in W]


def _rref(W, tol: float = 1e-9):
    """Reduced row-echelon form of the rows of W (Gauss-Jordan, partial pivoting)."""
    W = np.array(W, dtype=float)
    rows, cols = W.shape
    r = 0
    for c in range(cols):
        if r == rows:
            break
        k = r + int(np.argmax(np.abs(W[r:, c])))
        if abs(W[k, c]) < tol:
            continue
        W[[r, k]] = W[[k, r]]
        W[r] /= W[r, c]
        for i in range(rows):
            if i != r:
                W[i] -= W[i, c] * W[r]
        r += 1
    W[np.abs(W) < tol] = 0.0
    return W[:r]


def coordinate_selection(cmap, coordinates=None):
    """(names, C): C (n_z x n_p). coordinates: None (all paper coordinates), a list of their names,
    or {new name: {paper name: coefficient}} for combinations."""
    names = list(cmap.names)
    if coordinates is None:
        return tuple(names), np.eye(len(names))
    if isinstance(coordinates, dict):
        items = list(coordinates.items())
    else:
        items = [(c, {c: 1.0}) for c in coordinates]
    C = np.zeros((len(items), len(names)))
    for i, (_, combo) in enumerate(items):
        for pname, coef in combo.items():
            if pname not in names:
                raise unknown("paper coordinate", pname, names)
            C[i, names.index(pname)] = float(coef)
    return tuple(n for n, _ in items), C


def mechanism_basis(mech) -> PartitionBasis:
    """nu of the mechanism: its reduced velocities, or v (S = I) without constraints."""
    if mech.spec.reduced_velocities:
        return mech.reduced_basis()
    nv = mech.model.nv
    return PartitionBasis(np.arange(nv), names=[f"d{n}" for n in mech.coordinates.names]
                          if len(mech.coordinates.names) == nv else None)


def angle_mask(cmap) -> np.ndarray:
    units = getattr(cmap, "units", ("rad",) * len(cmap.names))
    return np.array([u == "rad" for u in units])


def wrap(dp, mask):
    dp = np.array(dp, dtype=float)
    dp[mask] = (dp[mask] + np.pi) % (2 * np.pi) - np.pi
    return dp


class ReducedModel:
    """The flow (p', nu') of a mechanism in paper coordinates and reduced velocities."""

    def __init__(self, mech, friction: bool = True):
        self.mech = mech
        self.plant = mech.plant(friction=friction)
        self.basis = mechanism_basis(mech)
        self.cmap = mech.coordinates
        self.mask = angle_mask(self.cmap)

    def flow(self, p, nu, u):
        q, _ = self.mech.to_model(p)
        nu = np.asarray(nu, dtype=float)
        if self.plant.constraints:
            nu_dot, _ = reduced_acceleration(self.plant, self.basis, q, nu, u)
            v = self.basis.matrix(self.plant, q) @ nu
        else:
            v = self.basis.matrix(self.plant, q) @ nu
            nu_dot = self.basis.reduce(self.plant.acceleration(q, v, u))
        J = self.cmap.jacobian(self.mech.model, p)
        p_dot = np.linalg.lstsq(J, v, rcond=None)[0]
        return p_dot, nu_dot

    def state(self, q, v, p_ref, C):
        """x = (C wrap(p - p_ref), nu) of a Pinocchio state."""
        p, _ = self.cmap.from_model(self.mech.model, q)
        return np.concatenate([C @ wrap(p - p_ref, self.mask), self.basis.reduce(v)])


def linearize_reduced(mech, at: str | None = None, p_eq=None, coordinates=None, friction: bool = True,
                      u_eq=None) -> ReducedLinearization:
    """(A, B) in x = (C (p - p_eq), nu) about the rest state at equilibrium ``at`` (or paper
    coordinates p_eq). ModelError if a dropped coordinate feeds back into the kept state."""
    rm = ReducedModel(mech, friction)
    if p_eq is None:
        if at is None:
            raise ZooError(f"{mech.name}: name an equilibrium (allowed: {sorted(mech.spec.equilibria)}) or give p_eq")
        equilibrium_configuration(mech, at)   # validates the name
        p_eq = np.asarray(mech.spec.equilibria[at], dtype=float)
    p_eq = np.asarray(p_eq, dtype=float)
    q_eq, _ = mech.to_model(p_eq)
    u_eq = holding_input(rm.plant, q_eq) if u_eq is None else rm.plant.check_input(u_eq)
    names, C = coordinate_selection(rm.cmap, coordinates)
    n_p, k, nu_n = len(rm.cmap.names), rm.basis.size, rm.plant.nu

    def F(p, nu, u):
        return np.concatenate(rm.flow(p, nu, u))
    nu0 = np.zeros(k)
    h = FD_STEP
    Fp = np.column_stack([(F(p_eq + e, nu0, u_eq) - F(p_eq - e, nu0, u_eq)) / (2 * h) for e in np.eye(n_p) * h])
    Fn = np.column_stack([(F(p_eq, nu0 + e, u_eq) - F(p_eq, nu0 - e, u_eq)) / (2 * h) for e in np.eye(k) * h])
    Fu = np.column_stack([(F(p_eq, nu0, u_eq + e) - F(p_eq, nu0, u_eq - e)) / (2 * h) for e in np.eye(nu_n) * h])
    Cp = np.linalg.pinv(C)
    dropped = Fp @ (np.eye(n_p) - Cp @ C)
    if np.abs(dropped).max() > FEEDBACK_TOL * max(1.0, np.abs(Fp).max()):
        raise ModelError(f"{mech.name}: the coordinates left out of {list(names)} feed back into the dynamics; "
                         f"keep them (allowed: {list(rm.cmap.names)} or combinations)")
    top = np.vstack([C @ Fp[:n_p] @ Cp, Fp[n_p:] @ Cp])
    A = np.hstack([top, np.vstack([C @ Fn[:n_p], Fn[n_p:]])])
    B = np.vstack([C @ Fu[:n_p], Fu[n_p:]])
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ModelError("linearisation produced non-finite entries")
    nu_names = tuple(rm.basis.names)
    return ReducedLinearization(A=A, B=B, q_eq=q_eq, u_eq=np.asarray(u_eq, dtype=float), name=at or "",
                                state_names=tuple(names) + nu_names, input_names=tuple(mech.spec.actuated),
                                C=C, p_eq=p_eq, coordinate_names=tuple(rm.cmap.names))


def reduced_feedforward(plant, basis, q, nu, nu_dot) -> np.ndarray:
    """Inputs u (least squares) with S^T B u = M_r nu' + b_r - S^T (friction + elements): what
    produces the reduced acceleration nu_dot at (q, nu)."""
    r = reduced_terms(plant, basis, q, nu, np.zeros(plant.nu))
    rhs = r["M_r"] @ np.asarray(nu_dot, dtype=float) + r["b_r"] - r["f_r"]
    return np.linalg.lstsq(r["S"].T @ plant.B, rhs, rcond=None)[0]


class ReducedStateFeedback:
    """u = sat(u_ref(t) - K (x(q, v) - x_ref(t))), x = (C wrap(p - p_ref(t)), nu - nu_ref(t)).

    reference: None (regulate to the linearisation's p_eq, nu = 0, u_eq), or a function
    t -> (p_ref (paper coordinates), nu_ref, u_ref) for tracking (u_ref: feed-forward inputs).
    """

    def __init__(self, mech, lin: ReducedLinearization, K, limits=None, reference=None, friction: bool = True):
        self.rm = ReducedModel(mech, friction)
        self.lin, self.K = lin, np.asarray(K, dtype=float)
        if self.K.shape != (lin.nu, lin.nx):
            raise ZooError(f"gain K has shape {self.K.shape}; expected {(lin.nu, lin.nx)}")
        self.limits = None if limits is None else check_limits(limits, lin.nu)
        self.reference = reference
        self.n_z = lin.C.shape[0]

    def error(self, t, q, v):
        if self.reference is None:
            p_ref, nu_ref, u_ref = self.lin.p_eq, np.zeros(self.rm.basis.size), self.lin.u_eq
        else:
            p_ref, nu_ref, u_ref = self.reference(t)
        x = self.rm.state(q, v, p_ref, self.lin.C)
        x[self.n_z:] -= nu_ref
        return x, u_ref

    def __call__(self, t, q, v):
        x, u_ref = self.error(t, q, v)
        return saturate(u_ref - self.K @ x, self.limits)

    def reset(self):
        pass


def reduced_weights(lin: ReducedLinearization, scales: dict, input_limits):
    """Bryson's rule over the named states: Q = diag(1/scale^2) (states not listed: 1),
    R = diag(1/limit^2)."""
    diag = np.ones(lin.nx)
    for name, s in scales.items():
        if name not in lin.state_names:
            raise unknown("state of the reduced linearisation", name, lin.state_names)
        if not (s > 0):
            raise ZooError(f"LQR scale of {name} must be > 0, got {s!r}")
        diag[lin.state_names.index(name)] = 1.0 / s ** 2
    lim = np.asarray(input_limits, dtype=float)
    return np.diag(diag), np.diag(1.0 / lim ** 2)


def reduced_balance_controller(mech, at=None, input_limits=None, period=None, reference=None, friction=True,
                               Q=None, R=None):
    """(ReducedStateFeedback, ReducedLinearization, LQRDesign) from the mechanism's control data
    ``SPEC.extras["control"]``: "target" (equilibrium), "input_limits", and "reduced" =
    {"coordinates": what ``coordinate_selection`` takes (or fn(mech) -> it), "scales": {state name: Bryson scale}}."""
    from .lqr import lqr
    data = mech.spec.extras.get("control") or {}
    at = at or data.get("target")
    red = data.get("reduced", {})
    nu = len(mech.spec.actuated)
    limits = check_limits(input_limits if input_limits is not None else data["input_limits"], nu) \
        if (input_limits is not None or "input_limits" in data) else None
    coords = red.get("coordinates")
    coords = coords(mech) if callable(coords) else coords   # may depend on parameters (e.g. r/2)
    lin = linearize_reduced(mech, at, coordinates=coords, friction=friction)
    if Q is None or R is None:
        Q0, R0 = reduced_weights(lin, red.get("scales", {}), limits if limits is not None else np.ones(nu))
        Q, R = (Q0 if Q is None else Q), (R0 if R is None else R)
    design = lqr(lin, Q, R, period)
    return ReducedStateFeedback(mech, lin, design.K, limits, reference, friction), lin, design


def design_linearization(mech, at: str, friction: bool = True):
    """(lin, Q, R) for an LQR design about equilibrium ``at``, whatever the mechanism.

    Unconstrained: Pinocchio's state (``linearize_mechanism``, x = (dq, v)) with ``default_weights``.
    Constrained (velocity constraints, e.g. rolling wheels): x = (dq, v) has one uncontrollable
    (constant) direction per constraint row, so the plant is linearised in its reduced state
    x = (C (p - p_eq), nu) (``linearize_reduced``, coordinates and Bryson scales from
    ``SPEC.extras["control"]["reduced"]`` if declared, else every paper coordinate and Q = I),
    R = diag(1 / input_limits^2) (``extras["control"]["input_limits"]``, else R = I)."""
    from .linearize import linearize_mechanism
    from .recipes import default_weights
    if not mech.plant(friction=friction).constraints:
        lin = linearize_mechanism(mech, at, friction=friction)
        Q, R = default_weights(mech)
        return lin, Q, R
    if not mech.spec.reduced_velocities:
        raise ModelError(f"{mech.name} has velocity constraints but declares no reduced velocities "
                         f"(SPEC.reduced_velocities): it cannot be linearised in reduced coordinates")
    data = mech.spec.extras.get("control") or {}
    red = data.get("reduced", {})
    coords = red.get("coordinates")
    coords = coords(mech) if callable(coords) else coords
    lin = linearize_reduced(mech, at, coordinates=coords, friction=friction)
    limits = data.get("input_limits")
    limits = np.ones(lin.nu) if limits is None else check_limits(limits, lin.nu)
    Q, R = reduced_weights(lin, red.get("scales", {}), limits)
    return lin, Q, R
