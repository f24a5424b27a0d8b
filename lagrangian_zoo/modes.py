"""Static equilibrium, linearisation to M, C, K and modal analysis of any mechanism's plant.

    M dq'' + C dq' + K dq = 0     about a static equilibrium q_eq (at rest, zero input)

dq is the tangent-space deviation (pin.difference(q_eq, q)), so continuous joints and free-flyers
are handled. M = CRBA at q_eq; K = d(g(q) - F(q, 0))/d(dq), the generalised gravity minus the
plant's forces at rest (force elements, contact springs): preloads (the gravity-loaded springs) are
included, and at an equilibrium K is the Hessian of the potential when all forces are conservative,
so it is symmetric; C = -d(F + friction)/d(v) at v = 0 (dampers; velocity-dependent non-conservative
forces such as creep make C and K non-symmetric). Derivatives are central differences of step h
(default ``FD_STEP``: the forces are arbitrary element callables without derivatives of their own).

Modes: eigenvalues s of the first-order system [[0, I], [-M^-1 K, -M^-1 C]], one per conjugate
pair (Im s >= 0); natural frequency |s| / (2 pi) [Hz], damping ratio -Re(s)/|s| (1 for a real
negative s, -1 for a real positive one, 0 for s = 0). The mode shape is the dq part of the
eigenvector, scaled so that its dominant entry (the largest sqrt(M_ii) |dq_i|) is 1.
Dominant body and direction: the velocity coordinate with the largest share of the mode's kinetic
energy, M_ii |dq_i|^2; the body is the first link of real mass that the coordinate's joint moves,
the direction the joint's axis ("translation y", "rotation z"; a mechanism may rename them in
``SPEC.extras["directions"]``, e.g. "lateral", "yaw").
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .errors import ModelError, ZooError

FD_STEP = 1e-6        # [m or rad]: truncation ~h^2, round-off ~eps |F| / h; see tests/test_modes.py
STATIC_TOL = 1e-9     # Newton stops when |g - F| < STATIC_TOL * max(|g|, 1 N)
MAX_NEWTON = 30


def static_residual(plant, q) -> np.ndarray:
    """g(q) - F(q, 0) - tau_friction(0): the generalised force that must vanish at rest [N or N m]."""
    zero = np.zeros(plant.nv)
    r = pin.rnea(plant.model, plant.data, q, zero, zero).copy()
    if plant.elements:
        r -= plant.element_force(q, zero, 0.0)
    return r - plant.friction_force(zero)


def stiffness_matrix(plant, q, h: float = FD_STEP) -> np.ndarray:
    """K = d(static_residual)/d(dq) at q, central differences in the tangent space."""
    nv = plant.nv
    K = np.zeros((nv, nv))
    for k in range(nv):
        e = np.zeros(nv)
        e[k] = h
        K[:, k] = (static_residual(plant, pin.integrate(plant.model, q, e))
                   - static_residual(plant, pin.integrate(plant.model, q, -e))) / (2 * h)
    return K


def damping_matrix(plant, q, h: float = FD_STEP) -> np.ndarray:
    """C = -d(F + friction)/dv at (q, v = 0), central differences."""
    nv = plant.nv
    C = -plant.friction_jacobian(np.zeros(nv))
    if plant.elements:
        for k in range(nv):
            e = np.zeros(nv)
            e[k] = h
            C[:, k] -= (plant.element_force(q, e, 0.0) - plant.element_force(q, -e, 0.0)) / (2 * h)
    return C


def static_equilibrium(plant, q0, tol: float = STATIC_TOL, h: float = FD_STEP) -> np.ndarray:
    """The configuration at rest near q0 where gravity and the plant's forces balance (zero input).

    Newton's method in the tangent space with the finite-difference stiffness K; the step is the
    least-squares solution, so free directions (K singular: a free rotation, a vehicle free to drift
    sideways) are left where q0 puts them. Raises ZooError if it does not converge.
    """
    if plant.constraints:
        raise ModelError("static_equilibrium: plants with velocity constraints are not supported")
    q = np.array(q0, dtype=float)
    scale = max(float(np.max(np.abs(pin.computeGeneralizedGravity(plant.model, plant.data, q)))), 1.0)
    r = static_residual(plant, q)
    for _ in range(MAX_NEWTON):
        if np.max(np.abs(r)) < tol * scale:
            return q
        K = stiffness_matrix(plant, q, h)
        step = -np.linalg.lstsq(K, r, rcond=1e-12)[0]
        alpha = 1.0
        while True:  # backtracking: the residual must fall
            q_new = pin.integrate(plant.model, q, alpha * step)
            r_new = static_residual(plant, q_new)
            if np.linalg.norm(r_new) < np.linalg.norm(r) or alpha < 1e-4:
                break
            alpha /= 2
        q, r = q_new, r_new
    if np.max(np.abs(r)) < tol * scale:
        return q
    raise ZooError(f"no static equilibrium found near the starting configuration (residual "
                   f"{np.max(np.abs(r)):.3g} after {MAX_NEWTON} Newton steps): the mechanism may not "
                   f"have one there (e.g. an inverted pendulum is one, a falling body is not)")


@dataclass
class SecondOrder:
    """M dq'' + C dq' + K dq = 0 about q_eq (tangent coordinates)."""
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    q_eq: np.ndarray

    def state_matrix(self) -> np.ndarray:
        n = self.M.shape[0]
        Minv = np.linalg.inv(self.M)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.state_matrix())

    def undamped_frequencies(self) -> np.ndarray:
        """Natural frequencies [Hz] of M dq'' + K_sym dq = 0 (scipy's symmetric-definite eigh): real;
        a negative eigenvalue (an unstable equilibrium) gives a negative 'frequency' -sqrt(-w^2)."""
        from scipy.linalg import eigh
        w2 = eigh(0.5 * (self.K + self.K.T), self.M, eigvals_only=True)
        return np.sign(w2) * np.sqrt(np.abs(w2)) / (2 * np.pi)


