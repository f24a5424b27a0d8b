"""Independent power of each force element, for the energy-balance checks of the tests.

Written from each element's declared law (its docstring: the constants k, c, mu, ... it holds), with
the kinematics from Pinocchio called here (frame placements and frame velocities,
``pin.getFrameVelocity``), not from the element's own code: a dropped damper, a lost factor or a
flipped friction direction in lagrangian_zoo/forces/ then shows in |E - E0 - W| with W from here.

``element_terms(model, data, element, q, v, t) -> (Q, P)``: Q the element's generalised force
(nv,) (by J^T f with Jacobians computed here; None where not needed: see ``Q_KNOWN``) and P its
non-conservative power [W] (the power it feeds into the mechanical energy E, which holds the
element's stored energy when it has one). ``pin.forwardKinematics(model, data, q, v)`` and
``pin.updateFramePlacements`` must be current (``kinematics``).
An element type without a law here fails the check: add its law when adding an element.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

WORLD = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def kinematics(model, data, q, v):
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)


def _fid(model, name):
    assert model.existFrame(name), name
    return model.getFrameId(name)


def _vel(model, data, name):
    """(origin position, rotation, origin linear velocity, angular velocity), world axes."""
    fid = _fid(model, name)
    M = data.oMf[fid]
    nu = pin.getFrameVelocity(model, data, fid, WORLD)
    return M.translation.copy(), M.rotation.copy(), nu.linear.copy(), nu.angular.copy()


def _jac(model, data, name):
    return np.reshape(pin.getFrameJacobian(model, data, _fid(model, name), WORLD), (6, model.nv))


def _joint(model, name):
    j = model.joints[model.getJointId(name)]
    return j.idx_q, j.idx_v


def _bushing(model, data, e, q, v, t):
    """Damper power -Delta'^T C Delta' - r'^T C_rot r', Delta = R_a^T (p_b - p_a) differentiated by
    the product rule with frame velocities; r' from the relative angular velocity through Jlog3."""
    pa, Ra, va, wa = _vel(model, data, e.frame_a)
    pb, Rb, vb, wb = _vel(model, data, e.frame_b)
    d = pb - pa
    # d/dt (R_a^T d) = R_a^T (d' - w_a x d)
    ddelta = Ra.T @ (vb - va - np.cross(wa, d))
    P = -float(ddelta @ (np.asarray(e.c, float) * ddelta))
    c_rot = np.asarray(e.c_rot, float)
    if np.any(c_rot):
        Rrel = Ra.T @ Rb
        dr = pin.Jlog3(Rrel) @ (Rb.T @ (wb - wa))
        P -= float(dr @ (c_rot * dr))
    return None, P


def _end_stop(model, data, e, q, v, t):
    """Unilateral: f = max(k d - c x', 0) below lower (d = lower - x), -max(k d + c x', 0) above
    upper (d = x - upper); the stored part is the spring k d; the rest (damper, clipping) is power."""
    iq, iv = _joint(model, e.joint)
    lo = model.lowerPositionLimit[iq] if e.lower is None else e.lower
    hi = model.upperPositionLimit[iq] if e.upper is None else e.upper
    x, xd = q[iq], v[iv]
    f = spring = 0.0
    if x < lo:
        spring = e.k * (lo - x)
        f = max(spring - e.c * xd, 0.0)
    elif x > hi:
        spring = -e.k * (x - hi)
        f = -max(e.k * (x - hi) + e.c * xd, 0.0)
    Q = np.zeros(model.nv)
    Q[iv] = f
    return Q, (f - spring) * xd


def _ground_contact(model, data, e, q, v, t):
    """F_n = max(0, k d - c min(1, d/d_c) z'), F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_eps^2) at the
    frame's origin (d = height - z); the stored part is the vertical spring k d."""
    p, _, vel, _ = _vel(model, data, e.frame)
    depth = e.height - p[2]
    if depth <= 0:
        return np.zeros(model.nv), 0.0
    fn = max(0.0, e.k * depth - e.c * min(1.0, depth / e.d_c) * vel[2])
    vt = vel[:2]
    ft = -e.mu * fn * vt / np.sqrt(vt @ vt + e.v_eps ** 2)
    f = np.array([ft[0], ft[1], fn])
    Q = _jac(model, data, e.frame)[:3].T @ f
    return Q, float(f @ vel) - e.k * depth * vel[2]


