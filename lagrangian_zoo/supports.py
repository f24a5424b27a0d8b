"""What the root joint of a mechanism must supply, and whether its declared supports can supply it.

A planar or free-flyer root is a modelling device: in the world, a wheeled robot is held only by
the floor at its wheel contacts, a walking leg only by what it touches. A model whose root joint
must supply a wrench that no real support can (a "sky-hook": e.g. a motor whose stator sits on a
platform the planar root keeps level) is not physically realisable.

The check (``root_wrench``), at a state (q, v) and input u of the mechanism:
  1. a = the mechanism's own acceleration (``Plant.acceleration``: constraints, friction, elements);
  2. the same motion on the mechanism with its root replaced by a free flyer (q, v, a mapped body by
     body: the root body's placement, spatial velocity and acceleration, the other joints as they are);
  3. r = RNEA(q, v, a) - (B u + friction + elements) on that model: the generalised force the
     surroundings must apply (nv_ff,). Its root rows are the wrench on the root body.
  4. r must be J_s^T f for forces f at the declared supports (``SPEC.supports``: e.g. a point force
     at each wheel's contact with the floor); least squares, and the residual r - J_s^T f is the
     part no support supplies. Its root rows are reported as the wrench needed from outside
     (force [N], moment [N m] about the root frame's origin, world axes).
Unilateral and friction-cone limits of the supports are not checked (representability only).
A fixed base (``root_joint`` None) is exempt: the mechanism is bolted to the world by design.
A free-flyer root with no prescribed motion has no constrained direction, so r's root rows vanish
by the equations of motion (the check then confirms it).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .errors import ModelError, unknown

RESIDUAL_TOL = 1e-9   # |residual| allowed, relative to max(1, |r|): round-off of RNEA and lstsq is ~1e-14


@dataclass(frozen=True)
class WheelContact:
    """A wheel of radius ``radius`` [m] on the floor (normal +z): a force of any direction at the
    wheel's material point in contact (the rim point nearest the floor)."""
    joint: str
    radius: float
    name: str = ""

    def jacobian(self, model, data, q) -> np.ndarray:
        """(3 x nv): linear velocity (world axes) of the contact point; J^T f is the force's work."""
        from .constraints import RollingWheel
        return RollingWheel(self.joint, self.radius).bind(model).contact_jacobian(model, data, q)[:3]

    def label(self) -> str:
        return self.name or f"contact of {self.joint}"


@dataclass(frozen=True)
class PointContact:
    """A force of any direction at the origin of Pinocchio frame ``frame`` (e.g. a foot on the ground)."""
    frame: str
    name: str = ""

    def jacobian(self, model, data, q) -> np.ndarray:
        if not model.existFrame(self.frame):
            raise unknown("frame (of a PointContact support)", self.frame, [f.name for f in model.frames])
        fid = model.getFrameId(self.frame)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        return pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]

    def label(self) -> str:
        return self.name or f"point {self.frame}"


@dataclass
class RootWrench:
    """Result of ``root_wrench``: the wrench the surroundings must apply to the root body and the
    part of it no declared support supplies (world axes, about the root frame's origin)."""
    required_force: np.ndarray       # [N]
    required_moment: np.ndarray      # [N m]
    residual_force: np.ndarray       # [N]   not representable by the supports
    residual_moment: np.ndarray      # [N m]
    residual_joints: np.ndarray      # rows of the other joints (should vanish: the motion's own equations)
    support_forces: np.ndarray       # (n_supports, 3) world axes [N], least squares
    supports: tuple

    @property
    def residual(self) -> float:
        """Largest entry of the unrepresentable wrench [N or N m]."""
        return float(max(np.abs(self.residual_force).max(), np.abs(self.residual_moment).max(),
                         np.abs(self.residual_joints).max(initial=0.0)))

    def scale(self) -> float:
        return float(max(1.0, np.abs(self.required_force).max(), np.abs(self.required_moment).max()))

    def representable(self, tol: float = RESIDUAL_TOL) -> bool:
        return self.residual <= tol * self.scale()

    def describe(self) -> str:
        """One line naming what is missing, e.g. 'moment (0, 0.2, 0) N m about the root origin'."""
        f, m = self.residual_force, self.residual_moment
        if self.representable():
            return f"representable by {', '.join(self.supports) or 'no support'} (residual {self.residual:.1e})"
        return (f"the root joint must supply force ({f[0]:.4g}, {f[1]:.4g}, {f[2]:.4g}) N and moment "
                f"({m[0]:.4g}, {m[1]:.4g}, {m[2]:.4g}) N m (world axes, about the root origin) that "
                f"{', '.join(self.supports) or 'no support'} cannot supply")