def second_order(plant, q_eq, h: float = FD_STEP) -> SecondOrder:
    M = pin.crba(plant.model, plant.data, q_eq)
    M = np.triu(M) + np.triu(M, 1).T
    return SecondOrder(M=M, C=damping_matrix(plant, q_eq, h), K=stiffness_matrix(plant, q_eq, h), q_eq=q_eq.copy())


@dataclass
class Mode:
    eigenvalue: complex
    frequency_hz: float
    damping_ratio: float
    body: str
    direction: str
    shape: np.ndarray                 # complex, tangent coordinates (nv,)
    shares: dict = field(default_factory=dict)   # body -> share of the kinetic energy

    def as_dict(self, names) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio, "body": self.body,
                "direction": self.direction, "eigenvalue": [self.eigenvalue.real, self.eigenvalue.imag],
                "shape": {n: [float(z.real), float(z.imag)] for n, z in zip(names, self.shape)},
                "body_shares": {k: round(v, 4) for k, v in self.shares.items()}}


def coordinate_labels(model, directions=None) -> list[tuple[str, str]]:
    """(body, direction) of each velocity coordinate: the first link of real mass the joint moves
    (a link of at least 1 % of the heaviest in its subtree: skips the virtual links of a chain of
    joints) and the joint's axis."""
    directions = directions or {}
    mass = [float(model.inertias[j].mass) for j in range(model.njoints)]
    children = {j: [] for j in range(model.njoints)}
    for j in range(1, model.njoints):
        children[model.parents[j]].append(j)

    def subtree(j):
        out = [j]
        for c in children[j]:
            out += subtree(c)
        return out

    def body_name(j):
        return next((f.name for f in model.frames if f.parentJoint == j and f.type == pin.FrameType.BODY),
                    model.names[j])

    labels = []
    for j in range(1, model.njoints):
        tree = subtree(j)
        heavy = max(mass[i] for i in tree)
        body = body_name(next(i for i in tree if mass[i] >= 0.01 * heavy))
        kind = model.joints[j].shortname()
        for k in range(model.joints[j].nv):
            if kind[-2:-1] in ("P", "R") and kind[-1] in "XYZ" or kind.startswith("JointModelRUB"):
                axis = kind[-1].lower()
                d = f"{'translation' if kind[-2] == 'P' else 'rotation'} {axis}"
            else:
                d = f"{kind.replace('JointModel', '')} {k}"
            labels.append((body, directions.get(d, d)))
    return labels


