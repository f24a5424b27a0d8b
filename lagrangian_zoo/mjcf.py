"""MJCF export: a mechanism's URDF, root joint, actuators, floor and gravity as a MuJoCo model file.

The MJCF is written here from the URDF (not by MuJoCo's own URDF importer, whose writer rounds every
number to 6 significant digits), so that every mass, length and inertia keeps full precision
(``repr`` of the float). Writing needs no MuJoCo; compiling it (``mujoco_model``) does.

What the file carries:
  - every URDF link as a body (nothing fused), at the URDF joint's origin; the link's inertial as
    ``fullinertia`` in the body frame (the URDF's inertial rotation applied), mass as in the URDF;
  - joints: ``revolute``/``continuous`` -> hinge, ``prismatic`` -> slide, ``fixed`` -> none (welded);
    URDF ``<dynamics damping friction>`` -> ``damping`` and ``frictionloss``; URDF limits -> ``range``;
  - the spec's root joint: ``free_flyer`` -> ``<freejoint name="root_joint">``; ``planar`` ->
    slide x, slide y, hinge z (Pinocchio's planar joint), and when the mechanism stands on a floor a
    vertical slide too, so that its weight bears on the floor (a planar joint holds the height);
  - a motor (gear 1) per actuated joint, in ``spec.actuated`` order (ctrl[k] = u[k]), with
    ``ctrlrange`` = the spec's input limits (``extras["control"]["input_limits"]``) or else the
    URDF's effort limit; unlimited when neither says;
  - the model's gravity; a floor (plane) where the mechanism stands on one; geoms: URDF visuals
    (group 1, no contact) and collisions (group 0); with a floor, the mechanism's geoms touch the
    floor but not each other (lagrangian-zoo models no self-collision), and a link without
    ``<collision>`` touches the floor by its visual shapes;
  - force elements of ``spec.plant_extras`` that MJCF says exactly: ``SpringDamper`` -> spatial
    tendon (stiffness, damping, springlength) between sites at its frames; ``JointSpring`` -> joint
    stiffness, springref and damping.
Everything else (velocity constraints such as rolling without slipping, creep laws, external forces,
prescribed motions, ...) is left out and listed, with the differences in what is said (Coulomb
friction law, contact), in a comment at the top of the file (``MjcfExport.omitted`` and ``.approximated``).

Declarations a mechanism may make in ``spec.extras["mjcf"]`` (all optional):
  ``floor``: bool (default: True for a floating root joint, planar or free-flyer, else False);
  ``floor_z``: floor height [m] (default: the lowest point of the mechanism's shapes at the initial
  state of its default scenario, i.e. it stands on the floor there);
  ``omitted``: sentences naming what else MJCF cannot say for it (appended to the list);
  ``friction``: sliding friction coefficient of the floor contact (default MuJoCo's 1).
"""
from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .errors import ModelError

ROOT = "root_joint"
# MuJoCo joint names of each root joint kind, in the order of Pinocchio's velocity coordinates
PLANAR_JOINTS = (f"{ROOT}_x", f"{ROOT}_y", f"{ROOT}_yaw")
PLANAR_Z = f"{ROOT}_z"            # added under a planar root when the mechanism stands on a floor
# half-thickness of the ellipsoid standing in for a rolling disc, relative to its radius: thin, so that
# it touches the floor at one point of its rim as the disc of the rolling constraint does
WHEEL_THICKNESS = 0.1


def _f(x) -> str:
    """A number at full precision (round-trips exactly), ints without a trailing .0."""
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)


def _vec(v) -> str:
    return " ".join(_f(x) for x in np.asarray(v, dtype=float).reshape(-1))


def _floats(text, n, default) -> np.ndarray:
    if text is None:
        return np.array(default, dtype=float)
    vals = np.array([float(x) for x in text.split()])
    if vals.size != n:
        raise ModelError(f"URDF attribute {text!r}: expected {n} numbers")
    return vals


def _origin(el) -> pin.SE3:
    o = el.find("origin") if el is not None else None
    xyz = _floats(o.get("xyz") if o is not None else None, 3, [0, 0, 0])
    rpy = _floats(o.get("rpy") if o is not None else None, 3, [0, 0, 0])
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)


def _quat(R) -> np.ndarray:
    """MuJoCo's (w, x, y, z) of a rotation matrix."""
    x, y, z, w = pin.Quaternion(np.asarray(R)).normalized().coeffs()
    q = np.array([w, x, y, z])
    return -q if q[0] < 0 else q