_FF: dict = {}


# revolute and continuous joints, and their axes in the joint frame (the *Unaligned ones carry theirs)
_AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0),
         "JointModelRUBX": (1.0, 0.0, 0.0), "JointModelRUBY": (0.0, 1.0, 0.0), "JointModelRUBZ": (0.0, 0.0, 1.0),
         "JointModelRevoluteUnaligned": None, "JointModelRevoluteUnboundedUnaligned": None}


def _armature_as_rotors(model) -> None:
    """Book each revolute joint's armature A as a rotor on the joint's child body (inertia A about the
    joint axis, no mass), in place. Armature alone is inertia in joint space only: it carries no
    momentum, so the root rows of RNEA would miss the rotor's rate of angular momentum A q'' and
    report it as a wrench from outside. A rotor turning with the child (``MechanismSpec.armature``)
    has the same joint-space inertia while the parent does not rotate about the axis, and also its
    momentum. Prismatic joints keep their armature."""
    for j in range(2, model.njoints):
        joint = model.joints[j]
        kind = joint.shortname()
        if kind not in _AXES or model.armature[joint.idx_v] == 0.0:
            continue
        axis = np.asarray(_AXES[kind] or joint.extract().axis, dtype=float)
        A = float(model.armature[joint.idx_v])
        model.inertias[j] = model.inertias[j] + pin.Inertia(0.0, np.zeros(3), A * np.outer(axis, axis))
        model.armature[joint.idx_v] = 0.0


def _free_flyer_plant(mech, friction: bool):
    """(Plant on the mechanism with a free-flyer root, its supports): same URDF, same elements."""
    from .mechanism import build_model
    from .plant import Plant
    key = (id(mech), friction)
    if key in _FF and _FF[key][0] is mech:
        return _FF[key][1:]
    if len(_FF) > 16:
        _FF.clear()
    if mech.spec.root_joint == "free_flyer":
        model = pin.Model(mech.model)
    else:
        model = build_model(mech.urdf, "free_flyer", mech.name)
        model.gravity = pin.Motion(mech.model.gravity)
    nroot, nroot_ff = mech.model.joints[1].nv, model.joints[1].nv
    model.armature = np.concatenate([np.zeros(nroot_ff), np.asarray(mech.model.armature)[nroot:]])
    _armature_as_rotors(model)
    B = mech.input_matrix()
    if np.abs(B[:nroot]).max(initial=0.0) > 0:
        raise ModelError(f"{mech.name}: an input acts on the root joint (B rows {list(range(nroot))}); a root "
                         f"joint is not an actuator")
    B_ff = np.vstack([np.zeros((nroot_ff, B.shape[1])), B[nroot:]])
    extras = mech.spec.plant_extras(mech) if mech.spec.plant_extras else {}
    plant = Plant(model, B=B_ff, friction=friction, elements=extras.get("elements", ()),
                  **getattr(mech.spec, "plant_options", {}))
    supports = tuple(mech.spec.supports(mech)) if mech.spec.supports else ()
    _FF[key] = (mech, plant, supports)
    return plant, supports


