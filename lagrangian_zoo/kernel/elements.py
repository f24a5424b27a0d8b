"""Plant components as data for the compiled kernel (``rk4_kernel.cpp``, ``parse_plan``).

Each force element, velocity constraint and prescribed motion is passed to C++ as one *item*:
its kind code, integer parameters (indices: structure, shared by the rows of a batch) and double
parameters (coefficients, frame placements: per row). The C++ side has one function per kind with
the same law as the Python class; nothing is written for one mechanism.

Adding a kind: one C++ function (``el_*`` in rk4_kernel.cpp, dispatched in ``elements``) and one
description here (a function registered in ``DESCRIBERS`` for a class of lagrangian_zoo.forces, or a
method ``kernel_item(model) -> (kind name, ints, doubles)`` on an element class defined elsewhere,
e.g. a mechanism's own element). A component with neither is refused by ``describe`` with the reason,
so the plant runs on the Python path and says so.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# the kernel's item kinds (enum ItemKind in rk4_kernel.cpp)
KINDS = {"joint_spring": 1, "spring_damper": 2, "end_stop": 3, "bushing": 4, "ground_contact": 5,
         "rail_contact": 6, "joint_pulse": 7, "frame_push": 8, "relative_friction": 9,
         "rolling_wheel": 101, "prescribed": 201}
# rail height profiles of "rail_contact" (rail_height in rk4_kernel.cpp)
PROFILES = {None: 0, "raised_cosine": 1}


class NotCompiled(Exception):
    """A component the compiled kernel lacks: the reason (one line)."""


@dataclass
class Description:
    """The item table of one plant: ints (structure, int32) and par (doubles), and whether it has
    prescribed coordinates (their values are tabulated per step by ``prescribed_table``)."""
    ints: np.ndarray
    par: np.ndarray
    prescribed: bool = False


def frame_item(model, fid: int) -> tuple[int, list]:
    """(parent joint, its 12 placement numbers: rotation row-major, translation) of a frame."""
    f = model.frames[fid]
    M = f.placement
    return int(f.parentJoint), [*np.asarray(M.rotation).ravel(), *np.asarray(M.translation)]


def _joint_spring(e, model):
    return "joint_spring", [e._iq, e._iv, int(e._angle)], [e.k, e.c, e.theta0]


def _spring_damper(e, model):
    ja, pa = frame_item(model, e._a)
    jb, pb = frame_item(model, e._b)
    return "spring_damper", [ja, jb], [e.k, e.c, e.l0, *pa, *pb]


def _end_stop(e, model):
    return "end_stop", [e._iq, e._iv], [e.k, e.c, e._lo, e._hi]


def _bushing(e, model):
    ja, pa = frame_item(model, e._a)
    jb, pb = frame_item(model, e._b)
    return "bushing", [ja, jb, int(e._rot)], [*e._K, *e._C, *e._Kr, *e._Cr, *pa, *pb]


def _ground_contact(e, model):
    j, p = frame_item(model, e._f)
    return "ground_contact", [j], [e.k, e.c, e.mu, e.v_eps, e.height, e.d_c, *p]


def _joint_pulse(e, model):
    return "joint_pulse", [e._iv], [e.torque, e.start, e.duration]


def _frame_push(e, model):
    j, p = frame_item(model, e._f)
    return "frame_push", [j], [*e.force, e.start, e.duration, *p]


def _relative_friction(e, model):
    return "relative_friction", [e._iv, e._ir], [e.b, e.mu, e.v_eps]


def _rolling_wheel(c, model):
    return "rolling_wheel", [int(c.joint_id), int(c.rows)], [c.radius, *c.n, *c.axis_local, *np.ravel(c.T)]


def _describers():
    from ..constraints import RollingWheel
    from ..control.disturbance import FramePush, JointTorquePulse
    from ..forces import Bushing, EndStop, GroundContact, JointSpring, RelativeJointFriction, SpringDamper
    return {JointSpring: _joint_spring, SpringDamper: _spring_damper, EndStop: _end_stop, Bushing: _bushing,
            GroundContact: _ground_contact, JointTorquePulse: _joint_pulse, FramePush: _frame_push,
            RollingWheel: _rolling_wheel, RelativeJointFriction: _relative_friction}


DESCRIBERS: dict = {}


def _item(component, model):
    if not DESCRIBERS:
        DESCRIBERS.update(_describers())
    fn = DESCRIBERS.get(type(component))
    if fn is not None:
        return fn(component, model)
    own = getattr(component, "kernel_item", None)
    if own is not None:
        return own(model)          # raises NotCompiled when this instance cannot be described
    what = type(component).__name__
    if what == "ExternalForce":
        raise NotCompiled("an ExternalForce (its force is a Python function of t, q, v)")
    raise NotCompiled(f"a {what} (no compiled description)")


def describe(plant) -> Description:
    """The item table of a plant's force elements, velocity constraints and prescribed motion.
    Raises NotCompiled with the reason for a component the kernel lacks."""
    ints, par = [0], []
    items = [_item(e, plant.model) for e in plant.elements] + [_item(c, plant.model) for c in plant.constraints]
    pm = plant.prescribed
    if pm is not None:
        items.append(("prescribed", [len(pm.idx_q), len(pm.idx_v), *map(int, pm.idx_q), *map(int, pm.idx_v)], []))
    for kind, I, D in items:
        ints += [KINDS[kind], len(I), len(D), *map(int, I)]
        par += [float(x) for x in D]
    ints[0] = len(items)
    return Description(np.array(ints, dtype=np.int32), np.array(par, dtype=float), pm is not None)


def reason(plant) -> str | None:
    """None when every component of the plant has a compiled description, else why not."""
    try:
        describe(plant)
    except NotCompiled as exc:
        return str(exc)
    return None


def prescribed_table(plant, ts, hs) -> np.ndarray:
    """(nsteps, 3, nq_b + 2 nv_b): the prescribed (q_b, v_b, a_b) at each RK4 step's stage times t,
    t + h/2 and the float below t + h (where simulate's Python loop evaluates them). motion(t) is a
    Python function: it is called here, three times per step, before the kernel runs the steps."""
    pm = plant.prescribed
    out = np.empty((len(ts), 3, len(pm.idx_q) + 2 * len(pm.idx_v)))
    for s, (t, h) in enumerate(zip(ts, hs)):
        for j, tj in enumerate((t, t + h / 2, np.nextafter(t + h, t))):
            out[s, j] = np.concatenate(pm.motion(tj))
    return out
