"""Frames and Jacobians the force elements act through: a frame's id (a ZooError naming the frame
when it is unknown) and its Jacobian in world axes at its origin (``WORLD``: LOCAL_WORLD_ALIGNED)."""
from __future__ import annotations

import numpy as np
import pinocchio as pin

WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _frame_id(model, name: str) -> int:
    from ..errors import unknown
    if not model.existFrame(name):
        raise unknown("frame", name, [f.name for f in model.frames])
    return model.getFrameId(name)


def _frame_jacobian(model, data, fid) -> np.ndarray:
    """Jacobian (6 x nv: linear, angular) of a frame in world axes at its origin. Reshaped because
    Pinocchio's Python binding returns a flat (6,) array when nv = 1."""
    return np.reshape(pin.getFrameJacobian(model, data, fid, WORLD), (6, model.nv))


def _point_jacobian(model, data, fid) -> np.ndarray:
    """Linear Jacobian (3 x nv) of a frame's origin, in world axes."""
    return _frame_jacobian(model, data, fid)[:3]
