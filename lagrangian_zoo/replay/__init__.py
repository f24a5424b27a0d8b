"""Offline replay pages: one self-contained HTML file with meshcat's viewer and the animation.

No meshcat server is started: meshcat's commands (set_object, set_transform, set_animation) are
built with meshcat's own command classes, packed with msgpack exactly as its server would forward
them, and embedded beside meshcat's ``main.min.js``. The page needs no server and no network, and
there is no process or port to clean up. (The live viewer, which does start meshcat's server, is
``lagrangian_zoo.viewer``.) Frames are resampled to ``fps`` so a replay plays at true time and its
size grows with its duration, not with the simulation step. The camera frames every shape at
every frame (see ``lagrangian_zoo.replay.camera``). Mesh geometries (STL, OBJ, DAE) are inlined into the page;
a geometry the page cannot draw is refused with an error naming its link. The floor is a grid at
z = 0 of the world, sized to the mechanism (meshcat's own 20 m grid of 0.5 m squares is hidden: at
the scale of a small mechanism its lines only show near the horizon).
"""
from __future__ import annotations

import html
import json
from pathlib import Path

import meshcat
import numpy as np
import pinocchio as pin

from ..atomic import write_text
from ..errors import ZooError
# re-exported: the scene's parts lived here before (tests and scripts import them from lagrangian_zoo.replay)
from .camera import PAGE_FIT_JS, camera_distance, floor_grid, page_camera_fit  # noqa: F401
from .scene import framed_points, ground_contacts, scene_commands
from .shapes import add_slider_rails, bounding_radius, covering_boxes, trace_points  # noqa: F401
from ..trajectory import Trajectory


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
{fitjs}
</script></body></html>
"""


def replay_html(traj: Trajectory, fps: float = 30.0, mech=None) -> str:
    """The replay page of a trajectory as text."""
    from ..mechanism import load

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
    traces = getattr(mech.spec, "replay_traces", ())
    cmds = scene_commands(model, gmodel, times, Q, fps, traces=traces, scene=scene,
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
                        "params": {k: float(v) for k, v in mech.params.items()},
                        "camera": page_camera_fit(*framed_points(model, gmodel, Q, traces))})
    return PAGE.format(title=html.escape(title), caption=caption, mainjs=mainjs.replace("</script>", "<\\/script>"),
                       meta=meta, commands=script_json(cmds), fitjs=PAGE_FIT_JS)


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
    from ..paths import robots_dir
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
    from ..mechanisms import get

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