def _placement(attrs: dict, M: pin.SE3):
    if np.any(M.translation != 0):
        attrs["pos"] = _vec(M.translation)
    if not np.allclose(M.rotation, np.eye(3), rtol=0, atol=0):
        attrs["quat"] = _vec(_quat(M.rotation))


@dataclass
class MjcfExport:
    """An MJCF model as text, with what it leaves out and what it says differently."""
    name: str
    xml: str
    omitted: list[str] = field(default_factory=list)       # not in the file at all
    approximated: list[str] = field(default_factory=list)  # in the file, said differently
    floor: bool = False
    floor_z: float = 0.0
    exact: bool = True      # nothing omitted or approximated: MuJoCo integrates the same equations
    joint_map: dict = field(default_factory=dict)           # Pinocchio joint -> MuJoCo joint names
    timestep: float = 1e-3
    integrator: str = "RK4"
    variant: str = "consistent"
    parameters: str = ""    # the overrides it was built with, "k = v, ..."

    def header(self) -> str:
        return comment_text(self)


def comment_text(exp: MjcfExport) -> str:
    lines = [f"MJCF of lagrangian-zoo mechanism '{exp.name}' ({exp.variant} variant), written by "
             "lagrangian_zoo.mjcf.export_mjcf (command line: lagrangian-zoo export); numbers at full precision.",
             f"Parameters: {exp.parameters}." if exp.parameters else "Parameters: the defaults.",
             "Carried: bodies, inertias, joints with their damping and friction (frictionloss) and limits, "
             "the root joint, a motor per actuated joint (ctrl[k] = input u[k], gear 1), gravity"
             + (", a floor" if exp.floor else "") + "."]
    if exp.omitted:
        lines.append("LEFT OUT (MJCF cannot say it; add it in your MuJoCo code if you need it):")
        lines += [f"  - {s}" for s in exp.omitted]
    if exp.approximated:
        lines.append("SAID DIFFERENTLY from lagrangian-zoo's model:")
        lines += [f"  - {s}" for s in exp.approximated]
    if not exp.omitted and not exp.approximated:
        lines.append("Nothing is left out: MuJoCo integrates the same equations of motion as lagrangian-zoo.")
    lines.append("Scenarios are not part of the model: their inputs (schedules, controllers), force elements "
                 "(pushes, a scenario's ground contact) and prescribed motions are applied by your code "
                 "(lagrangian_zoo.mujoco_compare.run_mujoco applies open-loop inputs).")
    return "\n".join(lines)


# -------------------------------------------------------------------------------------------------
# what the spec declares
# -------------------------------------------------------------------------------------------------

def declarations(spec) -> dict:
    return dict(spec.extras.get("mjcf", {}) or {})


def stands_on_floor(spec) -> bool:
    decl = declarations(spec)
    if "floor" in decl:
        return bool(decl["floor"])
    return spec.root_joint is not None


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
        return f"{before}{_f(value)}"
    if isinstance(value, np.ndarray) and value.ndim == 1 and value.size <= 6:
        return before + "(" + ", ".join(_f(x) for x in value) + ")"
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


# -------------------------------------------------------------------------------------------------
# geometry
# -------------------------------------------------------------------------------------------------

def _geom_attrs(el, materials) -> tuple[dict | None, str | None]:
    """MJCF geom attributes of a URDF <visual> or <collision>; (None, why) if it cannot be said."""
    g = el.find("geometry")
    if g is None or len(g) == 0:
        return None, "an empty <geometry>"
    shape = g[0]
    attrs: dict = {}
    if shape.tag == "box":
        attrs.update(type="box", size=_vec(_floats(shape.get("size"), 3, [0, 0, 0]) / 2))
    elif shape.tag == "cylinder":
        attrs.update(type="cylinder", size=_vec([float(shape.get("radius")), float(shape.get("length")) / 2]))
    elif shape.tag == "sphere":
        attrs.update(type="sphere", size=_f(float(shape.get("radius"))))
    elif shape.tag == "capsule":  # not URDF 1.0, but some tools write it
        attrs.update(type="capsule", size=_vec([float(shape.get("radius")), float(shape.get("length")) / 2]))
    else:
        return None, f"<{shape.tag}> geometry (only box, cylinder, sphere are exported)"
    _placement(attrs, _origin(el))
    mat = el.find("material")
    rgba = None
    if mat is not None:
        c = mat.find("color")
        rgba = c.get("rgba") if c is not None else materials.get(mat.get("name"))
    if rgba:
        attrs["rgba"] = _vec(_floats(rgba, 4, [0.5, 0.5, 0.5, 1]))
    return attrs, None


