"""walking_leg's scenarios: passive (free-floating tumble), stance (foot planted, loaded through the
sprung foot), swing (the foot tracks a swing path while the body accelerates and turns)."""
from __future__ import annotations

import math

import numpy as np

from ...errors import ZooError
from ...forces import GroundContact
from ...spec import Scenario
from .control import control_period, ik_reference, stance_controller
from .kinematics import Branch, body_relative_target, foot_position, ik_closed_form, ik_free_foot, loaded_posture
from .model import CONTACT, FOOT_FRAME, base_motion

# stance posture (rad): thigh up and out, shank down, the foot inclined 0.6 rad from the vertical
# with the spring at its rest angle (q4 = q40): the ground force then has a lever about the ankle
STANCE_POSTURE = (0.0, 2.0, -2.6)


def _stance_geometry(prm):
    """STANCE_POSTURE with the foot spring at rest: (its foot angle n_d3, its IK branch, the body COM's
    height above the ground with the foot just touching [m], the foothold in E [m] on the ground)."""
    qleg = np.array([*STANCE_POSTURE, prm["q40"]])
    X = foot_position(prm, qleg)
    n = math.cos(qleg[1:].sum())
    branch = Branch(shoulder=1 if X[1] * math.cos(qleg[0]) - X[0] * math.sin(qleg[0]) >= 0 else -1,
                    knee=int(np.sign(math.sin(qleg[2]))) or 1, foot=int(np.sign(math.sin(qleg[1:].sum()))) or 1)
    height = X[2] + prm["X03"]          # body COM above the ground when the foot just touches
    R0_end = np.array([0.0, 0.0, -height])
    foothold = R0_end + np.array([prm["X01"], prm["X02"], prm["X03"]]) + X
    foothold[2] = 0.0
    return n, branch, height, foothold


def stance(mech, load_fraction: float = 0.25, drop: float = 0.03, kp: float = 20.0, kd: float = 0.3,
           t_final: float = 0.7, dt: float = 5e-5, rate: float = 1000.0) -> Scenario:
    """The body, prescribed, descends `drop` [m] in 0.3 s and plants the foot at an IK foothold; the leg
    (PD + gravity compensation, kp [N m/rad], kd [N m s/rad]) then presses with a feedforward -J^T F_des
    ramped in over 0.35-0.55 s, F_des = the leg's weight + `load_fraction` of the body's (Solo stands on
    four legs: 0.25), carried through the sprung foot (compliant ground contact with friction cone).
    rate: control rate [Hz] (zero-order hold; 1 kHz, the usual torque-loop rate of legged robots)."""
    from ...inputs import ZeroOrderHold
    prm = mech.params
    if not (0 <= load_fraction <= 1 and drop > 0):
        raise ZooError(f"stance: load_fraction {load_fraction!r} must be in [0, 1] and drop {drop!r} m > 0")
    n, branch, height, foothold = _stance_geometry(prm)

    from ...control.references import min_jerk_step   # here: importing the registry stays free of scipy

    def body(t):
        s, sd, sdd = min_jerk_step(t, 0.0, 0.3)
        return (np.array([0.0, 0.0, -height - drop * (1 - s), 0.0, 0.0, 0.0]),
                np.array([0.0, 0.0, drop * sd, 0, 0, 0]), np.array([0.0, 0.0, drop * sdd, 0, 0, 0]))

    p_end = body(1.0)[0]
    q_free = ik_closed_form(prm, body_relative_target(prm, p_end, foothold), n, branch)
    leg_mass = sum(prm[f"m{i}"] for i in (1, 2, 3, 4))
    F_des = (leg_mass + load_fraction * prm["m0"]) * prm["g"]
    # the PD setpoint moves from the free posture (foot touching, spring at rest) to the loaded one
    # (spring deflected, foot pressed in) as the load comes on, so that the joints end on target
    q_load = loaded_posture(mech, p_end, foothold, [0.0, 0.0, -F_des], q_free, branch)
    ctrl = stance_controller(mech, q_free, q_load, F_des, kp, kd)
    p0 = np.concatenate([body(0.0)[0], q_free])
    sc = Scenario("stance", stance.__doc__, p0=p0.tolist(), pd0=[0.0] * 10, t_final=t_final, dt=dt,
                  inputs=ZeroOrderHold(ctrl, control_period(rate)), elements=(GroundContact(FOOT_FRAME, **CONTACT),),
                  prescribed=base_motion(mech, body),
                  extras={"foothold": foothold, "foot_angle": n, "supported_force": F_des, "branch": str(branch),
                          "q_free": q_free, "q_loaded": q_load})
    return sc