def modes(system: SecondOrder, labels, zero_tol: float = 1e-9) -> list[Mode]:
    """Modes sorted by natural frequency (see the module docstring)."""
    A = system.state_matrix()
    n = system.M.shape[0]
    s, V = np.linalg.eig(A)
    scale = max(np.max(np.abs(s)), 1.0)
    out = []
    Mdiag = np.diag(system.M)
    for i in range(len(s)):
        z = s[i]
        if z.imag < -zero_tol * scale:  # the other member of a conjugate pair is kept
            continue
        mag = abs(z)
        if mag <= zero_tol * scale:
            zeta, f = 0.0, 0.0
        else:
            zeta, f = -z.real / mag, mag / (2 * np.pi)
        shape = V[:n, i]
        k = int(np.argmax(np.sqrt(np.abs(Mdiag)) * np.abs(shape)))
        if abs(shape[k]) > 0:
            shape = shape / shape[k]   # the dominant entry is 1 (real)
        energy = Mdiag * np.abs(shape) ** 2
        shares = {}
        for (body, _), e in zip(labels, energy):
            shares[body] = shares.get(body, 0.0) + float(e)
        total = sum(shares.values()) or 1.0
        shares = {b: e / total for b, e in sorted(shares.items(), key=lambda kv: -kv[1])}
        body = next(iter(shares))
        dof = max((i for i in range(n) if labels[i][0] == body), key=lambda i: energy[i])
        out.append(Mode(eigenvalue=complex(z), frequency_hz=float(f), damping_ratio=float(zeta), body=body,
                        direction=labels[dof][1], shape=shape, shares=shares))
    return sorted(out, key=lambda m: (m.frequency_hz, m.damping_ratio))


def start_configuration(mech, at: str | None = None) -> np.ndarray:
    """Newton's starting point: the named equilibrium of SPEC.equilibria, else (at None) the first
    of them in name order, else the model's neutral configuration."""
    from .control.linearize import equilibrium_configuration
    if at is not None:
        return equilibrium_configuration(mech, at)
    if mech.spec.equilibria:
        return equilibrium_configuration(mech, sorted(mech.spec.equilibria)[0])
    return pin.neutral(mech.model)


def modal_analysis(mech, at: str | None = None, h: float = FD_STEP, friction: bool = True, q_eq=None):
    """(SecondOrder, modes) of a loaded mechanism about its static equilibrium near ``at``."""
    if not (np.isfinite(h) and 0 < h <= 1e-2):
        raise ZooError(f"linearisation step h = {h!r} is not allowed; use 0 < h <= 1e-2 (m or rad)")
    plant = mech.plant(friction=friction)
    if q_eq is None:
        q_eq = static_equilibrium(plant, start_configuration(mech, at))
    system = second_order(plant, q_eq, h)
    labels = coordinate_labels(mech.model, mech.spec.extras.get("directions"))
    return system, modes(system, labels)


def velocity_names(model) -> list[str]:
    """A name per velocity coordinate: the joint's name (suffixed by the index for multi-dof joints)."""
    out = []
    for j in range(1, model.njoints):
        nv = model.joints[j].nv
        out += [model.names[j]] if nv == 1 else [f"{model.names[j]}[{k}]" for k in range(nv)]
    return out