def to_free_flyer(mech, q, v, a, model_ff):
    """(q, v, a) of the free-flyer model for the same motion: the root body's placement, spatial
    velocity and acceleration (its own frame) from Pinocchio's kinematics; the other joints as given."""
    model, data = mech.model, mech.model.createData()
    if model.names[1] != model_ff.names[1]:
        raise ModelError(f"{mech.name}: root joint {model.names[1]!r} is not the first joint")
    pin.forwardKinematics(model, data, q, v, a)
    j, jf = model.joints[1], model_ff.joints[1]
    q_ff = np.concatenate([pin.SE3ToXYZQUAT(data.oMi[1]), q[j.nq:]])
    v_ff = np.concatenate([data.v[1].vector, v[j.nv:]])
    a_ff = np.concatenate([data.a[1].vector, a[j.nv:]])
    assert jf.nq == 7 and jf.nv == 6
    return q_ff, v_ff, a_ff


def root_wrench(mech, q, v, u, t: float = 0.0, friction: bool = True) -> RootWrench:
    """The wrench the root joint must supply at (q, v, u) and its part no declared support supplies
    (see the module docstring). ModelError for a fixed base (nothing to check)."""
    if mech.spec.root_joint is None:
        raise ModelError(f"{mech.name} has a fixed base: its root wrench is the foundation's by design")
    plant = mech.plant(friction=friction)
    a = plant.acceleration(q, v, u, t)
    ff, supports = _free_flyer_plant(mech, friction)
    q_ff, v_ff, a_ff = to_free_flyer(mech, q, v, a, ff.model)
    u = np.asarray(u, dtype=float)
    tau = pin.rnea(ff.model, ff.data, q_ff, v_ff, a_ff).copy()
    applied = ff.B @ u + ff.friction_force(v_ff) + ff.element_force(q_ff, v_ff, t)
    r = tau - applied
    data = ff.model.createData()
    if supports:
        Js = np.vstack([s.jacobian(ff.model, data, q_ff) for s in supports])
        f, *_ = np.linalg.lstsq(Js.T, r, rcond=None)
        res = r - Js.T @ f
    else:
        f, res = np.zeros(0), r
    R = pin.XYZQUATToSE3(q_ff[:7]).rotation   # local (root body) axes -> world axes

    def world(x):
        return R @ x[:3], R @ x[3:6]
    F, M = world(r)
    Fr, Mr = world(res)
    return RootWrench(required_force=F, required_moment=M, residual_force=Fr, residual_moment=Mr,
                      residual_joints=res[6:], support_forces=np.asarray(f).reshape(-1, 3),
                      supports=tuple(s.label() for s in supports))


def sample_states(mech, n: int = 4, seed: int = 0, input_scale: float = 1.0):
    """(q, v, u) samples for the check: the declared equilibria at rest and random admissible states
    (paper coordinates within +-0.5, velocities in the null space of the velocity constraints, inputs
    within +-input_scale), seeded."""
    rng = np.random.default_rng(seed)
    plant = mech.plant()
    out = []
    rests = [np.asarray(p, dtype=float) for p in mech.spec.equilibria.values()]
    npaper = len(mech.coordinates.names)
    for k in range(n):
        if k < len(rests):
            p = rests[k]
        else:
            base = rests[k % len(rests)] if rests else np.zeros(npaper)
            p = base + rng.uniform(-0.5, 0.5, npaper)
        q, _ = mech.to_model(p)
        if k < len(rests):
            v = np.zeros(plant.nv)
        else:
            v = rng.uniform(-1, 1, plant.nv)
            if plant.constraints:
                A = plant.constraint_matrix(q)
                _, s, Vt = np.linalg.svd(A)
                rank = int(np.sum(s > 1e-10 * s[0]))
                N = Vt[rank:].T
                v = N @ (N.T @ v)
        out.append((q, v, rng.uniform(-input_scale, input_scale, plant.nu)))
    return out
