"""walking_leg's controllers and their references: the stance controller (joint
PD with a force feedforward through the foot), the IK reference of a body-relative target path (cubic
spline of eq. 43, the swing's), and the control rate."""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ...errors import ZooError
from .kinematics import ik_free_foot
from .model import FOOT_FRAME


def ik_reference(params, target_fn, branch, t_end, samples=1201):
    """r(t), r'(t) of the actuated joints from eq. 43 (free foot at its rest angle) along a
    body-relative target X_d(t), t in [0, t_end]: the IK solved at ``samples`` times and
    interpolated by a cubic spline (r' its derivative; interpolation error ~(t_end/samples)^4 times the
    fourth derivative,
    below 1e-9 rad here), so that the controller does not iterate eq. 43 at every integrator stage."""
    from scipy.interpolate import CubicSpline
    ts = np.linspace(0.0, t_end, samples)
    Q = np.unwrap(np.array([ik_free_foot(params, target_fn(t), branch)[:3] for t in ts]), axis=0)
    spline = CubicSpline(ts, Q, axis=0)
    dspline = spline.derivative()

    def ref(t):
        t = min(max(t, 0.0), t_end)
        return spline(t), dspline(t)
    return ref


def control_period(rate):
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not (math.isfinite(rate) and rate > 0):
        raise ZooError(f"control rate {rate!r} Hz is not allowed; it must be a number > 0")
    return 1.0 / float(rate)


def stance_controller(mech, q_free, q_load, F_des, kp, kd, ramp=(0.35, 0.55)):
    """Joint PD with gravity compensation (``control.JointPD``, kp [N m/rad], kd [N m s/rad]) on the
    actuated joints, its setpoint moving from q_free (foot touching, spring at rest) to q_load (loaded)
    while a feedforward -J^T (0, 0, s F_des) presses the foot down, s the minimum-jerk 0 -> 1 over
    ``ramp`` [s] and J the foot tip's world-aligned Jacobian (Pinocchio's world, z up); F_des [N]."""
    from ...control import JointPD
    from ...control.references import min_jerk_step
    model = mech.model
    data = model.createData()
    fid = model.getFrameId(FOOT_FRAME)

    def reference(t):
        s, sd, _ = min_jerk_step(t, *ramp)
        return q_free[:3] + s * (q_load[:3] - q_free[:3]), sd * (q_load[:3] - q_free[:3])

    def feedforward(t, q, v):
        s = min_jerk_step(t, *ramp)[0]
        if s == 0.0:
            return np.zeros(3)
        pin.computeJointJacobians(model, data, q)
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, 6:9]
        return -J.T @ np.array([0.0, 0.0, s * F_des])

    return JointPD(mech, reference, kp=kp, kd=kd, feedforward=feedforward)
