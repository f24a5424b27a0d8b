"""Reference values of the paper's printed quantities, computed by Pinocchio (kind "quantity" of the cross-check).

Each reference is a function ``ref(mech, values) -> float`` of the paper's coordinates and rates by
name: rotation-matrix entries, S1 and omega2 (eqs. 4-20), potentials (eqs. 28-34), contact
generalised forces (eqs. 47-48) on this model or on the paper's tree (paper_tree.py), suspension
energies and Rayleigh functions (eqs. 35-36) from the model's Bushing elements, eq. 26's kinetic
energy. ``quantity_reference`` picks the one for a row of ``paper.PRINTED_QUANTITIES``.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pinocchio as pin

from .model import JOINT_OF, suspension_elements
from .paper_tree import cached_tree, tree_data, paper_tree_state


_KIN = {}


def _kinematics(model):
    """(data, q index of each car-body joint, frame ids) of a model, made once per model object (the
    cross-check calls the references ~10^4 times; createData of this 37-joint model costs ~1 ms)."""
    key = id(model)
    if key not in _KIN or _KIN[key][0] is not model:
        if len(_KIN) > 8:
            _KIN.clear()
        idx = {k: model.joints[model.getJointId(f"car_body_{JOINT_OF[k[:-1]]}")].idx_q
               for k in ("y1", "z1", "theta1", "phi1", "psi1")}
        frames = {n: model.getFrameId(n) for n in ("car_body_yaw_link", "car_body_pitch_link", "car_body")}
        _KIN[key] = (model, model.createData(), idx, frames)
    return _KIN[key][1:]


def _set_car_body(mech, values):
    data, idx, _ = _kinematics(mech.model)
    q = pin.neutral(mech.model)
    for k, i in idx.items():
        q[i] = values.get(k, 0.0)
    return q


def _unit_entry(x) -> float:
    """An entry of a rotation matrix or of S1 (dimensionless, |x| <= 1) to 1e-15 absolute: products
    of sines leave ~1e-16 of round-off where an entry is identically zero (e.g. [phi]_12), which the
    cross-check's per-quantity scale would otherwise read as a relative error of 1."""
    return float(np.round(x, 15))


def _rotation_entry(matrix, i, j):
    def ref(mech, values):
        model = mech.model
        data, _, frames = _kinematics(model)
        pin.framesForwardKinematics(model, data, _set_car_body(mech, values))
        R = {n: data.oMf[f].rotation for n, f in frames.items()}
        T = {"T1": R["car_body"].T, "psi": R["car_body_yaw_link"].T,
             "phi": (R["car_body_yaw_link"].T @ R["car_body_pitch_link"]).T,
             "theta": (R["car_body_pitch_link"].T @ R["car_body"]).T}[matrix]
        return _unit_entry(T[i, j])
    return ref


def _s1_entry(i, j):
    def ref(mech, values):
        model = mech.model
        data = _kinematics(model)[0]
        q = _set_car_body(mech, values)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        col = model.joints[model.getJointId(f"car_body_{('roll', 'pitch', 'yaw')[j]}")].idx_v
        J = pin.getFrameJacobian(model, data, model.getFrameId("car_body"), pin.ReferenceFrame.LOCAL)
        return _unit_entry(J[3 + i, col])
    return ref


def _omega2(i):
    def ref(mech, values):
        tree = cached_tree(mech, "eq. 31")
        data = tree_data(tree)
        q, v = paper_tree_state(tree, values)
        pin.forwardKinematics(tree, data, q, v)
        pin.updateFramePlacements(tree, data)
        return float(pin.getFrameVelocity(tree, data, tree.getFrameId("bolster2"), pin.ReferenceFrame.LOCAL).angular[i])
    return ref


def _v1(mech, values):
    model = mech.model
    data = _kinematics(model)[0]
    pin.framesForwardKinematics(model, data, _set_car_body(mech, values))
    z = data.oMf[model.getFrameId("car_body")].translation[2]
    return float(mech.params["m_c"] * mech.params["g"] * (z - mech.params["z_c"] - values["zST1"]))


def _v2(mech, values):
    tree = cached_tree(mech, "eq. 31")
    data = tree_data(tree)
    pin.framesForwardKinematics(tree, data, paper_tree_state(tree, values)[0])
    z = data.oMf[tree.getFrameId("bolster2")].translation[2] - mech.params["z_c"]
    return float(mech.params["m_b"] * mech.params["g"] * (z - values["zST2"]))


