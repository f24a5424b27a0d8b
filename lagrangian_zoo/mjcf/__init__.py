"""MJCF export: a mechanism's URDF, root joint, actuators, floor and gravity as a MuJoCo model file.

The MJCF is written here from the URDF (not by MuJoCo's own URDF importer, whose writer rounds every
number to 6 significant digits), so that every mass, length and inertia keeps full precision
(``repr`` of the float). Writing needs no MuJoCo; compiling it (``mujoco_model``) does.

What the file carries:
  - every URDF link as a body (nothing fused), at the URDF joint's origin; the link's inertial as
    ``fullinertia`` in the body frame (the URDF's inertial rotation applied), mass as in the URDF;
  - joints: ``revolute``/``continuous`` -> hinge, ``prismatic`` -> slide, ``fixed`` -> none (welded);
    URDF ``<dynamics damping friction>`` -> ``damping`` and ``frictionloss``; URDF limits -> ``range``;
    a non-zero Pinocchio ``model.armature`` entry of a joint -> its ``armature`` (both add it to the
    joint's diagonal of M: a rotor's reflected inertia);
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

Files: this module writes the document and compiles it; ``urdf`` reads the URDF and formats
numbers, ``notes`` sorts force elements and constraints and words the notes, ``bodies``
writes the body tree, ``actuators`` the tendons and motors. ``compare``, the MuJoCo comparison
harness, uses the writer; the writer never imports it (it only writes).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

from ..errors import ModelError
from .actuators import add_motors, add_tendons
from .bodies import PLANAR_JOINTS, WHEEL_THICKNESS, BodyWriter, armature_of, default_floor_z, lowest_point
from .notes import PLANAR_Z, ROOT, approximations, carried, declarations, stands_on_floor
from .urdf import input_limits, num, read_urdf, vec

__all__ = ["MjcfExport", "comment_text", "export_mjcf", "compile_mjcf", "mujoco_model", "declarations",
           "stands_on_floor", "input_limits", "lowest_point", "default_floor_z", "ROOT", "PLANAR_JOINTS",
           "PLANAR_Z", "WHEEL_THICKNESS"]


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
                 "(lagrangian_zoo.mjcf.compare.run_mujoco applies open-loop inputs).")
    return "\n".join(lines)


# -------------------------------------------------------------------------------------------------
# the writer
# -------------------------------------------------------------------------------------------------

def export_mjcf(mech, floor: bool | None = None, timestep: float | None = None) -> MjcfExport:
    """The MJCF of a loaded mechanism (see the module docstring for what it carries)."""
    spec = mech.spec
    tree = read_urdf(mech)
    on_floor = stands_on_floor(spec) if floor is None else bool(floor)
    floor_z = default_floor_z(mech) if on_floor else 0.0
    sc = spec.scenarios.get(spec.default_scenario)
    dt = timestep or (spec.scenario(spec.default_scenario, mech).dt if sc else 1e-3)
    what = carried(spec.plant_extras(mech) if spec.plant_extras else {}, tree.links, tree.joints, on_floor)
    omitted = what.omitted + [str(s) for s in declarations(spec).get("omitted", ())]
    approximated = approximations(mech, tree.joints, what, on_floor, floor_z)
    root, integrator = _document(mech, on_floor, floor_z, dt)
    bodies = BodyWriter(mech, tree, what, on_floor, armature=armature_of(mech.model))
    bodies.add_link(root.find("worldbody"), tree.root)
    omitted += bodies.omitted
    approximated += add_tendons(root, what.tendons)
    add_motors(root, spec.actuated, input_limits(mech, tree.joints))
    # joints in Pinocchio's order, for the state maps
    joint_map = {name: bodies.joint_map[name] for name in mech.model.names[1:] if name in bodies.joint_map}
    exp = MjcfExport(name=mech.name, xml="", omitted=omitted, approximated=approximated, floor=on_floor,
                     floor_z=floor_z, exact=not omitted and not approximated, joint_map=joint_map,
                     timestep=dt, integrator=integrator, variant=mech.variant,
                     parameters=", ".join(f"{k} = {mech.params[k]!r}" for k in mech._overrides))
    ET.indent(root, "  ")
    body = ET.tostring(root, encoding="unicode")
    comment = comment_text(exp).replace("--", "- -")   # "--" may not appear inside an XML comment
    exp.xml = f"<!--\n{comment}\n-->\n{body}\n"
    return exp


def _document(mech, on_floor: bool, floor_z: float, dt: float) -> tuple[ET.Element, str]:
    """The ``<mujoco>`` element with its compiler, option (gravity, step, integrator), geom defaults
    and a worldbody holding the light and floor when it stands on one; and the integrator's name."""
    allow = mech.spec.variant_allow.get(mech.variant, frozenset())
    root = ET.Element("mujoco", model=mech.name)
    comp = ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    if allow:
        comp.set("balanceinertia", "true")
    integrator = "implicitfast" if on_floor else "RK4"
    ET.SubElement(root, "option", gravity=vec(mech.model.gravity.linear), timestep=num(dt), integrator=integrator)
    if on_floor:
        ET.SubElement(ET.SubElement(root, "default"), "geom", condim="3")
    world = ET.SubElement(root, "worldbody")
    if on_floor:
        ET.SubElement(world, "light", pos=vec([0, 0, floor_z + 3]), dir="0 0 -1", directional="true")
        fl = {"name": "floor", "type": "plane", "size": "0 0 0.05", "pos": vec([0, 0, floor_z]),
              "rgba": "0.8 0.8 0.8 1", "contype": "0", "conaffinity": "1"}
        decl = declarations(mech.spec)
        if "friction" in decl:
            fl["friction"] = vec([decl["friction"], 0.005, 0.0001])
        ET.SubElement(world, "geom", fl)
    return root, integrator


# -------------------------------------------------------------------------------------------------
# MuJoCo: compile (the comparison harness, state maps and runs, is lagrangian_zoo.mjcf.compare)
# -------------------------------------------------------------------------------------------------

def compile_mjcf(xml: str, name: str = "model"):
    """(mujoco.MjModel, warnings): the model MuJoCo compiles from ``xml`` and every warning it
    raised while compiling (MuJoCo reports them through its user-warning hook)."""
    from ..backends import require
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
