"""Offline replay pages: one self-contained HTML file with meshcat's viewer and the animation.

No meshcat server is started: meshcat's commands (set_object, set_transform, set_animation) are
built with meshcat's own command classes, packed with msgpack exactly as its server would forward
them, and embedded beside meshcat's ``main.min.js``. The page needs no server and no network, and
there is no process or port to clean up. (The live viewer, which does start meshcat's server, is
``lagrangian_zoo.viewer``.) Frames are resampled to ``fps`` so a replay plays at true time and its
size grows with its duration, not with the simulation step. The camera frames every shape at
every frame (see ``_camera_commands``). Mesh geometries (STL, OBJ, DAE) are inlined into the page;
a geometry the page cannot draw is refused with an error naming its link. The floor is a grid at
z = 0 of the world, sized to the mechanism (meshcat's own 20 m grid of 0.5 m squares is hidden: at
the scale of a small mechanism its lines only show near the horizon).
"""
from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import umsgpack
from meshcat.animation import Animation
from meshcat.commands import SetAnimation, SetObject, SetProperty, SetTransform
from meshcat.path import Path as MPath

from .atomic import write_text
from .errors import ZooError
from .trajectory import Trajectory

_Y_TO_Z = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)  # Rx(pi/2)


MESH_FORMATS = {".stl": mg.StlMeshGeometry, ".obj": mg.ObjMeshGeometry, ".dae": mg.DaeMeshGeometry}


def _mesh_shape(go):
    """(meshcat mesh geometry with the file inlined, scale as a 4x4) of a mesh geometry object; None
    if it is not a mesh file the page can draw."""
    path = Path(go.meshPath) if go.meshPath else None
    if path is None or path.suffix.lower() not in MESH_FORMATS or not path.is_file():
        return None
    return MESH_FORMATS[path.suffix.lower()].from_file(str(path)), np.diag([*np.asarray(go.meshScale, float), 1.0])


def _meshcat_shape(geom, go=None):
    """(meshcat geometry, fixed 4x4 correction) for a coal primitive or (with its geometry object
    ``go``) a mesh file; None for shapes the page cannot draw."""
    kind = type(geom).__name__
    if kind.startswith("BVHModel") or kind == "Convex":
        return _mesh_shape(go) if go is not None else None
    if kind == "Box":
        return mg.Box((2 * np.asarray(geom.halfSide)).tolist()), np.eye(4)
    if kind == "Cylinder":  # coal: axis z; meshcat: axis y
        return mg.Cylinder(2 * geom.halfLength, geom.radius), _Y_TO_Z
    if kind == "Sphere":
        return mg.Sphere(geom.radius), np.eye(4)
    if kind == "Capsule":
        return mg.Cylinder(2 * geom.halfLength + 2 * geom.radius, geom.radius), _Y_TO_Z
    return None


def _color(rgba) -> tuple[int, float]:
    r, g, b, a = (float(x) for x in rgba)
    return (int(r * 255) << 16) + (int(g * 255) << 8) + int(b * 255), a


def _pack(cmd) -> str:
    return base64.b64encode(umsgpack.packb(cmd.lower())).decode("ascii")


