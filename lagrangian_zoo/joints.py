"""Where a named joint sits in Pinocchio's (q, v), and the joint kinds the generic core knows.

Pinocchio stores a 1-dof joint's coordinate in q as
  scalar:      theta itself (revolute, prismatic; nq = nv = 1), or
  angle pair:  (cos theta, sin theta) (URDF ``continuous`` = revolute unbounded; nq = 2, nv = 1).
Multi-dof joints (free-flyer: nq 7, nv 6; planar: nq 4, nv 3; spherical; translation) have their
own configuration spaces. Kinds are Pinocchio's ``JointModel.shortname()``.
"""
from __future__ import annotations

from dataclasses import dataclass

import pinocchio as pin

from .errors import ModelError, unknown

# continuous joints: q = (cos theta, sin theta)
ANGLE_JOINTS = frozenset({"JointModelRUBX", "JointModelRUBY", "JointModelRUBZ",
                          "JointModelRevoluteUnboundedUnaligned"})
# revolute and prismatic joints: q = theta (rad or m)
SCALAR_JOINTS = frozenset({"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelPX", "JointModelPY",
                           "JointModelPZ", "JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"})
ONE_DOF_JOINTS = ANGLE_JOINTS | SCALAR_JOINTS
# joints whose pin.integrate is q + v in a chart (dIntegrate = I): no chart Jacobian to solve
IDENTITY_TANGENT_JOINTS = ONE_DOF_JOINTS | {"JointModelTranslation"}


@dataclass(frozen=True)
class JointSlot:
    """A joint's place in (q, v): q[idx_q : idx_q + nq], v[idx_v : idx_v + nv]."""
    name: str
    kind: str       # Pinocchio's shortname, e.g. "JointModelRUBZ"
    idx_q: int
    idx_v: int
    nq: int
    nv: int
    is_angle: bool  # a continuous joint: q[idx_q], q[idx_q + 1] = cos, sin


def joint_slot(model: pin.Model, name: str, one_dof: bool = True, purpose: str = "this use") -> JointSlot:
    """The slot of joint ``name``; UnknownNameError listing the model's joints if it has none.

    one_dof: require a revolute, continuous or prismatic joint (``ONE_DOF_JOINTS``), else a
    ModelError naming ``purpose`` (what needs it, e.g. "a PID loop").
    """
    if not model.existJointName(name):
        raise unknown("joint", name, list(model.names[1:]))
    j = model.joints[model.getJointId(name)]
    kind = j.shortname()
    if one_dof and kind not in ONE_DOF_JOINTS:
        allowed = ", ".join(one_dof_joints(model)) or "(none)"
        raise ModelError(f"joint {name!r} ({kind}, {j.nv} velocities) is not a 1-dof joint; {purpose} needs a "
                         f"revolute, continuous or prismatic joint, one of: {allowed}")
    return JointSlot(name=name, kind=kind, idx_q=j.idx_q, idx_v=j.idx_v, nq=j.nq, nv=j.nv,
                     is_angle=kind in ANGLE_JOINTS)


def one_dof_joints(model: pin.Model) -> list[str]:
    """Names of the model's revolute, continuous and prismatic joints, in model order."""
    return [model.names[i] for i in range(1, model.njoints) if model.joints[i].shortname() in ONE_DOF_JOINTS]


def needs_chart_jacobian(model: pin.Model) -> bool:
    """True when some joint's tangent map is not the identity (continuous, spherical, free-flyer,
    planar): the integrators then carry the chart Jacobian of ``pin.integrate``."""
    return any(j.shortname() not in IDENTITY_TANGENT_JOINTS for j in model.joints[1:])


def dynamic_signature(model: pin.Model) -> bytes:
    """What ABA depends on: joint kinds and placements, inertias, gravity, armature. Two models
    with equal signatures give the same accelerations, so one ModelPool (or compiled kernel model)
    serves both."""
    import numpy as np
    parts = [np.array([model.nq, model.nv, model.njoints], dtype=float)]
    parts += [np.asarray(model.inertias[i].toDynamicParameters()) for i in range(model.njoints)]
    parts += [np.asarray(model.jointPlacements[i].homogeneous).ravel() for i in range(model.njoints)]
    parts += [np.asarray(model.gravity.vector), np.asarray(model.armature), np.asarray(model.parents, dtype=float)]
    kinds = "|".join(j.shortname() + str(getattr(j, "axis", "")) for j in model.joints)
    return np.concatenate(parts).tobytes() + kinds.encode()
