"""What a mechanism's MJCF carries of its force elements and constraints, and the notes on what it
leaves out (``MjcfExport.omitted``) or says differently (``MjcfExport.approximated``)."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from .urdf import joint_axis, joint_dynamics, num

ROOT = "root_joint"
PLANAR_Z = f"{ROOT}_z"            # added under a planar root when the mechanism stands on a floor


def declarations(spec) -> dict:
    return dict(spec.extras.get("mjcf", {}) or {})


def stands_on_floor(spec) -> bool:
    decl = declarations(spec)
    if "floor" in decl:
        return bool(decl["floor"])
    return spec.root_joint is not None


def _grouped(items: list[str]) -> list[str]:
    """Lines that differ only in their parenthesised names, as one line with a count and every name."""
    groups: dict[str, list] = {}
    for item in items:
        m = re.match(r"^(.*?) \((.*?)\)(:.*)?$", item)
        key = (m.group(1), m.group(3) or "") if m else (item, None)
        groups.setdefault(key, []).append((m.group(2) if m else None, item))
    out = []
    for (head, tail), members in groups.items():
        if len(members) == 1 or tail is None:
            out += [item for _, item in members]
        else:
            out.append(f"{len(members)} x {head} ({'; '.join(n for n, _ in members)}){tail}")
    return out


def _attribute_text(obj, name: str, before: str = "") -> str:
    """A docstring's ``name`` (after the word ``before``) in a description of ``obj``: its value
    when ``obj`` has that attribute ("radius ``radius``" -> "radius 0.04"); otherwise the name,
    once ("unit normal ``normal``" -> "unit normal", not "normal normal")."""
    value = getattr(obj, name, None)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{before}{num(value)}"
    if isinstance(value, np.ndarray) and value.ndim == 1 and value.size <= 6:
        return before + "(" + ", ".join(num(x) for x in value) + ")"
    if isinstance(value, str):
        return f"{before}'{value}'"
    return before.rstrip() if before.strip() == name else f"{before}{name}"


def _describe(obj) -> str:
    note = getattr(obj, "mjcf_note", None)
    if note:
        return str(note)
    what = [f"{k} {getattr(obj, k)!r}" for k in ("joint", "frame", "frame_a", "frame_b", "radius")
            if isinstance(getattr(obj, k, None), (str, float, int)) and not isinstance(getattr(obj, k), bool)]
    doc = " ".join(re.sub(r"(\b\w+\s+)?``(\w+)``", lambda m: _attribute_text(obj, m.group(2), m.group(1) or ""),
                          type(obj).__doc__ or "").split())
    doc = re.split(r"(?<=[a-z)])[.:;] ", doc)[0].rstrip(".")
    if len(doc) > 150:
        doc = doc[:147].rsplit(" ", 1)[0] + " ..."
    return f"{type(obj).__name__}" + (f" ({', '.join(what)})" if what else "") + (f": {doc}" if doc else "")


@dataclass
class Carried:
    """What of the spec's force elements and constraints the MJCF says, and what it leaves out."""
    tendons: list = field(default_factory=list)        # SpringDamper between two links -> spatial tendon
    joint_springs: dict = field(default_factory=dict)  # joint -> JointSpring -> joint stiffness
    sites: set = field(default_factory=set)            # links that carry a tendon's site
    wheels: dict = field(default_factory=dict)         # wheel link -> (joint, radius, axis in the joint frame)
    omitted: list = field(default_factory=list)


def carried(extras: dict, links: dict, joints: dict, on_floor: bool) -> Carried:
    """Sort ``extras`` (the spec's plant_extras: elements, constraints) into what MJCF says exactly
    and what it leaves out (named, with what stands in for it)."""
    from ..forces import JointSpring, SpringDamper
    out = Carried()
    for el in extras.get("elements", ()):
        if isinstance(el, SpringDamper) and el.frame_a in links and el.frame_b in links:
            out.tendons.append(el)
            out.sites.update((el.frame_a, el.frame_b))
        elif isinstance(el, JointSpring) and el.joint in joints and el.joint not in out.joint_springs:
            out.joint_springs[el.joint] = el
        else:
            note = ""
            joint = getattr(el, "joint", None)
            if isinstance(joint, str) and joint in joints and joints[joint].find("limit") is not None \
                    and joints[joint].get("type") in ("revolute", "prismatic"):
                note = f"; MuJoCo's joint range on {joint} (the URDF limits, a soft constraint) stands in for it"
            out.omitted.append(f"force element {_describe(el)}{note}")
    for c in extras.get("constraints", ()):
        joint, radius = getattr(c, "joint", None), getattr(c, "radius", None)
        if isinstance(joint, str) and joint in joints and isinstance(radius, (int, float)) and radius > 0:
            axis = getattr(c, "axis_local", None)
            if axis is None:
                axis = joint_axis(joints[joint])
            out.wheels[joints[joint].find("child").get("link")] = (joint, float(radius),
                                                                   np.asarray(axis, dtype=float))
        out.omitted.append(f"velocity constraint {_describe(c)}: MJCF has no velocity (nonholonomic) constraints"
                           + ("; here the floor contact's friction stands in for it" if on_floor else ""))
    out.omitted[:] = _grouped(out.omitted)
    return out


def approximations(mech, joints: dict, what: Carried, on_floor: bool, floor_z: float) -> list[str]:
    """The sentences of what the MJCF says differently from lagrangian-zoo's model (before the
    writer adds those it finds while writing)."""
    spec = mech.spec
    out = []
    for name in what.joint_springs:
        if joints[name].get("type") == "continuous":
            out.append(f"JointSpring on continuous joint {name}: MuJoCo's spring acts on the unwrapped "
                       f"angle, lagrangian-zoo's on the deflection wrapped to (-pi, pi]")
    if any(joint_dynamics(j)[1] > 0 for j in joints.values()):
        out.append("Coulomb joint friction: MuJoCo's frictionloss is the exact (set-valued, soft-constraint) "
                   "law; lagrangian-zoo uses -mu tanh(v / v_eps), v_eps = 1e-3 by default")
    if any(j.find("limit") is not None and j.get("type") in ("revolute", "prismatic") for j in joints.values()):
        out.append("joint limits: MuJoCo enforces the URDF ranges by soft constraints; Pinocchio's dynamics "
                   "ignores them (only the end stops the mechanism declares act in lagrangian-zoo)")
    if on_floor:
        out.append(f"floor contact at z = {num(floor_z)} m: MuJoCo's soft contact with Coulomb friction "
                   f"(sliding coefficient {num(declarations(spec).get('friction', 1.0))}, the mechanism's "
                   "shapes against the floor only), which can slip and penetrate slightly")
    if what.wheels and on_floor:
        out.append("wheels (" + ", ".join(f"{j}: radius {num(r)} m" for j, r, _ in what.wheels.values())
                   + ") touch the floor by a thin ellipsoid of the rolling constraint's radius (one contact "
                   "point, as the rolling disc has); their own shapes are for display")
    if spec.root_joint == "planar" and on_floor:
        out.append(f"planar root joint: slide x, slide y, hinge z as in Pinocchio, plus a vertical slide "
                   f"{PLANAR_Z} so that the weight bears on the floor (Pinocchio's planar joint holds "
                   "the height)")
    allow = spec.variant_allow.get(mech.variant, frozenset())
    if allow:
        out.append(f"variant {mech.variant}: the inertias of {', '.join(sorted(allow))} violate the triangle "
                   "inequality on purpose; MuJoCo balances them (compiler balanceinertia)")
    return out