def resample(model, t, Q, fps: float):
    """Configurations at t = 0, 1/fps, ... by geodesic interpolation (pin.interpolate)."""
    times = np.arange(0.0, t[-1] + 1e-9, 1.0 / fps)
    out = np.empty((len(times), model.nq))
    for k, tk in enumerate(times):
        # the bracketing samples; before t[0] (a file starting late) the first pose is held
        i = int(np.clip(np.searchsorted(t, tk, side="right") - 1, 0, len(t) - 2)) if len(t) > 1 else 0
        if len(t) == 1:
            out[k] = Q[0]
            continue
        alpha = float(np.clip((tk - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0))
        out[k] = pin.interpolate(model, Q[i], Q[i + 1], alpha)
    return times, out


def bounding_radius(geom) -> float:
    """Radius [m] of the smallest sphere about a coal primitive's centre that holds the shape.

    Written out because coal's ``aabb_radius`` is that of the shape's axis-aligned box, looser for a
    cylinder (sqrt(2 r^2 + h^2) instead of sqrt(r^2 + h^2)); 0 for shapes the replay does not draw."""
    kind = type(geom).__name__
    if kind == "Box":
        return float(np.linalg.norm(geom.halfSide))
    if kind == "Cylinder":
        return float(np.hypot(geom.radius, geom.halfLength))
    if kind == "Sphere":
        return float(geom.radius)
    if kind == "Capsule":
        return float(geom.halfLength + geom.radius)
    if kind.startswith("BVHModel") or kind == "Convex":   # a mesh, scaled as loaded: the corners of its box
        geom.computeLocalAABB()
        lo, hi = np.asarray(geom.aabb_local.min_), np.asarray(geom.aabb_local.max_)
        return float(np.linalg.norm(np.maximum(np.abs(lo), np.abs(hi))))
    return 0.0


def _link_of(model, go) -> str:
    return model.frames[go.parentFrame].name if go.parentFrame < len(model.frames) else model.names[go.parentJoint]


def trace_points(model, Q, frames) -> dict:
    """{frame name: (N x 3) world positions along the configurations Q} of Pinocchio frames."""
    from .errors import unknown
    data = model.createData()
    ids = {}
    for name in frames:
        if not model.existFrame(name):
            raise unknown("frame to trace", name, [f.name for f in model.frames])
        ids[name] = model.getFrameId(name)
    out = {name: np.zeros((len(Q), 3)) for name in frames}
    for k, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, q)
        for name, fid in ids.items():
            out[name][k] = data.oMf[fid].translation
    return out


COVER_OPACITY = 0.3  # a box that hides other links' shapes from the camera above is drawn this translucent


def covering_boxes(model, gmodel, q) -> set:
    """Indices of the (roughly level) box geometries that hide another link's shape from a camera
    above: that shape (at configuration ``q``) lies inside the box or below it, wholly within its
    footprint (its local x, y extents). A car body over its bogies and wheelsets is one; a link
    stacked on a thinner one, or beside another, is not."""
    data, gdata = model.createData(), gmodel.createData()
    pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
    out = set()
    objects = gmodel.geometryObjects
    for i, go in enumerate(objects):
        if type(go.geometry).__name__ != "Box":
            continue
        half = np.asarray(go.geometry.halfSide)
        inv = gdata.oMg[i].inverse()
        for j, other in enumerate(objects):
            if other.parentJoint == go.parentJoint and other.parentFrame == go.parentFrame:
                continue  # its own link's shapes
            rel = inv.act(gdata.oMg[j])  # the other shape's frame in the box's
            pts = _extent_points(other.geometry) @ rel.rotation.T + rel.translation
            if np.all(np.abs(pts[:, 0]) <= half[0]) and np.all(np.abs(pts[:, 1]) <= half[1]) \
                    and np.all(pts[:, 2] < half[2]) and gdata.oMg[i].rotation[2, 2] > 0.5:
                out.add(i)
                break
    return out


def _extent_points(geom) -> np.ndarray:
    """Points (k x 3, the shape's frame) whose hull holds the shape: a box's corners, else the
    corners of the cube about the bounding sphere."""
    half = np.asarray(geom.halfSide) if type(geom).__name__ == "Box" else np.full(3, bounding_radius(geom))
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return signs * half


RAIL_RGBA = (0.55, 0.55, 0.6, 1.0)
RAIL_RADIUS_FRACTION = 0.5  # of the slider's thinnest cylinder (a guide rod inside a tube)