def mode_trajectory(mech, system: SecondOrder, mode: Mode, periods: float = 3.0, amplitude: float = 0.05,
                    fps: float = 30.0):
    """A Trajectory that animates one mode: q(t) = q_eq (+) a Re(shape e^{i w t}) with the damping
    left out (so it loops), w the mode's natural frequency; a scales the largest translation to
    ``amplitude`` [m] (or the largest rotation to ``amplitude`` rad when there is no translation)."""
    from .trajectory import Trajectory
    model = mech.model
    w = 2 * np.pi * mode.frequency_hz
    T = periods / mode.frequency_hz if mode.frequency_hz > 0 else 2.0
    t = np.arange(0.0, T + 0.5 / fps, 1.0 / fps)
    shape = mode.shape / np.max(np.abs(mode.shape))
    a = amplitude
    Q = np.array([pin.integrate(model, system.q_eq, a * np.real(shape * np.exp(1j * w * tk))) for tk in t])
    V = np.array([a * np.real(1j * w * shape * np.exp(1j * w * tk)) for tk in t])
    p, pd = mech.coordinates.from_trajectory(model, Q, V, t)
    zeros = np.zeros(len(t))
    return Trajectory(t=t, q=Q, v=V, u=np.zeros((len(t), 0)), tau=np.zeros_like(V), energy=zeros,
                      work_input=zeros, work_friction=zeros, work_external=zeros, p=p, pd=pd,
                      joint_names=mech.joint_names, coordinate_names=list(mech.coordinates.names),
                      input_names=list(mech.spec.actuated), mechanism=mech.name, variant=mech.variant,
                      scenario=f"mode {mode.frequency_hz:.3g} Hz {mode.body} {mode.direction}",
                      integrator="modal", dt=1.0 / fps, params=dict(mech.params))


# ------------------------------------------------------------------------------------------------
# Stability against a parameter (a speed): the critical value where the least-damped eigenvalue
# crosses the imaginary axis
# ------------------------------------------------------------------------------------------------
def with_parameters(mech, **values):
    """The mechanism with parameters changed: a copy sharing the model when they are all used only
    by the plant (target "plant"), else reloaded from its xacro."""
    import dataclasses

    from .mechanism import load
    overrides = {**{k: mech.params[k] for k in mech._overrides}, **values}
    if all(mech.spec.parameter(k).target == "plant" for k in values):
        new = dataclasses.replace(mech, params=mech.spec.resolve(overrides))
        new._overrides = tuple(overrides)
        return new
    return load(mech.spec, variant=mech.variant, **overrides)


def least_damped(eigenvalues, zero_tol: float = 1e-9):
    """(largest real part [1/s], smallest damping ratio) among the eigenvalues, zero ones (rigid
    body motions, |s| <= zero_tol max(|s|, 1)) left out."""
    s = np.asarray(eigenvalues)
    s = s[np.abs(s) > zero_tol * max(np.max(np.abs(s)), 1.0)]
    return float(np.max(s.real)), float(np.min(-s.real / np.abs(s)))


def stability_sweep(mech, parameter: str, values, q_eq=None, h: float = FD_STEP) -> list[dict]:
    """For each value of ``parameter``: the eigenvalues of the linearisation about the static
    equilibrium (recomputed from the previous one), the largest real part and the least damping."""
    out = []
    for value in values:
        m = with_parameters(mech, **{parameter: float(value)})
        plant = m.plant()
        q_eq = static_equilibrium(plant, pin.neutral(m.model) if q_eq is None else q_eq)
        s = second_order(plant, q_eq, h).eigenvalues()
        growth, zeta = least_damped(s)
        out.append({"value": float(value), "max_real": growth, "min_damping_ratio": zeta,
                    "eigenvalues": s, "q_eq": q_eq})
    return out


def critical_value(mech, parameter: str, values, tol: float = 1e-3, h: float = FD_STEP):
    """(critical value or None, sweep): where the largest real part of the eigenvalues first turns
    from negative to positive along the increasing grid ``values``, refined by bisection to ``tol``
    (relative). None when there is no such crossing on the grid (stable throughout, or unstable
    from its first value on: then widen the grid)."""
    sweep = stability_sweep(mech, parameter, values, h=h)
    growth = [r["max_real"] for r in sweep]
    k = next((i for i in range(1, len(growth)) if growth[i - 1] < 0 <= growth[i]), None)
    if k is None:
        return None, sweep
    lo, hi = sweep[k - 1]["value"], sweep[k]["value"]
    q_eq = sweep[k]["q_eq"]
    while hi - lo > tol * hi:
        mid = 0.5 * (lo + hi)
        g = stability_sweep(mech, parameter, [mid], q_eq=q_eq, h=h)[0]["max_real"]
        lo, hi = (mid, hi) if g < 0 else (lo, mid)
    return 0.5 * (lo + hi), sweep