def _contact_q(mech, values, coordinate):
    """Q_coordinate = sum_j J_j^T F_j over the front bogie's four contact points on the paper's tree
    (eq. 39), F_j = (0, F_Yj, F_Zj). Variant ``small_angles`` (the paper's linearisation): the
    first-order Taylor polynomial in the angles, by central differences of step 1e-6 (error ~1e-12)."""
    tree = cached_tree(mech, "eq. 39")
    data = tree_data(tree)
    F = {j: np.array([0.0, values[f"F_Y{j}"], values[f"F_Z{j}"]]) for j in range(1, 5)}
    col = tree.joints[tree.getJointId(coordinate)].idx_v

    def Q(vals):
        q, _ = paper_tree_state(tree, vals)
        pin.computeJointJacobians(tree, data, q)
        pin.updateFramePlacements(tree, data)
        return float(sum(pin.getFrameJacobian(tree, data, tree.getFrameId(f"contact{j}"),
                                               pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, col] @ F[j] for j in F))
    if mech.variant != "small_angles":
        return Q(values)
    angles = [n for n in tree.names[1:] if n[0] in "pt"]
    zero = {**values, **{a: 0.0 for a in angles}}
    h = 1e-6
    return Q(zero) + sum(values.get(a, 0.0) * (Q({**zero, a: h}) - Q({**zero, a: -h})) / (2 * h) for a in angles)


def _susp_element(mech, name):
    els = [e for e in suspension_elements(mech.params) if e.frame_a == f"{name}_a"]
    return els[0].bind(mech.model)


@lru_cache(maxsize=64)
def _susp_map(key, name, com):
    """(G, k, c, k_rot) of one suspension element: its deflection to first order about the unloaded
    position p = 0, Delta = G p (rows: frame_a's x, y, z, then the relative rotation vector about x),
    from Pinocchio's frame Jacobians there; com: the attachment points moved to their bodies'
    centre-of-mass heights (variant com_attachments)."""
    mech = _SUSP_MECH[key]
    model, data = mech.model, mech.model.createData()
    e = _susp_element(mech, name)
    q, _ = mech.to_model(np.zeros(mech.coordinates.size))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Jp = mech.coordinates.jacobian(model)
    rows = []
    for fid in (e._a, e._b):
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        jid = model.frames[fid].parentJoint
        s = np.zeros(3)
        if com:
            s[2] = data.oMi[jid].act(model.inertias[jid].lever)[2] - data.oMf[fid].translation[2]
        rows.append((J[:3] - pin.skew(s) @ J[3:], J[3:]))
    Ra = data.oMf[e._a].rotation
    G = np.vstack([Ra.T @ (rows[1][0] - rows[0][0]), (Ra.T @ (rows[1][1] - rows[0][1]))[:1]]) @ Jp
    return G, np.asarray(e.k, float), np.asarray(e.c, float), float(e.k_rot[0])


_SUSP_MECH = {}


def suspension_reference(names, component, what):
    """½ k Delta_c^2 (what "V"), ½ c Delta_c'^2 ("D") or ½ Delta_c'^2 ("D/c") summed over the
    elements ``names``, component 0-2 (x, y, z of frame_a) or 3 (the rotational spring about x: the
    anti-roll bar), Delta = G p to first order (``_susp_map``)."""
    def ref(mech, values):
        key = (id(mech.model), mech.variant, tuple(sorted(mech.params.items())))
        _SUSP_MECH[key] = mech
        names_ = mech.coordinates.names
        x = np.array([values.get(("d" if what != "V" else "") + n, 0.0) for n in names_])
        total = 0.0
        for name in names:
            G, k, c, k_rot = _susp_map(key, name, mech.variant == "com_attachments")
            d = float(G[component] @ x)
            if component == 3:
                coef = 0.0 if mech.variant == "no_anti_roll_bar" else k_rot
            else:
                coef = {"V": k[component], "D": c[component], "D/c": 1.0}[what]
            total += 0.5 * coef * d * d
        return total
    return ref


def car_body_translational_ke(mech, values):
    """½ m_c |v_C|^2 of the car body's centre of mass from Pinocchio (eq. 26's reference)."""
    model = mech.model
    data = _kinematics(model)[0]
    names = mech.coordinates.names
    q, v = mech.to_model(np.array([values.get(n, 0.0) for n in names]),
                         np.array([values.get("d" + n, 0.0) for n in names]))
    pin.forwardKinematics(model, data, q, v)
    jid = model.frames[model.getFrameId("car_body")].parentJoint
    vc = data.oMi[jid].rotation @ (data.v[jid].linear + np.cross(data.v[jid].angular, model.inertias[jid].lever))
    return float(0.5 * model.inertias[jid].mass * vc @ vc)


def quantity_reference(row: dict):
    """The reference function of one printed quantity (a row of ``paper.PRINTED_QUANTITIES``: its
    "name" and "reference", e.g. T1_12 and "T1": entry (1, 2) of T1)."""
    name, kind = row["name"], row["reference"]
    if kind in ("T1", "psi", "phi", "theta", "S1"):
        ij = name.split("_")[1]
        i, j = int(ij[0]) - 1, int(ij[1]) - 1
        return _s1_entry(i, j) if kind == "S1" else _rotation_entry(kind, i, j)
    if kind == "omega2":
        return _omega2(int(name[-1]) - 1)
    if kind in ("V1", "V2"):
        return {"V1": _v1, "V2": _v2}[kind]
    if kind in ("Q_y1", "Q_y2"):
        coordinate = kind[2:]
        return lambda mech, values: _contact_q(mech, values, coordinate)
    raise KeyError(f"no reference for the printed quantity {name!r} (kind {kind!r})")