def add_slider_rails(model, gmodel) -> list[str]:
    """Draw the guide of every prismatic joint that slides one visible link on another (a payload
    on its actuator): a thin cylinder on the parent along the joint's axis over its stroke [lower,
    upper]. Without it, a slider out along its stroke looks detached. Returns the rails' names."""
    import coal
    added = []
    for jid in range(1, model.njoints):
        short = model.joints[jid].shortname()
        axis = {"JointModelPX": (1, 0, 0), "JointModelPY": (0, 1, 0), "JointModelPZ": (0, 0, 1)}.get(short)
        if axis is None and short == "JointModelPrismaticUnaligned":
            axis = tuple(model.joints[jid].extract().axis)
        if axis is None:
            continue
        parent = model.parents[jid]
        own = [go for go in gmodel.geometryObjects if go.parentJoint == jid]
        on_parent = [go for go in gmodel.geometryObjects if go.parentJoint == parent]
        i = model.joints[jid].idx_q
        lo, hi = float(model.lowerPositionLimit[i]), float(model.upperPositionLimit[i])
        if not own or not on_parent or not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            continue
        radii = [go.geometry.radius for go in own if type(go.geometry).__name__ in ("Cylinder", "Capsule")]
        radius = RAIL_RADIUS_FRACTION * min(radii) if radii else 0.02 * (hi - lo)
        a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        R = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), a).toRotationMatrix()
        placement = model.jointPlacements[jid] * pin.SE3(R, a * (lo + hi) / 2)
        name = f"rail_{model.names[jid]}"
        go = pin.GeometryObject(name, parent, placement, coal.Cylinder(radius, hi - lo))
        go.meshColor = np.array(RAIL_RGBA)
        gmodel.addGeometryObject(go)
        added.append(name)
    return added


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
    gdata = gmodel.createData()
    data = model.createData()
    root = ("meshcat", "zoo")
    cmds = []
    shapes = []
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
        cmds.append(_pack(SetObject(shape, material, node.append("shape"))))
        cmds.append(_pack(SetTransform(fix, node.append("shape"))))
        shapes.append((i, node, bounding_radius(go.geometry)))
    anim = Animation(default_framerate=fps)
    centres, radii = [], []
    for frame, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
        for i, node, radius in shapes:
            T = np.array(gdata.oMg[i].homogeneous)
            anim.at_frame(_Node(node), frame).set_transform(T)
            centres.append(T[:3, 3])
            radii.append(radius)
            if frame == 0:
                cmds.append(_pack(SetTransform(T, node)))
    for name, pts in trace_points(model, Q, traces).items():
        line = mg.Line(mg.PointsGeometry(pts.T.astype(np.float32)), mg.LineBasicMaterial(color=TRACE_COLOR))
        cmds.append(_pack(SetObject(line, path=MPath(root + (f"trace_{name}",)))))
        centres.extend(pts)
        radii.extend([0.0] * len(pts))
    for item in scene:
        node = MPath(root + (f"scene_{item['name']}",))
        color, opacity = _color(item.get("rgba", (0.6, 0.6, 0.65, 1.0)))
        material = mg.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1)
        cmds.append(_pack(SetObject(mg.Box(list(item["box"])), material, node)))
        xyz0, vel = np.asarray(item["xyz"], dtype=float), np.asarray(item.get("velocity", (0, 0, 0)), dtype=float)
        for frame, tk in enumerate(times if np.any(vel) else times[:1]):
            T = np.eye(4)
            T[:3, 3] = xyz0 + vel * tk
            if item.get("wrap"):
                w = float(item["wrap"])
                T[0, 3] = (T[0, 3] + w / 2) % w - w / 2
            if frame == 0:
                cmds.append(_pack(SetTransform(T, node)))
            if np.any(vel):
                anim.at_frame(_Node(node), frame).set_transform(T)
    cmds.extend(_contact_commands(model, Q, contacts, np.array(centres), np.array(radii), root, anim))
    cmds.extend(_camera_commands(np.array(centres), np.array(radii), root))
    cmds.extend(_floor_commands(np.array(centres), np.array(radii), root))
    cmds.append(_pack(SetAnimation(anim, play=True, repetitions=1000)))
    return cmds


CONTACT_COLOR = 0xD62728    # the contact marker: red where the frame presses on the ground
GROUND_RGBA = (0.55, 0.45, 0.35, 0.35)  # the contact ground: a translucent brown plane


def ground_contacts(mech, scenario: str) -> list[tuple[str, float]]:
    """(frame, ground height [m]) of the GroundContact elements of ``mech`` and of its scenario
    ``scenario`` (rebuilt with its default options; none if it is not one of the mechanism's)."""
    from .forces import GroundContact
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
        cmds.append(_pack(SetObject(mg.Box([2 * size, 2 * size, thick]), material, plane)))
        T = np.eye(4)
        T[:3, 3] = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, height - thick / 2]
        cmds.append(_pack(SetTransform(T, plane)))
        marker = MPath(root + (f"contact_{frame}",))
        disc = mg.Cylinder(thick * 2, 0.03 * size)
        cmds.append(_pack(SetObject(disc, mg.MeshLambertMaterial(color=CONTACT_COLOR), marker)))
        for n, p in enumerate(points[frame]):
            M = _Y_TO_Z.copy()   # the disc's axis (meshcat's y) along the world z
            M[:3, 3] = [p[0], p[1], height + thick]
            on = p[2] <= height
            node = anim.at_frame(_Node(marker), n)
            node.set_transform(M)
            node.set_property("scale", "vector3", [1.0, 1.0, 1.0] if on else [1e-6, 1e-6, 1e-6])
            if n == 0:
                cmds.append(_pack(SetTransform(M, marker)))
    return cmds


