"""The references of the paper checks, from Pinocchio on the URDF and never from the printed
formulas: one function per printed term (frames, velocities, COM positions, CRBA, polarised RNEA,
the foot's frame Jacobian, the generalised gravity), and the joint torques by RNEA with a ground
force at the foot (``pinocchio_torques``, the counterpart of ``newton_euler``)."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from .model import COORDINATES, FOOT_FRAME, P
from .paper_terms import _B_COLUMNS, _JOINT_PRODUCTS


def _velocity_torque(mech, values, i):
    """qd (4,) -> row i of the leg's velocity torques at the state ``values``, body fixed: Pinocchio's
    rnea at zero acceleration minus gravity (a quadratic form in the leg's joint rates)."""
    model, data, q, _ = _pin_state(mech, values)

    def tau(qd):
        v = np.zeros(model.nv)
        v[6:] = qd
        return (pin.rnea(model, data, q, v, np.zeros(model.nv))
                - pin.computeGeneralizedGravity(model, data, q))[5 + i]
    return tau


def _ref_B_joint(i, j):
    """Coefficient of q_k' q_l' (``_JOINT_PRODUCTS[j]``; columns 1-4 as in ``_ref_B``) in row i of the
    leg's velocity torques, fixed body, by polarisation of Pinocchio's rnea."""
    if j not in _JOINT_PRODUCTS:
        return _ref_B(i, j)

    def fn(mech, values):
        tau = _velocity_torque(mech, values, i)
        k, l_ = _JOINT_PRODUCTS[j]
        ek, el = np.eye(4)[k - 1], np.eye(4)[l_ - 1]
        return float(tau(ek)) if k == l_ else float(tau(ek + el) - tau(ek) - tau(el))
    return fn


def _ref_B(i, j):
    """Coefficient of product j in row i of the leg's velocity torques (fixed body, Pinocchio's
    rnea at zero acceleration minus gravity), by polarisation of the quadratic form."""
    def fn(mech, values):
        tau = _velocity_torque(mech, values, i)
        if j in _B_COLUMNS:
            return float(tau(np.array(_B_COLUMNS[j], dtype=float)))
        e1, ek = np.eye(4)[0], np.eye(4)[j - 1]
        return float(tau(e1 + ek) - tau(e1) - tau(ek))
    return fn


_DATAS: dict = {}   # id(model) -> (model, data): the model is kept, so its id is not reused


def _data_of(model):
    """One pin.Data per model, reused by every _pin_state call (each refreshes it with its own
    forward kinematics; createData cost ~0.2 ms, most of a reference value's time in `check`)."""
    entry = _DATAS.get(id(model))
    if entry is None or entry[0] is not model:
        if len(_DATAS) > 16:
            _DATAS.clear()
        entry = _DATAS[id(model)] = (model, model.createData())
    return entry[1]


def _pin_state(mech, values, acc=False):
    """Pinocchio model and data at the sampled state, built without the paper's formulas: the
    base rotation R_wb = P rpyToMatrix(phi, theta, psi) P and its angular velocity from Pinocchio's
    own rpy Jacobian (pin.rpy.computeRpyJacobian), not from eq. 12."""
    model = mech.model
    data = _data_of(model)
    names = COORDINATES.names
    p = np.array([values[n] for n in names])
    pd = np.array([values.get("d" + n, 0.0) for n in names])
    q = pin.neutral(model)
    R = P @ pin.rpy.rpyToMatrix(*p[3:6]) @ P
    q[:3] = P @ p[:3]
    q[3:7] = pin.Quaternion(R).coeffs()
    q[7:11] = p[6:]
    v = np.zeros(model.nv)
    v[:3] = R.T @ (P @ pd[:3])
    v[3:6] = P @ (pin.rpy.computeRpyJacobian(p[3:6], pin.ReferenceFrame.LOCAL) @ pd[3:6])
    v[6:] = pd[6:]
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    return model, data, q, v


def _frame_R(model, data, name):
    if model.existJointName(name):
        return data.oMi[model.getJointId(name)].rotation
    return data.oMf[model.getFrameId(name)].rotation


def _ref_rotation(parent, child, i, j):
    """[A]_{child,parent}[i, j] = e_child_i . e_parent_j from Pinocchio's placements."""
    def fn(mech, values):
        model, data, _, _ = _pin_state(mech, values)
        Rp = P if parent == "E" else _frame_R(model, data, parent)
        return float((Rp.T @ _frame_R(model, data, child)).T[i, j])
    return fn


def _ref_omega(link, k):
    """omega of `link` (body_e0 or a joint's link) in e0 components, from Pinocchio's velocities."""
    def fn(mech, values):
        model, data, _, _ = _pin_state(mech, values)
        jid = model.getJointId(link)
        w_world = data.oMi[jid].rotation @ data.v[jid].angular
        return float((_frame_R(model, data, "body_e0").T @ w_world)[k])
    return fn


def _ref_com(link_joint, k):
    def fn(mech, values):
        model, data, _, _ = _pin_state(mech, values)
        jid = model.getJointId(link_joint)
        return float((P @ data.oMi[jid].act(model.inertias[jid].lever))[k])
    return fn


def _ref_H(i, j):
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        return float(pin.crba(model, data, q)[5 + i, 5 + j])
    return fn


def _ref_force_lever(joint, sign, i, j):
    """sign (J^T e_j)_i, e_j the j-th axis of ``joint``'s frame and J the foot tip's Jacobian: the joint
    torque per unit ground force along e_j at the foot tip (sign -1: tau = ... + A F_G, +1: tau + A F_G = ...)."""
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        pin.computeJointJacobians(model, data, q)
        Jf = pin.getFrameJacobian(model, data, model.getFrameId(FOOT_FRAME), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        e = data.oMi[model.getJointId(joint)].rotation[:, j]
        return float(sign * (Jf[:3, 5 + i] @ e))
    return fn


def _ref_A(i, j):
    """-(J^T e1j)_i: the joint torque per unit ground force along e1j at the foot tip."""
    return _ref_force_lever("shoulder", -1.0, i, j)


def _ref_A_foot(i, j):
    """+(J^T e4j)_i: the joint torque per unit ground force along e4j at the foot tip (tau + A F_G = ...)."""
    return _ref_force_lever("foot", 1.0, i, j)


def _ref_G(i, j):
    """d tau_i / d g_k: the generalised gravity per unit gravity acceleration along (e13, e11, e12)[j]."""
    def fn(mech, values):
        model, data, q, _ = _pin_state(mech, values)
        e1 = data.oMi[model.getJointId("shoulder")].rotation
        axis = e1[:, (2, 0, 1)[j]]
        saved = model.gravity.linear.copy()
        try:
            model.gravity.linear = axis
            return float(pin.computeGeneralizedGravity(model, data, q)[5 + i])
        finally:
            model.gravity.linear = saved
    return fn


def pinocchio_torques(mech, p, pd, pdd, F_G=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Pinocchio's rnea (free-flyer base acceleration included) with the ground force F_G (E
    components [N]) at the foot tip, joint rows only."""
    model, data = mech.model, mech.data
    q, v = COORDINATES.to_model(model, p, pd)
    a = COORDINATES.acceleration_to_model(model, p, pd, pdd)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    fid = model.getFrameId(FOOT_FRAME)
    jid = model.frames[fid].parentJoint
    R = data.oMi[jid].rotation
    f_local = R.T @ (P @ np.asarray(F_G, dtype=float))
    r_local = model.frames[fid].placement.translation
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[jid] = pin.Force(f_local, np.cross(r_local, f_local))
    return pin.rnea(model, data, q, v, a, fext)[6:10]