def lowest_point(mech, q) -> float:
    """Lowest world z [m] of the mechanism's visual and collision shapes at configuration q."""
    import coal  # Pinocchio's collision library, a dependency of pin

    model = mech.model
    data = model.createData()
    low = math.inf
    for kind in (pin.GeometryType.VISUAL, pin.GeometryType.COLLISION):
        gmodel = pin.buildGeomFromUrdfString(model, mech.urdf, kind)
        gdata = gmodel.createData()
        pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
        for go, M in zip(gmodel.geometryObjects, gdata.oMg):
            g, R, c = go.geometry, M.rotation, M.translation
            if isinstance(g, coal.Sphere):
                low = min(low, c[2] - g.radius)
            elif isinstance(g, (coal.Cylinder, coal.Capsule)):
                az = abs(R[2, 2])
                extra = g.radius if isinstance(g, coal.Capsule) else g.radius * math.sqrt(max(0.0, 1 - az * az))
                low = min(low, c[2] - g.halfLength * az - extra)
            elif isinstance(g, coal.Box):
                low = min(low, c[2] - float(np.abs(R[2]) @ np.asarray(g.halfSide)))
    return low


def default_floor_z(mech) -> float:
    """The floor's height [m]: declared (extras["mjcf"]["floor_z"]), else the height of a ground
    contact element of the mechanism or of its default scenario (an element with a frame and a
    ``height``, e.g. GroundContact), else the lowest point of its shapes at the default scenario's
    initial state (it stands there)."""
    decl = declarations(mech.spec)
    if "floor_z" in decl:
        return float(decl["floor_z"])
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    extras = mech.spec.plant_extras(mech) if mech.spec.plant_extras else {}
    for el in [*extras.get("elements", ()), *sc.elements]:
        height = getattr(el, "height", None)
        if isinstance(getattr(el, "frame", None), str) and isinstance(height, (int, float)) \
                and not isinstance(height, bool):
            return float(height)
    q0, _ = mech.to_model(sc.p0, sc.pd0)
    low = lowest_point(mech, q0)
    if not math.isfinite(low):
        raise ModelError(f"{mech.name} stands on a floor but has no shapes to stand with; declare "
                         f"extras['mjcf']['floor_z']")
    return float(low)


# -------------------------------------------------------------------------------------------------
# the writer
# -------------------------------------------------------------------------------------------------