FLOOR = ("meshcat", "zoo_floor")
FLOOR_COLOR = 0x8a8a8a


def _nice(x: float) -> float:
    """The 1-2-5 number nearest above x > 0 (grid spacings of 1 cm, 2 cm, 5 cm, 10 cm, ...)."""
    e = 10.0 ** np.floor(np.log10(x))
    return float(next(m * e for m in (1, 2, 5, 10) if m * e >= x * (1 - 1e-12)))


def floor_grid(centres, radii) -> tuple[np.ndarray, float]:
    """Segments (2N x 3, z = 0) of a square grid about the world origin under the shapes, and its
    spacing [m]: half-width 1.5 times the shapes' largest horizontal reach, about 10 squares across."""
    reach = float(np.max(np.linalg.norm(centres[:, :2], axis=1) + radii)) if len(centres) else 1.0
    spacing = _nice(max(3.0 * reach / 10, 1e-3))
    n = int(np.ceil(1.5 * reach / spacing))
    ends = n * spacing
    ticks = np.arange(-n, n + 1) * spacing
    seg = [((t, -ends, 0.0), (t, ends, 0.0)) for t in ticks] + [((-ends, t, 0.0), (ends, t, 0.0)) for t in ticks]
    return np.array(seg, dtype=float).reshape(-1, 3), spacing


def _floor_commands(centres, radii, root) -> list[str]:
    """The floor grid at world z = 0, moved with the scene (same transform as ``root``); meshcat's
    own grid hidden."""
    if len(centres) == 0:
        return []
    pts, _ = floor_grid(centres, radii)
    lo, hi = (centres - radii[:, None]).min(axis=0), (centres + radii[:, None]).max(axis=0)
    shift = np.eye(4)
    shift[:3, 3] = -(lo + hi) / 2       # as in _camera_commands: the scene box centred at the origin
    lines = mg.LineSegments(mg.PointsGeometry(pts.T), mg.LineBasicMaterial(color=FLOOR_COLOR))
    return [_pack(SetObject(lines, path=MPath(FLOOR))), _pack(SetTransform(shift, MPath(FLOOR))),
            _pack(SetProperty("visible", False, MPath(("Grid",))))]


# meshcat's default camera (viewer/dist/main.min.js, Viewer.create_camera): THREE.PerspectiveCamera(75,
# aspect, 0.01, 100), i.e. a 75 deg vertical field of view, at /Cameras/default/rotated/<object> under
# a fixed Rx(pi/2) (three.js is y-up). Its OrbitControls never set a target, so the camera always
# looks at the world origin (Object3D.lookAt takes world coordinates): the scene is moved so that the
# centre of its box sits there, rather than the camera.
CAMERA_FOV_DEG = 75.0
CAMERA_ROTATED = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)  # Rx(pi/2)
VIEW_FROM = np.array([1.0, -0.8, 0.6]) / np.linalg.norm([1.0, -0.8, 0.6])  # origin -> camera, world z up
FILL = 0.9  # the scene fills 90 % of the half-height (a small margin); wider windows show more sideways


def camera_distance(centres, radii, half_angle: float, direction=VIEW_FROM) -> float:
    """Smallest distance [m] from the origin along ``direction`` at which a camera looking at the
    origin sees every sphere (centre, radius) whole inside its view cone of ``half_angle`` [rad].

    A sphere at c is inside the cone of apex d u and axis -u iff a sin(alpha) - rho cos(alpha) >= r,
    with a = d - c.u its depth and rho = |c - (c.u) u| its distance from the axis: linear in d."""
    c = np.atleast_2d(centres)
    along = c @ direction
    rho = np.linalg.norm(c - np.outer(along, direction), axis=1)
    need = (np.asarray(radii) + rho * np.cos(half_angle)) / np.sin(half_angle) + along
    return float(need.max())


