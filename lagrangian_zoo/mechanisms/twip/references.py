"""twip: the reference quantities of the slides' printed terms, from Pinocchio on the model
(null-space dynamics of the rolling constraints): every ``Term.reference`` of paper.py resolves here."""
from __future__ import annotations

import numpy as np

# Variants whose reference quantities are formed as the slides form them: Lagrange's equations
# applied directly to L(alpha, v, omega, alpha') with (x, theta) treated as coordinates, on the slides'
# planar split of the motion: every quantity of the sagittal motion is evaluated at omega = 0 and every
# quantity of the yaw motion at alpha = 0 (see the model card: this drops the Hamel terms).
PLANAR = frozenset({"slides_planar"})


def reference(name):
    """fn(mech, values) for the term ``name``: Pinocchio on ``mech`` (see the block comment)."""
    def fn(mech, values):
        return float(_reference_value(mech, name, values))
    return fn


def _state(mech, values, alpha=None, nu=None):
    """(plant, basis, q, nu) at the sampled pose; nu = (v, omega, alpha') from the symbols."""
    al = values["alpha"] if alpha is None else alpha
    q = _pose(mech, (values["x"], values["y"], values["theta"], values["theta_r"], values["theta_l"], al))
    if nu is None:
        nu = np.array([values["v"], values["dtheta"], values["dalpha"]])
    plant, basis = _plant_of(mech)
    return plant, basis, q, np.asarray(nu, dtype=float)


_PLANTS: dict = {}
_POSES: dict = {}
_REDUCED: dict = {}


def _pose(mech, p: tuple):
    """q of the paper pose p (a tuple), remembered for the last few poses of ``mech``: the
    references at one state ask for the same pose many times (a fresh copy each time)."""
    key = (id(mech), mech.variant, p)
    hit = _POSES.get(key)
    if hit is None or hit[0] is not mech:
        if len(_POSES) > 16:
            _POSES.clear()
        hit = _POSES[key] = (mech, mech.to_model(list(p))[0])
    return hit[1].copy()


def _reduced(plant, basis, q, nu, u):
    """nullspace.reduced_terms(plant, basis, q, nu, u), remembered for the last few calls: the
    forces Q_* and the residuals EOM_* of one state need the same terms (callers only read them)."""
    from ...nullspace import reduced_terms
    key = (id(plant), q.tobytes(), np.asarray(nu, dtype=float).tobytes(), np.asarray(u, dtype=float).tobytes())
    hit = _REDUCED.get(key)
    if hit is None or hit[0] is not plant:
        if len(_REDUCED) > 16:
            _REDUCED.clear()
        hit = _REDUCED[key] = (plant, reduced_terms(plant, basis, q, nu, u))
    return hit[1]


def _memo_last(fn):
    """fn(mech, values) remembered for the last (mech, values) only: the cross-check evaluates every
    reference at one state before the next, and the three rows of one vector (Q_*, EOM_*, y*dot,
    K_*, C_*, the S columns) come from one computation. The result is shared: callers only read it."""
    last = {}

    def wrapper(mech, values):
        key = tuple(values.items())
        if last.get("mech") is not mech or last.get("variant") != mech.variant or last.get("key") != key:
            last.clear()
            last.update(mech=mech, variant=mech.variant, key=key, value=fn(mech, values))
        return last["value"]
    wrapper.__doc__, wrapper.__name__ = fn.__doc__, fn.__name__
    return wrapper


def _plant_of(mech):
    """(plant without friction, reduced basis) of a mechanism, built once per loaded mechanism (the
    reference functions are called at every state of the cross-check)."""
    key = id(mech)
    if key not in _PLANTS or _PLANTS[key][0] is not mech:
        if len(_PLANTS) > 32:
            _PLANTS.clear()
        _PLANTS[key] = (mech, mech.plant(friction=False), mech.reduced_basis())
    return _PLANTS[key][1:]