def swing(mech, duration: float = 0.6, step: float = 0.12, lift: float = 0.05, accel: float = 1.0,
          yaw: float = 0.3, roll: float = 0.1, kp: float = 20.0, kd: float = 0.3,
          dt: float = 1e-3, rate: float = 1000.0) -> Scenario:
    """Swing phase: the body (prescribed) accelerates forward at `accel` [m/s^2] and yaws/rolls
    (amplitudes `yaw`, `roll` [rad], one period over the swing) while the leg, by joint-space PD with
    gravity compensation (kp [N m/rad], kd [N m s/rad]), tracks the IK (eq. 43) of a swing path:
    the foot moves `step` [m] from behind to ahead of its mid point and lifts `lift` [m]
    (minimum-jerk in time, over `duration` [s]); the passive foot is held at its spring's rest angle,
    so n_d3 is the one that gives q4 = q40 (``ik_free_foot``). dt: RK4 step [s]; rate: control
    rate [Hz] (zero-order hold)."""
    from ...control import JointPD
    prm = mech.params
    branch = Branch()
    mid = np.array([0.0, 0.12, 0.28])
    w = 2 * math.pi / duration

    from ...control.references import min_jerk_step

    def target(t):
        s = min_jerk_step(t, 0.0, duration)[0]
        return mid + np.array([step * (s - 0.5), 0.0, -lift * math.sin(math.pi * s)])

    def body(t):
        return (np.array([0.5 * accel * t * t, 0.0, -0.6, roll * math.sin(w * t), 0.0, yaw * math.sin(w * t)]),
                np.array([accel * t, 0.0, 0.0, roll * w * math.cos(w * t), 0.0, yaw * w * math.cos(w * t)]),
                np.array([accel, 0.0, 0.0, -roll * w * w * math.sin(w * t), 0.0, -yaw * w * w * math.sin(w * t)]))

    ref = ik_reference(prm, target, branch, duration)
    ctrl = JointPD(mech, ref, kp=kp, kd=kd)
    q0 = ik_free_foot(prm, target(0.0), branch)
    p0 = np.concatenate([body(0.0)[0], q0])
    pd0 = np.concatenate([body(0.0)[1], np.zeros(4)])
    from ...inputs import ZeroOrderHold
    sc = Scenario("swing", swing.__doc__, p0=p0.tolist(), pd0=pd0.tolist(), t_final=duration, dt=dt,
                  inputs=ZeroOrderHold(ctrl, control_period(rate)), prescribed=base_motion(mech, body),
                  extras={"target": target, "reference": ref})
    return sc


def passive(mech) -> Scenario:
    """Free-floating in zero gravity, no contact, no damping; released tumbling (body rates ~1 rad/s,
    joint rates ~2 rad/s): momentum about the COM and energy are conserved. RK4 step 5e-5 s: the
    7 g foot on its spring is a fast mode (energy drift 1.3e-7 in 0.2 s; 0.22 at 1 ms)."""
    p0 = [0.0, 0.0, -0.5, 0.1, -0.05, 0.2, 0.3, 1.2, -1.5, 0.3]
    pd0 = [0.2, -0.1, 0.3, 0.8, -0.6, 1.0, 1.5, -2.0, 2.5, -3.0]
    return Scenario("passive", passive.__doc__, p0=p0, pd0=pd0, t_final=2.0, dt=5e-5, friction=False,
                    params={"g": 0.0})