def _camera_commands(centres, radii, root) -> list[str]:
    """Frame every shape at every frame: move the scene (and the floor, ``_floor_commands``) so that the centre of
    the shapes' box is at the origin, put the camera where the whole box fits the default field of
    view, and hide the world axes (0.5 m long, they would dwarf a small mechanism)."""
    if len(centres) == 0:
        return []
    lo, hi = (centres - radii[:, None]).min(axis=0), (centres + radii[:, None]).max(axis=0)
    shift = np.eye(4)
    shift[:3, 3] = -(lo + hi) / 2
    half = np.arctan(FILL * np.tan(np.radians(CAMERA_FOV_DEG) / 2))
    d = max(camera_distance(centres + shift[:3, 3], radii, half), 0.05)
    local = CAMERA_ROTATED.T @ (d * VIEW_FROM)  # the camera's position is in its y-up parent frame
    return [_pack(SetTransform(shift, MPath(root))),
            _pack(SetTransform(np.eye(4), MPath(("Cameras", "default")))),
            _pack(SetProperty("position", local.tolist(), MPath(("Cameras", "default", "rotated", "<object>")))),
            _pack(SetProperty("visible", False, MPath(("Axes",))))]


class _Node:
    """What meshcat's Animation.at_frame needs of a visualizer: a path."""

    def __init__(self, path):
        self.path = path


PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{title}</title>
<style>body{{margin:0}} #meshcat-pane{{width:100vw;height:100vh;overflow:hidden}}
#zoo-caption{{position:absolute;left:8px;bottom:8px;font:13px sans-serif;color:#222;
background:rgba(255,255,255,.75);padding:4px 8px;border-radius:4px}}</style></head>
<body><div id="meshcat-pane"></div><div id="zoo-caption">{caption}</div>
<script>{mainjs}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var ZOO_META = {meta};
var ZOO_COMMANDS = {commands};
function zooBytes(s) {{ var b = atob(s), a = new Uint8Array(b.length);
  for (var i = 0; i < b.length; i++) a[i] = b.charCodeAt(i); return a; }}
