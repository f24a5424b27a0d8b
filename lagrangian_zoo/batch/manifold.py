"""Batched ``pin.integrate``: q_out = q (+) delta for B configurations at once, in numpy.

Pinocchio's Python ``integrate`` takes one configuration per call (~1 us of Python each); the batch
engine needs it B times per RK stage. This module evaluates the same maps joint kind by joint kind
on (B, nq) arrays:

  scalar joints (revolute, prismatic, translation):  q + delta
  continuous joints, q = (cos th, sin th):           rotate the pair by delta
  planar (x, y, cos th, sin th), v = body (vx, vy, w): SE(2) exponential, M0 * exp(v)
  spherical (quaternion x, y, z, w), v = body omega:  q0 * exp(omega)
  free-flyer (p, quaternion), v = body (v, omega):    SE(3) exponential, M0 * exp6(v)

Each map ends as Pinocchio's does: a unit pair/quaternion renormalised to first order
(x * (3 - |x|^2) / 2) and, for the free-flyer's quaternion, the sign that keeps q.q0 >= 0. Results equal
``pin.integrate`` to round-off (tests/test_batch.py checks 1e-14 on random states of each kind).
A model with any other joint kind (composite, mimic, helical, universal, ...) falls back to
``pin.integrate`` row by row: correct, but Python per trajectory (``ManifoldIntegrator.batched``
says which path a model takes).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..joints import ANGLE_JOINTS, SCALAR_JOINTS

_SCALAR = SCALAR_JOINTS | {"JointModelTranslation"}


def _hat_apply(w, x):
    """w x x for rows (B, 3)."""
    return np.cross(w, x)


def _so3_coeffs(theta):
    """(sin(th/2)/th, (1 - cos th)/th^2, (th - sin th)/th^3), stable at th -> 0 (Taylor below 0.1)."""
    half = theta / 2
    a = 0.5 * np.sinc(half / np.pi)                     # sin(th/2) / th
    b = 0.5 * np.sinc(half / np.pi) ** 2                # (1 - cos th) / th^2 = 2 sin^2(th/2) / th^2
    small = theta < 0.1
    t2 = theta * theta
    with np.errstate(divide="ignore", invalid="ignore"):
        c_big = (theta - np.sin(theta)) / (t2 * theta)
    # (th - sin th)/th^3 = sum_k (-1)^k th^2k / (2k+3)!; truncation < 2e-20 at th = 0.1
    c_small = 1 / 6 - t2 / 120 * (1 - t2 / 42 * (1 - t2 / 72 * (1 - t2 / 110)))
    c = np.where(small, c_small, c_big)
    return a, b, c


def _quat_mul(q0, q1):
    """Hamilton product of rows (x, y, z, w)."""
    x0, y0, z0, w0 = q0[:, 0], q0[:, 1], q0[:, 2], q0[:, 3]
    x1, y1, z1, w1 = q1[:, 0], q1[:, 1], q1[:, 2], q1[:, 3]
    return np.stack([w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
                     w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
                     w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
                     w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1], axis=1)


def _quat_rotate(q, x):
    """R(q) x for unit quaternions q (x, y, z, w) and vectors x, rows."""
    u, w = q[:, :3], q[:, 3:4]
    t = 2 * np.cross(u, x)
    return x + w * t + np.cross(u, t)


def _quat_step(q0, omega, keep_hemisphere):
    """(q0 * exp(omega), b, c), renormalised to first order as Pinocchio does; keep_hemisphere: flip
    the sign so that q.q0 >= 0 (Pinocchio's free-flyer does, its spherical joint does not)."""
    theta = np.sqrt(np.sum(omega * omega, axis=1))
    a, b, c = _so3_coeffs(theta)
    dq = np.concatenate([omega * a[:, None], np.cos(theta / 2)[:, None]], axis=1)
    q1 = _quat_mul(q0, dq)
    if keep_hemisphere:
        q1 = np.where(np.sum(q1 * q0, axis=1)[:, None] < 0, -q1, q1)
    q1 *= ((3 - np.sum(q1 * q1, axis=1)) / 2)[:, None]
    return q1, b, c


def _as_slice(idx):
    """A slice when the indices are an arithmetic progression (views instead of gathers), else an array."""
    idx = list(idx)
    if len(idx) == 1:
        return slice(idx[0], idx[0] + 1)
    if len(idx) > 1:
        step = idx[1] - idx[0]
        if step > 0 and all(b - a == step for a, b in zip(idx, idx[1:])):
            return slice(idx[0], idx[-1] + 1, step)
    return np.array(idx, dtype=int)


class ManifoldIntegrator:
    """integrate(Q (B, nq), D (B, nv)) -> (B, nq), the batched pin.integrate of one model."""

    def __init__(self, model: pin.Model):
        self.model = model
        self.nq, self.nv = model.nq, model.nv
        self.vector_space = True
        scalar_q, scalar_v, self.angles, self.planars, self.sphericals, self.free_flyers = [], [], [], [], [], []
        self.batched = True
        for j in model.joints[1:]:
            kind = j.shortname()
            if kind in _SCALAR:
                scalar_q += range(j.idx_q, j.idx_q + j.nq)
                scalar_v += range(j.idx_v, j.idx_v + j.nv)
                continue
            self.vector_space = False
            if kind in ANGLE_JOINTS:
                self.angles.append((j.idx_q, j.idx_v))
            elif kind == "JointModelPlanar":
                self.planars.append((j.idx_q, j.idx_v))
            elif kind == "JointModelSpherical":
                self.sphericals.append((j.idx_q, j.idx_v))
            elif kind == "JointModelFreeFlyer":
                self.free_flyers.append((j.idx_q, j.idx_v))
            else:
                self.batched = False
        if self.angles:
            self.angle_q = _as_slice([iq for iq, _ in self.angles])
            self.angle_s = _as_slice([iq + 1 for iq, _ in self.angles])
            self.angle_v = _as_slice([iv for _, iv in self.angles])
        self.scalar_q, self.scalar_v = _as_slice(scalar_q), _as_slice(scalar_v)
        self.has_scalar = bool(scalar_q)

    def __call__(self, Q: np.ndarray, D: np.ndarray) -> np.ndarray:
        if self.vector_space:
            return Q + D
        if not self.batched:
            return np.array([pin.integrate(self.model, q, d) for q, d in zip(Q, D)]).reshape(Q.shape)
        out = np.empty_like(Q)
        if self.has_scalar:
            out[:, self.scalar_q] = Q[:, self.scalar_q] + D[:, self.scalar_v]
        if self.angles:
            ca, sa = Q[:, self.angle_q], Q[:, self.angle_s]
            w = D[:, self.angle_v]
            cw, sw = np.cos(w), np.sin(w)
            c1, s1 = ca * cw - sa * sw, sa * cw + ca * sw
            k = (3 - (c1 * c1 + s1 * s1)) / 2
            out[:, self.angle_q], out[:, self.angle_s] = c1 * k, s1 * k
        for iq, iv in self.planars:
            c0, s0 = Q[:, iq + 2], Q[:, iq + 3]
            vx, vy, w = D[:, iv], D[:, iv + 1], D[:, iv + 2]
            half = w / 2
            sinc_w = np.sinc(w / np.pi)                          # sin w / w
            cosc_w = half * np.sinc(half / np.pi) ** 2           # (1 - cos w) / w
            tx, ty = sinc_w * vx - cosc_w * vy, cosc_w * vx + sinc_w * vy
            out[:, iq] = Q[:, iq] + c0 * tx - s0 * ty
            out[:, iq + 1] = Q[:, iq + 1] + s0 * tx + c0 * ty
            cw, sw = np.cos(w), np.sin(w)
            c1, s1 = c0 * cw - s0 * sw, s0 * cw + c0 * sw
            k = (3 - (c1 * c1 + s1 * s1)) / 2
            out[:, iq + 2], out[:, iq + 3] = c1 * k, s1 * k
        for iq, iv in self.sphericals:
            out[:, iq:iq + 4] = _quat_step(Q[:, iq:iq + 4], D[:, iv:iv + 3], False)[0]
        for iq, iv in self.free_flyers:
            q0 = Q[:, iq + 3:iq + 7]
            lin, omega = D[:, iv:iv + 3], D[:, iv + 3:iv + 6]
            q1, b, c = _quat_step(q0, omega, True)
            wxl = _hat_apply(omega, lin)
            t = lin + b[:, None] * wxl + c[:, None] * _hat_apply(omega, wxl)   # V(omega) v, in the body frame
            out[:, iq:iq + 3] = Q[:, iq:iq + 3] + _quat_rotate(q0, t)
            out[:, iq + 3:iq + 7] = q1
        return out
