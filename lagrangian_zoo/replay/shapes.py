"""What a replay draws for each shape: meshcat geometries of coal primitives and mesh files, their
bounding radii, the boxes that hide other links (drawn translucent), the guide rails of sliders, and
traced frame paths. Commands are packed as meshcat's server would forward them (``pack``)."""
from __future__ import annotations

import base64
from pathlib import Path

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import umsgpack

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


def pack(cmd) -> str:
    return base64.b64encode(umsgpack.packb(cmd.lower())).decode("ascii")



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


def local_box(geom) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) corners [m] of the box about a coal primitive or mesh in its own frame (a
    cylinder's and capsule's axis is z); both 0 for shapes the replay does not draw."""
    kind = type(geom).__name__
    if kind == "Box":
        half = np.asarray(geom.halfSide, dtype=float)
    elif kind == "Cylinder":
        half = np.array([geom.radius, geom.radius, geom.halfLength])
    elif kind == "Sphere":
        half = np.full(3, geom.radius)
    elif kind == "Capsule":
        half = np.array([geom.radius, geom.radius, geom.halfLength + geom.radius])
    elif kind.startswith("BVHModel") or kind == "Convex":   # a mesh, scaled as loaded
        geom.computeLocalAABB()
        return np.asarray(geom.aabb_local.min_, dtype=float), np.asarray(geom.aabb_local.max_, dtype=float)
    else:
        half = np.zeros(3)
    return -half, half


def corner_points(geom) -> np.ndarray:
    """The 8 corners (8 x 3, the shape's frame) of ``local_box``: their hull holds the shape, so a
    camera that sees them sees the shape (tighter than its bounding sphere for a long rod or a
    flat plate, which is what made a thin pendulum small in its replay)."""
    lo, hi = local_box(geom)
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def _link_of(model, go) -> str:
    return model.frames[go.parentFrame].name if go.parentFrame < len(model.frames) else model.names[go.parentJoint]


def trace_points(model, Q, frames) -> dict:
    """{frame name: (N x 3) world positions along the configurations Q} of Pinocchio frames."""
    from ..errors import unknown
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

