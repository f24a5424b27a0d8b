"""Offline replay pages: one self-contained HTML file with meshcat's viewer and the animation.

No meshcat server is started: meshcat's commands (set_object, set_transform, set_animation) are
built with meshcat's own command classes, packed with msgpack exactly as its server would forward
them, and embedded beside meshcat's ``main.min.js``. The page needs no server and no network, and
there is no process or port to clean up. (The live viewer, which does start meshcat's server, is
``lagrangian_zoo.viewer``.) Frames are resampled to ``fps`` so a replay plays at true time and its
size grows with its duration, not with the simulation step.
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

from .errors import ZooError
from .trajectory import Trajectory

_Y_TO_Z = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)  # Rx(pi/2)


def _meshcat_shape(geom):
    """(meshcat geometry, fixed 4x4 correction) for a coal primitive; None for unsupported shapes."""
    kind = type(geom).__name__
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
        i = min(int(np.searchsorted(t, tk, side="right")) - 1, len(t) - 2) if len(t) > 1 else 0
        if len(t) == 1:
            out[k] = Q[0]
            continue
        alpha = float(np.clip((tk - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0))
        out[k] = pin.interpolate(model, Q[i], Q[i + 1], alpha)
    return times, out


def scene_commands(model, gmodel, times, Q, fps: float) -> list[str]:
    """meshcat commands (base64 msgpack) for the objects and their animation."""
    gdata = gmodel.createData()
    data = model.createData()
    root = ("meshcat", "zoo")
    cmds = []
    shapes = []
    for i, go in enumerate(gmodel.geometryObjects):
        made = _meshcat_shape(go.geometry)
        if made is None:
            continue
        shape, fix = made
        color, opacity = _color(go.meshColor)
        material = mg.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1)
        node = MPath(root + (f"g{i}_{go.name}",))
        cmds.append(_pack(SetObject(shape, material, node.append("shape"))))
        cmds.append(_pack(SetTransform(fix, node.append("shape"))))
        shapes.append((i, node))
    anim = Animation(default_framerate=fps)
    centres = []
    for frame, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
        for i, node in shapes:
            T = np.array(gdata.oMg[i].homogeneous)
            anim.at_frame(_Node(node), frame).set_transform(T)
            centres.append(T[:3, 3])
            if frame == 0:
                cmds.append(_pack(SetTransform(T, node)))
    cmds.extend(_camera_commands(np.array(centres)))
    cmds.append(_pack(SetAnimation(anim, play=True, repetitions=1000)))
    return cmds


def _camera_commands(points) -> list[str]:
    """Aim meshcat's default camera at the scene's bounding box (its defaults suit a ~10 m scene)
    and hide the world axes, which would dwarf a 0.5 m mechanism."""
    if len(points) == 0:
        return []
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = (lo + hi) / 2
    d = max(float(np.linalg.norm(hi - lo)), 0.2) * 1.2
    target = np.eye(4)
    target[:3, 3] = centre
    # the camera's own position is in meshcat's y-up frame under /Cameras/default/rotated
    return [_pack(SetTransform(target, MPath(("Cameras", "default")))),
            _pack(SetProperty("position", [d, 0.6 * d, 0.8 * d], MPath(("Cameras", "default", "rotated", "<object>")))),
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
    if traj.q.shape[1] != model.nq:
        raise ZooError(f"trajectory q has {traj.q.shape[1]} columns; {mech.name} has nq = {model.nq}")
    gmodel = pin.buildGeomFromUrdfString(model, mech.urdf, pin.GeometryType.VISUAL)
    times, Q = resample(model, traj.t, traj.q, fps)
    cmds = scene_commands(model, gmodel, times, Q, fps)
    mainjs = (Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js").read_text(encoding="utf-8")
    title = f"{traj.mechanism} / {traj.scenario}"
    caption = html.escape(f"lagrangian-zoo: {title} ({traj.t[-1]:.3g} s, {traj.integrator}); "
                          "Animations > default > play in the controls")
    meta = json.dumps({"mechanism": traj.mechanism, "scenario": traj.scenario, "duration": float(traj.t[-1]),
                       "fps": fps, "frames": len(times)})
    return PAGE.format(title=html.escape(title), caption=caption, mainjs=mainjs.replace("</script>", "<\\/script>"),
                       meta=meta, commands=json.dumps(cmds))


def _overrides_of(traj: Trajectory) -> dict:
    """Parameters as saved, minus those equal to the defaults (derived ones must stay derived)."""
    from .mechanisms import get

    spec = get(traj.mechanism)
    defaults = spec.resolve({})
    return {k: v for k, v in traj.params.items() if k in defaults and v != defaults[k]}


def write_replay(traj: Trajectory, path, fps: float = 30.0, mech=None) -> dict:
    text = replay_html(traj, fps=fps, mech=mech)
    Path(path).write_text(text, encoding="utf-8")
    frames = int(np.floor(traj.t[-1] * fps + 1e-9)) + 1
    return {"frames": frames, "fps": fps, "bytes": len(text.encode("utf-8"))}