def export_mjcf(mech, floor: bool | None = None, timestep: float | None = None) -> MjcfExport:
    """The MJCF of a loaded mechanism (see the module docstring for what it carries)."""
    spec = mech.spec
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
    on_floor = stands_on_floor(spec) if floor is None else bool(floor)
    floor_z = default_floor_z(mech) if on_floor else 0.0
    sc = spec.scenarios.get(spec.default_scenario)
    dt = timestep or (spec.scenario(spec.default_scenario, mech).dt if sc else 1e-3)
    omitted: list[str] = []
    approximated: list[str] = []
    joint_map: dict[str, list[str]] = {}

    # force elements and constraints of the spec
    extras = spec.plant_extras(mech) if spec.plant_extras else {}
    tendons, joint_springs, sites = [], {}, set()
    from .forces import JointSpring, SpringDamper
    for el in extras.get("elements", ()):
        if isinstance(el, SpringDamper) and el.frame_a in links and el.frame_b in links:
            tendons.append(el)
            sites.update((el.frame_a, el.frame_b))
        elif isinstance(el, JointSpring) and el.joint in joints and el.joint not in joint_springs:
            joint_springs[el.joint] = el
        else:
            note = ""
            joint = getattr(el, "joint", None)
            if isinstance(joint, str) and joint in joints and joints[joint].find("limit") is not None \
                    and joints[joint].get("type") in ("revolute", "prismatic"):
                note = f"; MuJoCo's joint range on {joint} (the URDF limits, a soft constraint) stands in for it"
            omitted.append(f"force element {_describe(el)}{note}")
    wheels = {}   # wheel link -> (joint, radius, axis in the joint frame) of a rolling constraint
    for c in extras.get("constraints", ()):
        joint, radius = getattr(c, "joint", None), getattr(c, "radius", None)
        if isinstance(joint, str) and joint in joints and isinstance(radius, (int, float)) and radius > 0:
            axis = getattr(c, "axis_local", None)
            if axis is None:
                ax = joints[joint].find("axis")
                axis = _floats(ax.get("xyz") if ax is not None else None, 3, [1, 0, 0])
            wheels[joints[joint].find("child").get("link")] = (joint, float(radius), np.asarray(axis, dtype=float))
        omitted.append(f"velocity constraint {_describe(c)}: MJCF has no velocity (nonholonomic) constraints"
                       + ("; here the floor contact's friction stands in for it" if on_floor else ""))
    omitted[:] = _grouped(omitted)
    omitted += [str(s) for s in declarations(spec).get("omitted", ())]
    for name in joint_springs:
        if joints[name].get("type") == "continuous":
            approximated.append(f"JointSpring on continuous joint {name}: MuJoCo's spring acts on the unwrapped "
                                f"angle, lagrangian-zoo's on the deflection wrapped to (-pi, pi]")

    limits = input_limits(mech, joints)
    any_friction = any(float((j.find("dynamics").get("friction", 0) if j.find("dynamics") is not None else 0))
                       > 0 for j in joints.values())
    if any_friction:
        approximated.append("Coulomb joint friction: MuJoCo's frictionloss is the exact (set-valued, soft-constraint) "
                            "law; lagrangian-zoo uses -mu tanh(v / v_eps), v_eps = 1e-3 by default")
    if any(j.find("limit") is not None and j.get("type") in ("revolute", "prismatic") for j in joints.values()):
        approximated.append("joint limits: MuJoCo enforces the URDF ranges by soft constraints; Pinocchio's dynamics "
                            "ignores them (only the end stops the mechanism declares act in lagrangian-zoo)")
    if on_floor:
        approximated.append(f"floor contact at z = {_f(floor_z)} m: MuJoCo's soft contact with Coulomb friction "
                            f"(sliding coefficient {_f(declarations(spec).get('friction', 1.0))}, the mechanism's "
                            "shapes against the floor only), which can slip and penetrate slightly")
    if wheels and on_floor:
        approximated.append("wheels (" + ", ".join(f"{j}: radius {_f(r)} m" for j, r, _ in wheels.values())
                            + ") touch the floor by a thin ellipsoid of the rolling constraint's radius (one contact "
                            "point, as the rolling disc has); their own shapes are for display")
    if spec.root_joint == "planar" and on_floor:
        approximated.append(f"planar root joint: slide x, slide y, hinge z as in Pinocchio, plus a vertical slide "
                            f"{PLANAR_Z} so that the weight bears on the floor (Pinocchio's planar joint holds "
                            "the height)")
    allow = spec.variant_allow.get(mech.variant, frozenset())
    if allow:
        approximated.append(f"variant {mech.variant}: the inertias of {', '.join(sorted(allow))} violate the triangle "
                            "inequality on purpose; MuJoCo balances them (compiler balanceinertia)")

    # document
    root = ET.Element("mujoco", model=mech.name)
    comp = ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    if allow:
        comp.set("balanceinertia", "true")
    g = mech.model.gravity.linear
    integrator = "implicitfast" if on_floor else "RK4"
    ET.SubElement(root, "option", gravity=_vec(g), timestep=_f(dt), integrator=integrator)
    if on_floor:
        ET.SubElement(ET.SubElement(root, "default"), "geom", condim="3")
    world = ET.SubElement(root, "worldbody")
    if on_floor:
        ET.SubElement(world, "light", pos=_vec([0, 0, floor_z + 3]), dir="0 0 -1", directional="true")
        fl = {"name": "floor", "type": "plane", "size": "0 0 0.05", "pos": _vec([0, 0, floor_z]),
              "rgba": "0.8 0.8 0.8 1", "contype": "0", "conaffinity": "1"}
        if "friction" in declarations(spec):
            fl["friction"] = _vec([declarations(spec)["friction"], 0.005, 0.0001])
        ET.SubElement(world, "geom", fl)

    def add_geoms(body, link):
        name = link.get("name")
        wheel = wheels.get(name) if on_floor else None
        if wheel is not None:   # the disc of the rolling constraint is what touches the floor
            _, radius, axis = wheel
            q = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), axis / np.linalg.norm(axis))
            attrs = {"name": f"{name}_rolling_disc", "type": "ellipsoid",
                     "size": _vec([radius, radius, WHEEL_THICKNESS * radius]),
                     "group": "3", "contype": "1", "conaffinity": "0", "rgba": "0.2 0.2 0.2 0.2"}
            _placement(attrs, pin.SE3(q.toRotationMatrix(), np.zeros(3)))
            ET.SubElement(body, "geom", attrs)
        collisions = [] if wheel is not None else link.findall("collision")
        for el in link.findall("visual"):
            attrs, why = _geom_attrs(el, materials)
            if attrs is None:
                omitted.append(f"visual of link {link.get('name')}: {why}")
                continue
            touches = on_floor and not collisions and wheel is None
            attrs.update(group="1", contype="1" if touches else "0", conaffinity="0")
            ET.SubElement(body, "geom", attrs)
        for el in collisions:
            attrs, why = _geom_attrs(el, materials)
            if attrs is None:
                omitted.append(f"collision of link {link.get('name')}: {why}")
                continue
            attrs.pop("rgba", None)
            attrs.update(group="0", contype="1" if on_floor else "0", conaffinity="0", rgba="0.5 0.5 0.5 0.3")
            ET.SubElement(body, "geom", attrs)

    def add_inertial(body, link):
        inertial = link.find("inertial")
        if inertial is None:  # a massless frame link: said explicitly, because Pinocchio's MJCF parser
            # (inertiafromgeom="false") refuses a body without <inertial>; MuJoCo reads it as before
            ET.SubElement(body, "inertial", pos="0 0 0", mass="0", diaginertia="0 0 0")
            return
        M = _origin(inertial)
        mass = float(inertial.find("mass").get("value"))
        i = inertial.find("inertia")
        I = np.array([[float(i.get(k, 0)) for k in row] for row in
                      (("ixx", "ixy", "ixz"), ("ixy", "iyy", "iyz"), ("ixz", "iyz", "izz"))])
        attrs = {"pos": _vec(M.translation), "mass": _f(mass)}
        if np.array_equal(M.rotation, np.eye(3)) and not np.any(I - np.diag(np.diag(I))):
            attrs["diaginertia"] = _vec(np.diag(I))       # as written in the URDF, digit for digit
        else:
            # principal axes in the body (link) frame, computed here (LAPACK, round-off): MuJoCo's own
            # decomposition of a fullinertia is iterative and changed a leg's motion by 1e-8 in 1 s;
            # it also accepts a semi-definite inertia this way (a named paper variant)
            d, R = np.linalg.eigh(M.rotation @ I @ M.rotation.T)
            if np.linalg.det(R) < 0:
                R[:, 0] = -R[:, 0]
            attrs.update(quat=_vec(_quat(R)), diaginertia=_vec(np.clip(d, 0.0, None)))
        ET.SubElement(body, "inertial", attrs)

    def add_link(parent, link_name, joint=None):
        link = links[link_name]
        body = ET.SubElement(parent, "body", name=link_name)
        if joint is not None:
            attrs = {}
            _placement(attrs, _origin(joint))
            for k, v in attrs.items():
                body.set(k, v)
        add_inertial(body, link)
        if joint is None:   # the root link: the spec's root joint
            if spec.root_joint == "free_flyer":
                ET.SubElement(body, "freejoint", name=ROOT)
                joint_map[ROOT] = [ROOT]
            elif spec.root_joint == "planar":
                names = [PLANAR_JOINTS[0], PLANAR_JOINTS[1]] + ([PLANAR_Z] if on_floor else []) + [PLANAR_JOINTS[2]]
                axes = {PLANAR_JOINTS[0]: "1 0 0", PLANAR_JOINTS[1]: "0 1 0", PLANAR_Z: "0 0 1"}
                for n in names:
                    ET.SubElement(body, "joint", name=n, type="hinge" if n == PLANAR_JOINTS[2] else "slide",
                                  axis=axes.get(n, "0 0 1"), limited="false")
                joint_map[ROOT] = names
        else:
            kind = joint.get("type")
            jname = joint.get("name")
            if kind in ("revolute", "continuous", "prismatic"):
                axis = _floats(joint.find("axis").get("xyz") if joint.find("axis") is not None else None, 3, [1, 0, 0])
                attrs = {"name": jname, "type": "slide" if kind == "prismatic" else "hinge", "axis": _vec(axis)}
                dyn = joint.find("dynamics")
                damping = float(dyn.get("damping", 0)) if dyn is not None else 0.0
                friction = float(dyn.get("friction", 0)) if dyn is not None else 0.0
                if jname in joint_springs:
                    js = joint_springs[jname]
                    damping += js.c
                    attrs.update(stiffness=_f(js.k), springref=_f(js.theta0))
                if damping:
                    attrs["damping"] = _f(damping)
                if friction:
                    attrs["frictionloss"] = _f(friction)
                lim = joint.find("limit")
                if kind != "continuous" and lim is not None and "lower" in lim.attrib and "upper" in lim.attrib:
                    attrs.update(range=_vec([float(lim.get("lower")), float(lim.get("upper"))]), limited="true")
                else:
                    attrs["limited"] = "false"
                ET.SubElement(body, "joint", attrs)
                joint_map[jname] = [jname]
            elif kind != "fixed":
                omitted.append(f"URDF joint {jname} of type {kind} (exported as fixed)")
            if joint.find("mimic") is not None:
                omitted.append(f"mimic of joint {jname}")
        if link_name in sites:
            ET.SubElement(body, "site", name=f"frame_{link_name}", size="0.005")
        add_geoms(body, link)
        for j in children.get(link_name, ()):
            add_link(body, j.find("child").get("link"), j)

    add_link(world, roots[0])
    if tendons:
        ten = ET.SubElement(root, "tendon")
        for k, el in enumerate(tendons):
            attrs = {"name": f"spring{k}_{el.frame_a}_{el.frame_b}", "stiffness": _f(el.k),
                     "springlength": _f(el.l0), "damping": _f(el.c)}
            sp = ET.SubElement(ten, "spatial", attrs)
            ET.SubElement(sp, "site", site=f"frame_{el.frame_a}")
            ET.SubElement(sp, "site", site=f"frame_{el.frame_b}")
            if el.l0 == 0:
                approximated.append(f"spring {el.frame_a}-{el.frame_b} has rest length 0: its direction is undefined "
                                    "where the sites meet (both models)")
    if spec.actuated:
        act = ET.SubElement(root, "actuator")
        for joint_name, lim in zip(spec.actuated, limits):
            attrs = {"name": joint_name, "joint": joint_name, "gear": "1"}
            if lim is not None:
                attrs.update(ctrllimited="true", ctrlrange=_vec([-lim, lim]))
            else:
                attrs["ctrllimited"] = "false"
            ET.SubElement(act, "motor", attrs)
    # joints in Pinocchio's order, for the state maps
    joint_map = {name: joint_map[name] for name in mech.model.names[1:] if name in joint_map}
    exp = MjcfExport(name=mech.name, xml="", omitted=omitted, approximated=approximated, floor=on_floor,
                     floor_z=floor_z, exact=not omitted and not approximated, joint_map=joint_map,
                     timestep=dt, integrator=integrator, variant=mech.variant,
                     parameters=", ".join(f"{k} = {mech.params[k]!r}" for k in mech._overrides))
    ET.indent(root, "  ")
    body = ET.tostring(root, encoding="unicode")
    comment = comment_text(exp).replace("--", "- -")   # "--" may not appear inside an XML comment
    exp.xml = f"<!--\n{comment}\n-->\n{body}\n"
    return exp


# -------------------------------------------------------------------------------------------------
# MuJoCo: compile (the comparison harness, state maps and runs, is lagrangian_zoo.mujoco_compare)
# -------------------------------------------------------------------------------------------------

def compile_mjcf(xml: str, name: str = "model"):
    """(mujoco.MjModel, warnings): the model MuJoCo compiles from ``xml`` and every warning it
    raised while compiling (MuJoCo reports them through its user-warning hook)."""
    from .backends import require
    mujoco = require("mujoco")
    warnings: list[str] = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warnings.append)
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        raise ModelError(f"MuJoCo cannot compile the MJCF of {name}: {exc}") from None
    finally:
        mujoco.set_mju_user_warning(previous)
    return model, warnings


def mujoco_model(mech):
    """The mujoco.MjModel of ``mech``'s exported MJCF (actuators, floor, gravity; lagrangian_zoo.mjcf)."""
    model, _ = compile_mjcf(export_mjcf(mech).xml, mech.name)
    return model