def _joint_spring(model, data, e, q, v, t):
    """tau = -k (theta - theta0) - c theta'; the damper's power -c theta'^2."""
    iq, iv = _joint(model, e.joint)
    jm = model.joints[model.getJointId(e.joint)]
    theta = np.arctan2(q[iq + 1], q[iq]) if jm.nq == 2 else q[iq]
    Q = np.zeros(model.nv)
    Q[iv] = -e.k * (theta - e.theta0) - e.c * v[iv]
    return Q, -e.c * v[iv] ** 2


def _relative_friction(model, data, e, q, v, t):
    """Bearing friction on w = v_joint - v_reference: tau = -b w - mu tanh(w / v_eps), +tau on the
    joint and -tau on the reference (action and reaction); all its power tau w is dissipated."""
    _, iv = _joint(model, e.joint)
    _, ir = _joint(model, e.reference)
    w = v[iv] - v[ir]
    v_eps = e.v_eps if e.v_eps is not None else 1e-3
    tau = -e.b * w - e.mu * np.tanh(w / v_eps)
    Q = np.zeros(model.nv)
    Q[iv], Q[ir] = tau, -tau
    return Q, tau * w


def _spring_damper(model, data, e, q, v, t):
    """Tension k (l - l0) + c l' along the line a-b; the damper's power -c l'^2."""
    pa, _, va, _ = _vel(model, data, e.frame_a)
    pb, _, vb, _ = _vel(model, data, e.frame_b)
    u = (pb - pa) / np.linalg.norm(pb - pa)
    ldot = float(u @ (vb - va))
    tension = e.k * (np.linalg.norm(pb - pa) - e.l0) + e.c * ldot
    Q = -(_jac(model, data, e.frame_b)[:3] - _jac(model, data, e.frame_a)[:3]).T @ (tension * u)
    return Q, -e.c * ldot ** 2


def _external_force(model, data, e, q, v, t):
    """All its work is external: f . v_frame (+ torque . omega for a wrench)."""
    _, _, vel, w = _vel(model, data, e.frame)
    f = np.asarray(e.fn(t, q, v), dtype=float)
    J = _jac(model, data, e.frame)
    Q = J[:3].T @ f[:3] + (J[3:].T @ f[3:] if f.size == 6 else 0.0)
    return Q, float(f[:3] @ vel) + (float(f[3:] @ w) if f.size == 6 else 0.0)


def _torque_pulse(model, data, e, q, v, t):
    """torque on the joint for start <= t < start + duration."""
    _, iv = _joint(model, e.joint)
    tau = e.torque if e.start <= t < e.start + e.duration else 0.0
    Q = np.zeros(model.nv)
    Q[iv] = tau
    return Q, tau * v[iv]


def _frame_push(model, data, e, q, v, t):
    """force (world axes) at the frame's origin for start <= t < start + duration."""
    on = e.start <= t < e.start + e.duration
    f = e.force if on else np.zeros(3)
    _, _, vel, _ = _vel(model, data, e.frame)
    return _jac(model, data, e.frame)[:3].T @ f, float(f @ vel)


def _wheel_rail(model, data, e, q, v, t):
    """Kalker's linear creep forces -f11 xi_x, -f22 xi_y (xi = slip / V: the contact point's velocity,
    plus V, minus the rolling velocity V r / r0 along the wheelset heading, r = r0 + side lam (y - y0))
    and the normal spring kc (z_rail - z), stored on flat rails, external work on a profiled track."""
    p, R, vel, _ = _vel(model, data, e.frame)
    z_rail = 0.0 if e.track is None else float(e.track(p[0] + e.speed * t))
    f = np.array([0.0, 0.0, e.kc * (z_rail - p[2])])
    if e.speed > 0:
        r = e.r0 + e.side * e.conicity * (p[1] - e.y_nominal)
        slip = vel + np.array([e.speed, 0.0, 0.0]) - e.speed * r / e.r0 * R[:, 0]
        f[:2] = -np.array([e.f11, e.f22]) * slip[:2] / e.speed
    P = float(f @ vel) if e.track is not None else float(f[:2] @ vel[:2])
    return None, P


LAWS = {"Bushing": _bushing, "EndStop": _end_stop, "GroundContact": _ground_contact,
        "JointSpring": _joint_spring, "SpringDamper": _spring_damper, "ExternalForce": _external_force,
        "JointTorquePulse": _torque_pulse, "FramePush": _frame_push, "WheelRailContact": _wheel_rail,
        "RelativeJointFriction": _relative_friction}


def element_terms(model, data, element, q, v, t):
    kind = type(element).__name__
    assert kind in LAWS, f"no independent power law for force element {kind} in tests/_element_power.py"
    return LAWS[kind](model, data, element, q, v, t)
