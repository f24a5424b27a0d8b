"""The MJCF body tree of a URDF: a body per link at its joint's origin, with its inertial, its joint
(hinge, slide; the spec's root joint), its geoms (visuals, collisions, the disc a rolling wheel
touches the floor with) and the floor height the mechanism stands at."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..errors import ModelError
from .notes import PLANAR_Z, ROOT, Carried, declarations
from .urdf import UrdfTree, floats, joint_axis, joint_dynamics, num, origin, placement, quat, vec

# MuJoCo joint names of each root joint kind, in the order of Pinocchio's velocity coordinates
PLANAR_JOINTS = (f"{ROOT}_x", f"{ROOT}_y", f"{ROOT}_yaw")
# half-thickness of the ellipsoid standing in for a rolling disc, relative to its radius: thin, so that
# it touches the floor at one point of its rim as the disc of the rolling constraint does
WHEEL_THICKNESS = 0.1


# -------------------------------------------------------------------------------------------------
# geometry and the floor
# -------------------------------------------------------------------------------------------------

def _geom_attrs(el, materials) -> tuple[dict | None, str | None]:
    """MJCF geom attributes of a URDF <visual> or <collision>; (None, why) if it cannot be said."""
    g = el.find("geometry")
    if g is None or len(g) == 0:
        return None, "an empty <geometry>"
    shape = g[0]
    attrs: dict = {}
    if shape.tag == "box":
        attrs.update(type="box", size=vec(floats(shape.get("size"), 3, [0, 0, 0]) / 2))
    elif shape.tag == "cylinder":
        attrs.update(type="cylinder", size=vec([float(shape.get("radius")), float(shape.get("length")) / 2]))
    elif shape.tag == "sphere":
        attrs.update(type="sphere", size=num(float(shape.get("radius"))))
    elif shape.tag == "capsule":  # not URDF 1.0, but some tools write it
        attrs.update(type="capsule", size=vec([float(shape.get("radius")), float(shape.get("length")) / 2]))
    else:
        return None, f"<{shape.tag}> geometry (only box, cylinder, sphere are exported)"
    placement(attrs, origin(el))
    mat = el.find("material")
    rgba = None
    if mat is not None:
        c = mat.find("color")
        rgba = c.get("rgba") if c is not None else materials.get(mat.get("name"))
    if rgba:
        attrs["rgba"] = vec(floats(rgba, 4, [0.5, 0.5, 0.5, 1]))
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
# the body tree
# -------------------------------------------------------------------------------------------------

def armature_of(model: pin.Model) -> dict[str, float]:
    """{joint name: Pinocchio's armature [kg m^2 or kg]} of every one-velocity joint with a non-zero
    ``model.armature`` entry: the reflected rotor inertia added to that joint's diagonal of M(q),
    what MuJoCo's joint ``armature`` is."""
    out = {}
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        if joint.nv == 1 and model.armature[joint.idx_v] != 0:
            out[model.names[jid]] = float(model.armature[joint.idx_v])
    return out


@dataclass
class BodyWriter:
    """Writes the body tree of ``tree`` under a worldbody; collects the joint map (Pinocchio joint ->
    MuJoCo joint names) and the sentences of what it leaves out."""
    mech: object
    tree: UrdfTree
    what: Carried
    on_floor: bool
    armature: dict = field(default_factory=dict)
    joint_map: dict = field(default_factory=dict)
    omitted: list = field(default_factory=list)

    def add_link(self, parent, link_name, joint=None):
        link = self.tree.links[link_name]
        body = ET.SubElement(parent, "body", name=link_name)
        if joint is not None:
            attrs = {}
            placement(attrs, origin(joint))
            for k, v in attrs.items():
                body.set(k, v)
        self.add_inertial(body, link)
        if joint is None:   # the root link: the spec's root joint
            self.add_root_joint(body)
        else:
            self.add_joint(body, joint)
        if link_name in self.what.sites:
            ET.SubElement(body, "site", name=f"frame_{link_name}", size="0.005")
        self.add_geoms(body, link)
        for j in self.tree.children.get(link_name, ()):
            self.add_link(body, j.find("child").get("link"), j)

    def add_root_joint(self, body):
        root_joint = self.mech.spec.root_joint
        if root_joint == "free_flyer":
            ET.SubElement(body, "freejoint", name=ROOT)
            self.joint_map[ROOT] = [ROOT]
        elif root_joint == "planar":
            names = [PLANAR_JOINTS[0], PLANAR_JOINTS[1]] + ([PLANAR_Z] if self.on_floor else []) + [PLANAR_JOINTS[2]]
            axes = {PLANAR_JOINTS[0]: "1 0 0", PLANAR_JOINTS[1]: "0 1 0", PLANAR_Z: "0 0 1"}
            for n in names:
                ET.SubElement(body, "joint", name=n, type="hinge" if n == PLANAR_JOINTS[2] else "slide",
                              axis=axes.get(n, "0 0 1"), limited="false")
            self.joint_map[ROOT] = names
        if root_joint is not None:
            jid = self.mech.model.getJointId(ROOT)
            idx, nv = self.mech.model.joints[jid].idx_v, self.mech.model.joints[jid].nv
            if np.any(np.asarray(self.mech.model.armature[idx:idx + nv]) != 0):
                self.omitted.append(f"armature of the {root_joint} root joint (MuJoCo's is one number per joint, "
                                    "on the world axes)")

    def add_joint(self, body, joint):
        kind = joint.get("type")
        jname = joint.get("name")
        if kind in ("revolute", "continuous", "prismatic"):
            attrs = {"name": jname, "type": "slide" if kind == "prismatic" else "hinge", "axis": vec(joint_axis(joint))}
            damping, friction = joint_dynamics(joint)
            if jname in self.what.joint_springs:
                js = self.what.joint_springs[jname]
                damping += js.c
                attrs.update(stiffness=num(js.k), springref=num(js.theta0))
            if damping:
                attrs["damping"] = num(damping)
            if friction:
                attrs["frictionloss"] = num(friction)
            if jname in self.armature:
                attrs["armature"] = num(self.armature[jname])
            lim = joint.find("limit")
            if kind != "continuous" and lim is not None and "lower" in lim.attrib and "upper" in lim.attrib:
                attrs.update(range=vec([float(lim.get("lower")), float(lim.get("upper"))]), limited="true")
            else:
                attrs["limited"] = "false"
            ET.SubElement(body, "joint", attrs)
            self.joint_map[jname] = [jname]
        elif kind != "fixed":
            self.omitted.append(f"URDF joint {jname} of type {kind} (exported as fixed)")
        if joint.find("mimic") is not None:
            self.omitted.append(f"mimic of joint {jname}")

    def add_inertial(self, body, link):
        inertial = link.find("inertial")
        if inertial is None:  # a massless frame link: said explicitly, because Pinocchio's MJCF parser
            # (inertiafromgeom="false") refuses a body without <inertial>; MuJoCo reads it as before
            ET.SubElement(body, "inertial", pos="0 0 0", mass="0", diaginertia="0 0 0")
            return
        M = origin(inertial)
        mass = float(inertial.find("mass").get("value"))
        i = inertial.find("inertia")
        I = np.array([[float(i.get(k, 0)) for k in row] for row in
                      (("ixx", "ixy", "ixz"), ("ixy", "iyy", "iyz"), ("ixz", "iyz", "izz"))])
        attrs = {"pos": vec(M.translation), "mass": num(mass)}
        if np.array_equal(M.rotation, np.eye(3)) and not np.any(I - np.diag(np.diag(I))):
            attrs["diaginertia"] = vec(np.diag(I))       # as written in the URDF, digit for digit
        else:
            # principal axes in the body (link) frame, computed here (LAPACK, round-off): MuJoCo's own
            # decomposition of a fullinertia is iterative and changed a leg's motion by 1e-8 in 1 s;
            # it also accepts a semi-definite inertia this way (a named paper variant)
            d, R = np.linalg.eigh(M.rotation @ I @ M.rotation.T)
            if np.linalg.det(R) < 0:
                R[:, 0] = -R[:, 0]
            attrs.update(quat=vec(quat(R)), diaginertia=vec(np.clip(d, 0.0, None)))
        ET.SubElement(body, "inertial", attrs)

    def add_geoms(self, body, link):
        name = link.get("name")
        wheel = self.what.wheels.get(name) if self.on_floor else None
        if wheel is not None:   # the disc of the rolling constraint is what touches the floor
            _, radius, axis = wheel
            q = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), axis / np.linalg.norm(axis))
            attrs = {"name": f"{name}_rolling_disc", "type": "ellipsoid",
                     "size": vec([radius, radius, WHEEL_THICKNESS * radius]),
                     "group": "3", "contype": "1", "conaffinity": "0", "rgba": "0.2 0.2 0.2 0.2"}
            placement(attrs, pin.SE3(q.toRotationMatrix(), np.zeros(3)))
            ET.SubElement(body, "geom", attrs)
        collisions = [] if wheel is not None else link.findall("collision")
        for el in link.findall("visual"):
            attrs, why = _geom_attrs(el, self.tree.materials)
            if attrs is None:
                self.omitted.append(f"visual of link {link.get('name')}: {why}")
                continue
            touches = self.on_floor and not collisions and wheel is None
            attrs.update(group="1", contype="1" if touches else "0", conaffinity="0")
            ET.SubElement(body, "geom", attrs)
        for el in collisions:
            attrs, why = _geom_attrs(el, self.tree.materials)
            if attrs is None:
                self.omitted.append(f"collision of link {link.get('name')}: {why}")
                continue
            attrs.pop("rgba", None)
            attrs.update(group="0", contype="1" if self.on_floor else "0", conaffinity="0", rgba="0.5 0.5 0.5 0.3")
            ET.SubElement(body, "geom", attrs)