def _wheel_forces(mech, plant, basis, q, d_r, d_l):
    """S^T J^T F of forces d_r, d_l along the heading on the right and left wheel axles."""
    import pinocchio as pin
    model, data = plant.model, plant.data
    pin.computeJointJacobians(model, data, q)
    out = np.zeros(plant.nv)
    heading = data.oMi[model.getJointId("root_joint")].rotation[:, 0]
    for joint, f in (("wheel_right_joint", d_r), ("wheel_left_joint", d_l)):
        J = pin.getJointJacobian(model, data, model.getJointId(joint), pin.LOCAL_WORLD_ALIGNED)[:3]
        out += J.T @ (f * heading)
    return basis.matrix(plant, q).T @ out


def _generalised_forces(mech, values, q=None):
    plant, basis, q0, nu = _state(mech, values)
    q = q0 if q is None else q
    u = np.array([values["tau_r"], values["tau_l"]])
    r = _reduced(plant, basis, q, nu, u)
    return r["f_r"] + _wheel_forces(mech, plant, basis, q, values["d_r"], values["d_l"])


_forces_at = _memo_last(lambda mech, values: _generalised_forces(mech, values))


@_memo_last
def _residual(mech, values):
    """M_r nu' + b_r - (f_r + forces): the three reduced equations' residuals (v, omega, alpha rows)."""
    nudot = np.array([values["dv"], values["ddtheta"], values["ddalpha"]])

    def rows(alpha=None, nu=None):
        plant, basis, q, n = _state(mech, values, alpha, nu)
        u = np.array([values["tau_r"], values["tau_l"]])
        r = _reduced(plant, basis, q, n, u)
        return r["M_r"] @ nudot + r["b_r"] - r["f_r"] - _wheel_forces(mech, plant, basis, q, values["d_r"],
                                                                     values["d_l"])
    if mech.variant not in PLANAR:
        return rows()
    sag = rows(nu=[values["v"], 0.0, values["dalpha"]])
    yaw = rows(alpha=0.0)
    return np.array([sag[0], yaw[1], sag[2]])


@_memo_last
def _first_order(mech, values):
    """(v', omega', alpha'') at the slides' state y (y1 alpha, y2 alpha', y3 theta, y4 omega, y6 v)."""
    vals = dict(values, alpha=values["y1"], theta=values["y3"], v=values["y6"], dtheta=values["y4"],
                dalpha=values["y2"])
    u = np.array([values["tau_r"], values["tau_l"]])

    def solve(alpha=None, nu=None):
        plant, basis, q, n = _state(mech, vals, alpha, nu)
        r = _reduced(plant, basis, q, n, u)
        rhs = r["f_r"] + _wheel_forces(mech, plant, basis, q, values["d_r"], values["d_l"]) - r["b_r"]
        return np.linalg.solve(r["M_r"], rhs)
    if mech.variant not in PLANAR:
        return solve()
    sag = solve(nu=[vals["v"], 0.0, vals["dalpha"]])
    yaw = solve(alpha=0.0)
    return np.array([sag[0], yaw[1], sag[2]])


def _body_energies(mech, values, alpha, nu):
    """(platform, wheels, body rotation about its COM, body COM translation) kinetic energies [J]."""
    import pinocchio as pin
    plant, basis, q, n = _state(mech, values, alpha, nu)
    model, data = plant.model, plant.data
    v = basis.matrix(plant, q) @ n
    pin.forwardKinematics(model, data, q, v)
    ke = {}
    for joint in ("root_joint", "wheel_right_joint", "wheel_left_joint", "pitch"):
        i = model.getJointId(joint)
        ke[joint] = 0.5 * float(model.inertias[i].vtiv(data.v[i]))
    i = model.getJointId("pitch")
    I = model.inertias[i]
    w = data.v[i].angular
    rot = 0.5 * float(w @ I.inertia @ w)
    return ke["root_joint"], ke["wheel_right_joint"] + ke["wheel_left_joint"], rot, ke["pitch"] - rot


@_memo_last
def _energies(mech, values):
    if mech.variant not in PLANAR:
        return np.array(_body_energies(mech, values, None, None))
    sag = np.array(_body_energies(mech, values, None, [values["v"], 0.0, values["dalpha"]]))
    yaw = np.array(_body_energies(mech, values, 0.0, [0.0, values["dtheta"], 0.0]))
    return sag + yaw


