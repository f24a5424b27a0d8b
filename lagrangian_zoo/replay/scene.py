"""The meshcat commands of a replay's scene: the mechanism's shapes and their animation, traced paths,
static scenery, ground contacts, the floor and the camera (``scene_commands``)."""
from __future__ import annotations

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation
from meshcat.commands import SetAnimation, SetObject, SetTransform
from meshcat.path import Path as MPath

from ..errors import ZooError
from .camera import _camera_commands, _floor_commands
from .shapes import (_Y_TO_Z, COVER_OPACITY, MESH_FORMATS, _color, _link_of, _meshcat_shape, corner_points,
                            covering_boxes, pack, trace_points)

TRACE_COLOR = 0xD62728  # the traced paths: one red line per frame (``MechanismSpec.replay_traces``)


def scene_commands(model, gmodel, times, Q, fps: float, traces=(), scene=(), contacts=()) -> list[str]:
    """meshcat commands (base64 msgpack) for the objects, their animation and the camera; ``traces``:
    names of frames whose whole path is drawn as a line (e.g. a wheeled robot's footprint on the floor).

    scene: static geometry of the mechanism (``MechanismSpec.scene``: boxes such as rails, each
    optionally moving at a constant velocity); drawn and animated, but left out of the camera
    framing (a 60 m rail would otherwise shrink the mechanism to a dot).

    contacts: (frame, ground height [m]) of the ground contacts of the run (``ground_contacts``):
    the ground is drawn as a translucent plane at that height and a marker shows where and when
    the frame touches it (``_contact_commands``)."""
    root = ("meshcat", "zoo")
    anim = Animation(default_framerate=fps)
    cmds, shapes = _shape_objects(model, gmodel, Q, root)
    cmds += _animate_shapes(model, gmodel, Q, shapes, anim)
    for name, pts in trace_points(model, Q, traces).items():
        line = mg.Line(mg.PointsGeometry(pts.T.astype(np.float32)), mg.LineBasicMaterial(color=TRACE_COLOR))
        cmds.append(pack(SetObject(line, path=MPath(root + (f"trace_{name}",)))))
    for item in scene:
        cmds += _scenery_commands(item, times, root, anim)
    centres, radii = framed_points(model, gmodel, Q, traces)
    cmds.extend(_contact_commands(model, Q, contacts, centres, radii, root, anim))
    cmds.extend(_camera_commands(centres, radii, root))
    cmds.extend(_floor_commands(centres, radii, root))
    cmds.append(pack(SetAnimation(anim, play=True, repetitions=1000)))
    return cmds


def _shape_objects(model, gmodel, Q, root) -> tuple[list[str], list]:
    """The set_object commands of every visual shape (a box covering other links translucent), and
    the shapes as (geometry index, node); a ZooError for a shape the page cannot draw."""
    cmds, shapes = [], []
    covering = covering_boxes(model, gmodel, Q[0]) if len(Q) else set()
    for i, go in enumerate(gmodel.geometryObjects):
        made = _meshcat_shape(go.geometry, go)
        if made is None:
            what = f"mesh {go.meshPath!r}" if go.meshPath else type(go.geometry).__name__
            raise ZooError(f"link {_link_of(model, go)!r}: its visual {what} cannot be drawn in a replay; "
                           f"allowed: box, cylinder, sphere, capsule and mesh files {', '.join(MESH_FORMATS)}")
        shape, fix = made
        color, opacity = _color(go.meshColor)
        if i in covering:  # a car body over its bogies: see through it
            opacity = min(opacity, COVER_OPACITY)
        material = mg.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1)
        node = MPath(root + (f"g{i}_{go.name}",))
        cmds.append(pack(SetObject(shape, material, node.append("shape"))))
        cmds.append(pack(SetTransform(fix, node.append("shape"))))
        shapes.append((i, node))
    return cmds, shapes


def _animate_shapes(model, gmodel, Q, shapes, anim) -> list[str]:
    """Each shape's placement at every configuration of Q into ``anim``; returns the first frame's
    set_transform commands."""
    data, gdata = model.createData(), gmodel.createData()
    cmds = []
    for frame, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
        for i, node in shapes:
            T = np.array(gdata.oMg[i].homogeneous)
            anim.at_frame(_Node(node), frame).set_transform(T)
            if frame == 0:
                cmds.append(pack(SetTransform(T, node)))
    return cmds


