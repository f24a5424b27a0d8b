"""What the MJCF writer reads of a URDF (links, joints, materials, the tree) and how it writes
numbers: at full precision (``repr`` of the float, so they round-trip exactly)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ModelError


def num(x) -> str:
    """A number at full precision (round-trips exactly), ints without a trailing .0."""
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)


def vec(v) -> str:
    return " ".join(num(x) for x in np.asarray(v, dtype=float).reshape(-1))


def floats(text, n, default) -> np.ndarray:
    if text is None:
        return np.array(default, dtype=float)
    vals = np.array([float(x) for x in text.split()])
    if vals.size != n:
        raise ModelError(f"URDF attribute {text!r}: expected {n} numbers")
    return vals


def origin(el) -> pin.SE3:
    o = el.find("origin") if el is not None else None
    xyz = floats(o.get("xyz") if o is not None else None, 3, [0, 0, 0])
    rpy = floats(o.get("rpy") if o is not None else None, 3, [0, 0, 0])
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)


def quat(R) -> np.ndarray:
    """MuJoCo's (w, x, y, z) of a rotation matrix."""
    x, y, z, w = pin.Quaternion(np.asarray(R)).normalized().coeffs()
    q = np.array([w, x, y, z])
    return -q if q[0] < 0 else q


def placement(attrs: dict, M: pin.SE3):
    """``pos`` and ``quat`` of ``M`` into ``attrs``, each only when it is not the identity's."""
    if np.any(M.translation != 0):
        attrs["pos"] = vec(M.translation)
    if not np.allclose(M.rotation, np.eye(3), rtol=0, atol=0):
        attrs["quat"] = vec(quat(M.rotation))


def joint_dynamics(joint) -> tuple[float, float]:
    """(damping, friction) of a URDF joint's ``<dynamics>``, 0 where absent."""
    dyn = joint.find("dynamics")
    if dyn is None:
        return 0.0, 0.0
    return float(dyn.get("damping", 0)), float(dyn.get("friction", 0))


def joint_axis(joint) -> np.ndarray:
    """A URDF joint's ``<axis xyz>`` (default x)."""
    ax = joint.find("axis")
    return floats(ax.get("xyz") if ax is not None else None, 3, [1, 0, 0])


@dataclass
class UrdfTree:
    """A URDF's elements by name: materials (name -> rgba text), links, joints, the joints under
    each link, and the one root link."""
    materials: dict
    links: dict
    joints: dict
    children: dict
    root: str


def read_urdf(mech) -> UrdfTree:
    """The tree of ``mech.urdf``; a ModelError if it does not parse or has not exactly one root link."""
    try:
        robot = ET.fromstring(mech.urdf)
    except ET.ParseError as exc:  # load() validated it; only a hand-made Mechanism gets here
        raise ModelError(f"URDF of {mech.name} does not parse: {exc}") from None
    materials = {}
    for m in robot.findall("material"):
        c = m.find("color")
        if c is not None:
            materials[m.get("name")] = c.get("rgba")
    links = {link.get("name"): link for link in robot.findall("link")}
    joints = {j.get("name"): j for j in robot.findall("joint")}
    children: dict[str, list] = {}
    child_of = set()
    for j in joints.values():
        children.setdefault(j.find("parent").get("link"), []).append(j)
        child_of.add(j.find("child").get("link"))
    roots = [name for name in links if name not in child_of]
    if len(roots) != 1:
        raise ModelError(f"URDF of {mech.name} has {len(roots)} root links ({roots}); MJCF export needs one")
    return UrdfTree(materials=materials, links=links, joints=joints, children=children, root=roots[0])


def input_limits(mech, urdf_joints: dict) -> list:
    """Per actuated joint: the limit |u_k| <= L_k [N m or N], or None (unlimited)."""
    control = mech.spec.extras.get("control", {}) or {}
    limits = control.get("input_limits")
    if limits is not None:
        limits = list(np.broadcast_to(np.asarray(limits, dtype=float), (len(mech.spec.actuated),)))
        return [float(x) for x in limits]
    out = []
    for j in mech.spec.actuated:
        lim = urdf_joints[j].find("limit")
        effort = float(lim.get("effort", 0)) if lim is not None else 0.0
        out.append(effort if effort > 0 else None)
    return out