for (var k = 0; k < ZOO_COMMANDS.length; k++) viewer.handle_command_bytearray(zooBytes(ZOO_COMMANDS[k]));
</script></body></html>
"""


def replay_html(traj: Trajectory, fps: float = 30.0, mech=None) -> str:
    """The replay page of a trajectory as text."""
    from .mechanism import load

    if not (np.isfinite(fps) and 1 <= fps <= 240):
        raise ZooError(f"fps = {fps!r} is not allowed; use 1 to 240 frames per second")
    if mech is None:
        mech = load(traj.mechanism, variant=traj.variant or "consistent", **_overrides_of(traj))
    model = mech.model
    if traj.t[-1] < 0:
        raise ZooError(f"the trajectory ends at t = {traj.t[-1]:g} s; a replay runs from t = 0")
    if traj.q.shape[1] != model.nq:
        raise ZooError(f"trajectory q has {traj.q.shape[1]} columns; {mech.name} has nq = {model.nq}")
    if list(traj.joint_names) != mech.joint_names:
        raise ZooError(f"the trajectory's joints {list(traj.joint_names)} are not those of {mech.name} "
                       f"{mech.joint_names}: it was not recorded on this model")
    check_on_manifold(model, traj, mech.name)
    check_frames(traj.t[-1], fps)
    gmodel = visual_model(mech)
    add_slider_rails(model, gmodel)
    times, Q = resample(model, traj.t, traj.q, fps)
    scene = mech.spec.scene(mech) if mech.spec.scene is not None else ()
    cmds = scene_commands(model, gmodel, times, Q, fps, traces=getattr(mech.spec, "replay_traces", ()), scene=scene,
                          contacts=ground_contacts(mech, traj.scenario))
    mainjs = (Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js").read_text(encoding="utf-8")
    title = f"{traj.mechanism} / {traj.scenario}"
    # meshcat's GUI (main.min.js, Animator.load): button "Open Controls", folder "Animations" >
    # "default" with play, pause, reset and a "time" slider
    caption = html.escape(f"lagrangian-zoo: {title} ({traj.t[-1]:.3g} s, {traj.variant}, {traj.integrator}); plays "
                          "automatically, looping; Open Controls > Animations > default to pause, "
                          "reset or scrub (time)")
    # every text here may come from a trajectory file: JSON made safe for a <script> block
    meta = script_json({"mechanism": traj.mechanism, "variant": traj.variant, "scenario": traj.scenario,
                        "integrator": traj.integrator, "duration": float(traj.t[-1]), "fps": fps,
                        "frames": len(times), "joint_names": list(traj.joint_names),
                        "coordinate_names": list(traj.coordinate_names), "input_names": list(traj.input_names),
                        "params": {k: float(v) for k, v in mech.params.items()}})
    return PAGE.format(title=html.escape(title), caption=caption, mainjs=mainjs.replace("</script>", "<\\/script>"),
                       meta=meta, commands=script_json(cmds))


MANIFOLD_TOL = 1e-6   # |norm - 1| of a quaternion or (cos, sin) pair: RK4 on the manifold keeps ~1e-15;
#                      a saved file rounded to float32 ~1e-7; beyond this the bodies would be drawn distorted
MAX_FRAMES = 200_000  # ~1.9 h at 30 fps; every frame is a set of transforms held in the page (~1 kB)


def check_on_manifold(model, traj, name: str) -> None:
    """Every recorded configuration on the configuration manifold (unit quaternions, unit (cos, sin)
    pairs) within MANIFOLD_TOL; else a ZooError naming the first sample that is not."""
    for k, q in enumerate(traj.q):
        if not pin.isNormalized(model, q, MANIFOLD_TOL):
            raise ZooError(f"the trajectory's configuration {k} (t = {traj.t[k]:g} s) is not on {name}'s "
                           f"configuration manifold (unit quaternions, unit (cos, sin) pairs, to {MANIFOLD_TOL:g}); "
                           f"the file was not written by simulate or was edited")


def check_frames(duration: float, fps: float) -> None:
    frames = float(duration) * fps
    if not frames <= MAX_FRAMES:
        raise ZooError(f"the trajectory lasts {duration:g} s: {frames:.3g} frames at {fps:g} fps, more than "
                       f"{MAX_FRAMES:,}; lower --fps or replay a shorter trajectory")


def script_json(obj) -> str:
    """JSON text that is safe inside an HTML <script> block: '<', '>' and '&' written as \\u003c,
    \\u003e, \\u0026 (the same string to JSON and JavaScript), so no text can close the block
    (``</script>``), open a comment (``<!--``) or form an entity; U+2028/U+2029 are already escaped by
    ``ensure_ascii``. NaN and inf are refused (not JSON)."""
    text = json.dumps(obj, ensure_ascii=True, allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def visual_model(mech) -> pin.GeometryModel:
    """The URDF's visual geometries; mesh files resolved as Pinocchio does (``package://<name>/...``
    under the robots folder). A mesh that cannot be read is a ZooError naming its link."""
    from .paths import robots_dir
    try:
        return pin.buildGeomFromUrdfString(mech.model, mech.urdf, pin.GeometryType.VISUAL,
                                           package_dirs=[str(robots_dir())])
    except (ValueError, RuntimeError) as exc:
        import xml.dom.minidom
        doc = xml.dom.minidom.parseString(mech.urdf)
        for link in doc.getElementsByTagName("link"):
            for visual in link.getElementsByTagName("visual"):
                for mesh in visual.getElementsByTagName("mesh"):
                    name = mesh.getAttribute("filename")
                    if name and name in str(exc):
                        raise ZooError(f"link {link.getAttribute('name')!r}: its visual mesh {name!r} cannot be "
                                       "read for the replay (missing, or not a mesh file); give an existing "
                                       "STL, OBJ or DAE file") from None
        raise ZooError(f"{mech.name}: the URDF's visual geometry cannot be loaded for the replay: "
                       f"{'; '.join(str(exc).split(chr(10)))}") from None


def _overrides_of(traj: Trajectory) -> dict:
    """Parameters as saved, minus those equal to the defaults (derived ones must stay derived)."""
    from .mechanisms import get

    spec = get(traj.mechanism)
    defaults = spec.resolve({})
    return {k: v for k, v in traj.params.items() if k in defaults and v != defaults[k]}


def html_path(path) -> Path:
    """``path`` as a Path if it names a web page (.html or .htm); a ZooError otherwise."""
    path = Path(path)
    if path.suffix.lower() not in (".html", ".htm"):
        raise ZooError(f"replay file {path} must end in .html (or .htm): a replay is a web page")
    return path


def write_replay(traj: Trajectory, path, fps: float = 30.0, mech=None) -> dict:
    """Write the replay page of ``traj`` to ``path`` (.html or .htm); frames, fps and size in bytes."""
    path = html_path(path)
    text = replay_html(traj, fps=fps, mech=mech)
    write_text(path, text)
    frames = len(np.arange(0.0, traj.t[-1] + 1e-9, 1.0 / fps))  # as resample() makes them
    return {"frames": frames, "fps": fps, "bytes": len(text.encode("utf-8"))}