def framed_points(model, gmodel, Q, traces=()) -> tuple[np.ndarray, np.ndarray]:
    """(points (N x 3) [m], radii (N,), all 0) the camera frames: the world corners of every drawn
    shape's own box (``corner_points``) at every configuration of Q, and the traced frames' paths."""
    data, gdata = model.createData(), gmodel.createData()
    corners = [corner_points(go.geometry) for go in gmodel.geometryObjects]
    points = []
    for q in Q:
        pin.framesForwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
        for M, c in zip(gdata.oMg, corners):
            points.append(c @ np.asarray(M.rotation).T + np.asarray(M.translation))
    points += list(trace_points(model, Q, traces).values())
    points = np.concatenate(points) if points else np.zeros((0, 3))
    return points, np.zeros(len(points))


def _scenery_commands(item: dict, times, root, anim) -> list[str]:
    """A box of the mechanism's scenery (``MechanismSpec.scene``), moving at its constant velocity
    (wrapped along x over ``wrap`` [m] if given) into ``anim``."""
    node = MPath(root + (f"scene_{item['name']}",))
    color, opacity = _color(item.get("rgba", (0.6, 0.6, 0.65, 1.0)))
    material = mg.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1)
    cmds = [pack(SetObject(mg.Box(list(item["box"])), material, node))]
    xyz0, vel = np.asarray(item["xyz"], dtype=float), np.asarray(item.get("velocity", (0, 0, 0)), dtype=float)
    for frame, tk in enumerate(times if np.any(vel) else times[:1]):
        T = np.eye(4)
        T[:3, 3] = xyz0 + vel * tk
        if item.get("wrap"):
            w = float(item["wrap"])
            T[0, 3] = (T[0, 3] + w / 2) % w - w / 2
        if frame == 0:
            cmds.append(pack(SetTransform(T, node)))
        if np.any(vel):
            anim.at_frame(_Node(node), frame).set_transform(T)
    return cmds


CONTACT_COLOR = 0xD62728    # the contact marker: red where the frame presses on the ground
GROUND_RGBA = (0.55, 0.45, 0.35, 0.35)  # the contact ground: a translucent brown plane


def ground_contacts(mech, scenario: str) -> list[tuple[str, float]]:
    """(frame, ground height [m]) of the GroundContact elements of ``mech`` and of its scenario
    ``scenario`` (rebuilt with its default options; none if it is not one of the mechanism's)."""
    from ..forces import GroundContact
    elements = list((mech.spec.plant_extras(mech) if mech.spec.plant_extras else {}).get("elements", ()))
    if scenario in mech.spec.scenarios:
        try:
            elements += list(mech.spec.scenario(scenario, mech).elements)
        except ZooError:  # a scenario that cannot be rebuilt with its defaults: no contact drawn
            pass
    return [(el.frame, float(el.height)) for el in elements if isinstance(el, GroundContact)]


def _contact_commands(model, Q, contacts, centres, radii, root, anim) -> list[str]:
    """Per ground contact: a translucent ground plane at its height (a square twice the scene's
    reach), and a red disc under the contact frame, shown (scale 1) at the frames where the frame
    is at or below the ground and hidden (scale 0) where it is above."""
    if not contacts or len(centres) == 0:
        return []
    cmds = []
    lo, hi = (centres - radii[:, None]).min(axis=0), (centres + radii[:, None]).max(axis=0)
    size = float(np.max(hi - lo))
    color, opacity = _color(GROUND_RGBA)
    points = trace_points(model, Q, [frame for frame, _ in contacts])
    for k, (frame, height) in enumerate(contacts):
        plane = MPath(root + (f"ground_{k}",))
        thick = 0.002 * size
        material = mg.MeshLambertMaterial(color=color, opacity=opacity, transparent=True)
        cmds.append(pack(SetObject(mg.Box([2 * size, 2 * size, thick]), material, plane)))
        T = np.eye(4)
        T[:3, 3] = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, height - thick / 2]
        cmds.append(pack(SetTransform(T, plane)))
        marker = MPath(root + (f"contact_{frame}",))
        disc = mg.Cylinder(thick * 2, 0.03 * size)
        cmds.append(pack(SetObject(disc, mg.MeshLambertMaterial(color=CONTACT_COLOR), marker)))
        for n, p in enumerate(points[frame]):
            M = _Y_TO_Z.copy()   # the disc's axis (meshcat's y) along the world z
            M[:3, 3] = [p[0], p[1], height + thick]
            on = p[2] <= height
            node = anim.at_frame(_Node(marker), n)
            node.set_transform(M)
            node.set_property("scale", "vector3", [1.0, 1.0, 1.0] if on else [1e-6, 1e-6, 1e-6])
            if n == 0:
                cmds.append(pack(SetTransform(M, marker)))
    return cmds



class _Node:
    """What meshcat's Animation.at_frame needs of a visualizer: a path."""

    def __init__(self, path):
        self.path = path