def _S_entry(mech, values, i, j):
    """Paper rate i for theta_r' = 1, theta_l' = 0 (j = 1) or the reverse (j = 2), from the null space
    of the contact Jacobians: nu = (r (wr + wl)/2, r (wr - wl)/d, 0)."""
    value = _S_columns(mech, values)[j][{1: 0, 2: 1, 3: 2, 4: 3, 5: 4}[i]]
    return 0.0 if abs(value) < 1e-14 else value   # entries that vanish exactly come out as ~1e-16


@_memo_last
def _S_columns(mech, values):
    """j -> paper rates for the wheel rates of column j of S (see _S_entry), at one state."""
    r, d = mech.params["r"], mech.params["d"]
    plant, basis, q, _ = _state(mech, values)
    S = basis.matrix(plant, q)
    out = {}
    for j, (wr, wl) in ((1, (1.0, 0.0)), (2, (0.0, 1.0))):
        nu = np.array([r * (wr + wl) / 2, r * (wr - wl) / d, 0.0])
        out[j] = mech.from_model(q, S @ nu)[1]
    return out


@_memo_last
def _contact_rows(mech, values):
    """(lateral velocity of the axle midpoint, forward contact-point velocity of the right and left
    wheels) for the sampled paper rates (any rates, rolling or not)."""
    import pinocchio as pin
    p = [values[k] for k in ("x", "y", "theta", "theta_r", "theta_l", "alpha")]
    pd = [values["d" + k] for k in ("x", "y", "theta", "theta_r", "theta_l", "alpha")]
    q, v = mech.to_model(p, pd)
    plant, _ = _plant_of(mech)
    model, data = plant.model, plant.data
    pin.forwardKinematics(model, data, q, v)
    lateral = float(data.v[model.getJointId("root_joint")].linear[1])
    heading = np.array([np.cos(p[2]), np.sin(p[2]), 0.0])
    right, left = (float(heading @ c.contact_velocity(model, data, q, v)) for c in plant.constraints)
    return lateral, right, left


def _forward_speed(mech, values):
    """The axle midpoint's forward speed [m/s] from Pinocchio at the sampled state (the planar
    root's body-frame x velocity for nu = (v, omega, alpha'))."""
    import pinocchio as pin
    plant, basis, q, nu = _state(mech, values)
    model, data = plant.model, plant.data
    pin.forwardKinematics(model, data, q, basis.matrix(plant, q) @ nu)
    return float(data.v[model.getJointId("root_joint")].linear[0])


def _reference_value(mech, name, values):
    if name.startswith("C_"):
        lat, right, left = _contact_rows(mech, values)
        return {"C_lateral": lat, "C_right": right, "C_left": left}[name]
    if name.startswith("S") and len(name) == 3:
        return _S_entry(mech, values, int(name[1]), int(name[2]))
    if name in ("K_w", "K_p", "K_l"):
        plat, wheels, rot, trans = _energies(mech, values)
        return {"K_w": wheels, "K_p": plat + rot, "K_l": trans}[name]
    if name == "U":
        import pinocchio as pin
        plant, _, q, _ = _state(mech, values)
        q0, _ = _state(mech, values, alpha=0.0)[2], None
        return (pin.computePotentialEnergy(plant.model, plant.data, q)
                - pin.computePotentialEnergy(plant.model, plant.data, q0))
    if name.startswith("Q_"):
        return _forces_at(mech, values)[{"Q_v": 0, "Q_omega": 1, "Q_alpha": 2}[name]]
    if name.startswith("EOM_"):
        return _residual(mech, values)[{"EOM_v": 0, "EOM_omega": 1, "EOM_alpha": 2}[name]]
    if name == "y6":
        return _forward_speed(mech, values)
    if name in ("y1dot", "y3dot", "y5dot"):
        return values[{"y1dot": "y2", "y3dot": "y4", "y5dot": "y6"}[name]]
    if name in ("y2dot", "y4dot", "y6dot"):
        return _first_order(mech, values)[{"y6dot": 0, "y4dot": 1, "y2dot": 2}[name]]
    raise KeyError(name)
