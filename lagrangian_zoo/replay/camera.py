"""Where a replay's camera stands and the floor grid under the scene: the scene is moved so that the
centre of its box over the whole trajectory sits at the origin, and the camera is placed along a
fixed direction at the distance where every shape is in view."""
from __future__ import annotations

import numpy as np
from meshcat.commands import SetObject, SetProperty, SetTransform
import meshcat.geometry as mg
from meshcat.path import Path as MPath

from .shapes import pack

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
    return [pack(SetObject(lines, path=MPath(FLOOR))), pack(SetTransform(shift, MPath(FLOOR))),
            pack(SetProperty("visible", False, MPath(("Grid",))))]


# meshcat's default camera (viewer/dist/main.min.js, Viewer.create_camera): THREE.PerspectiveCamera(75,
# aspect, 0.01, 100), i.e. a 75 deg vertical field of view, at /Cameras/default/rotated/<object> under
# a fixed Rx(pi/2) (three.js is y-up). Its OrbitControls never set a target, so the camera always
# looks at the world origin (Object3D.lookAt takes world coordinates): the scene is moved so that the
# centre of its box sits there, rather than the camera.
CAMERA_FOV_DEG = 75.0
CAMERA_ROTATED = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)  # Rx(pi/2)
VIEW_FROM = np.array([1.0, -0.8, 0.6]) / np.linalg.norm([1.0, -0.8, 0.6])  # origin -> camera, world z up
MIN_DISTANCE = 0.05  # [m] the camera never closer to the centre than this (meshcat's near plane is 0.01 m)
FILL = 0.9  # the scene fills 90 % of the half-height (a small margin); wider windows show more sideways


def camera_axes(direction=VIEW_FROM) -> tuple[np.ndarray, np.ndarray]:
    """(right, up): the screen's axes in the world of a camera at ``direction`` looking at the
    origin with world z up (meshcat's camera keeps z up: its OrbitControls orbit about z)."""
    right = np.cross(-direction, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    return right, np.cross(right, -direction)


def camera_distance(centres, radii, half_angle: float, direction=VIEW_FROM, aspect: float = 1.0) -> float:
    """Smallest distance [m] from the origin along ``direction`` at which a camera looking at the
    origin sees every sphere (centre, radius; points with radius 0) whole in a window of width /
    height ``aspect`` whose vertical half-angle is ``half_angle`` [rad] (the horizontal one has
    tan = aspect tan(half_angle)). The default aspect 1 is the view of any window at least as wide
    as tall.

    A sphere at c is inside the side plane x = a tan(alpha) iff a tan(alpha) - x >= r / cos(alpha),
    with a = d - c.u its depth and x its screen coordinate (c.right, and likewise -x, +-y): linear
    in d, so d is the largest of the four bounds over all spheres."""
    fit = camera_fit(centres, radii, np.tan(half_angle), direction)
    return fit_distance(fit, aspect)


def camera_fit(centres, radii, tan_half: float, direction=VIEW_FROM) -> dict:
    """What places the camera for any window shape (``fit_distance``; the page does the same in
    JavaScript at load, ``PAGE_FIT_JS``): the bound of the up-down fit, and the (depth, sideways
    offset, radius) of the spheres that can bound the sideways fit for some aspect (those no other
    sphere is deeper, further sideways and larger than: the others never set the distance)."""
    c = np.atleast_2d(np.asarray(centres, dtype=float))
    r = np.broadcast_to(np.asarray(radii, dtype=float), (len(c),))
    right, up = camera_axes(direction)
    along = c @ direction
    vertical = float(np.max(along + (np.abs(c @ up) + r * np.hypot(1.0, tan_half)) / tan_half))
    side = np.column_stack([along, np.abs(c @ right), r])
    return {"tan_v": float(tan_half), "vertical": vertical, "sideways": side[sorted(_pareto(side))].tolist()}


def _pareto(side: np.ndarray) -> list[int]:
    """Indices of the rows (depth, sideways offset, radius) that no other row matches or exceeds in
    all three: rows in order of depth (descending), kept while they reach further sideways or are
    larger than every row kept before."""
    order = np.lexsort((-side[:, 1], -side[:, 2], -side[:, 0]))
    keep, best = [], []
    for k in order:
        x, r = side[k, 1], side[k, 2]
        if not any(bx >= x and br >= r for bx, br in best):
            keep.append(int(k))
            best.append((x, r))
    return keep


def fit_distance(fit: dict, aspect: float) -> float:
    """The camera distance [m] of ``camera_fit`` in a window of width / height ``aspect``."""
    t_v = fit["tan_v"]
    t_h = t_v * aspect
    d = fit["vertical"]
    for along, x, r in fit["sideways"]:
        d = max(d, along + (x + r * np.hypot(1.0, t_h)) / t_h)
    return float(d)


# the page: the camera placed for its own window's shape at load (the commands place it for a
# square window, which a wider one shows with room to spare sideways)
PAGE_FIT_JS = """function zooFitCamera() {
  var f = ZOO_META.camera; if (!f) return;
  var aspect = Math.max(window.innerWidth, 1) / Math.max(window.innerHeight, 1);
  var th = f.tan_v * aspect, d = f.vertical;
  for (var k = 0; k < f.sideways.length; k++) {
    var s = f.sideways[k];
    d = Math.max(d, s[0] + (s[1] + s[2] * Math.sqrt(1 + th * th)) / th);
  }
  d = Math.max(d, f.min_distance);
  viewer.set_property(["Cameras", "default", "rotated", "<object>"], "position",
                      [d * f.direction[0], d * f.direction[1], d * f.direction[2]]);
}
zooFitCamera();"""


def page_camera_fit(centres, radii) -> dict | None:
    """The page's ``ZOO_META.camera`` (``PAGE_FIT_JS``): ``camera_fit`` of the shapes about the centre
    of their box, with the fixed view direction in the camera's parent frame; None with no shapes."""
    if len(centres) == 0:
        return None
    lo, hi = (centres - radii[:, None]).min(axis=0), (centres + radii[:, None]).max(axis=0)
    fit = camera_fit(centres - (lo + hi) / 2, radii, FILL * np.tan(np.radians(CAMERA_FOV_DEG) / 2))
    return {**fit, "min_distance": MIN_DISTANCE, "direction": (CAMERA_ROTATED.T @ VIEW_FROM).tolist()}


def _camera_commands(centres, radii, root) -> list[str]:
    """Frame every shape at every frame: move the scene (and the floor, ``_floor_commands``) so that the centre of
    the box of the shapes' points (``shapes.corner_points``: the corners of each shape's own
    box, at every frame) is at the origin, put the camera where every point is in the default field
    of view, and hide the world axes (0.5 m long, they would dwarf a small mechanism)."""
    if len(centres) == 0:
        return []
    lo, hi = (centres - radii[:, None]).min(axis=0), (centres + radii[:, None]).max(axis=0)
    shift = np.eye(4)
    shift[:3, 3] = -(lo + hi) / 2
    half = np.arctan(FILL * np.tan(np.radians(CAMERA_FOV_DEG) / 2))
    d = max(camera_distance(centres + shift[:3, 3], radii, half), MIN_DISTANCE)
    local = CAMERA_ROTATED.T @ (d * VIEW_FROM)  # the camera's position is in its y-up parent frame
    return [pack(SetTransform(shift, MPath(root))),
            pack(SetTransform(np.eye(4), MPath(("Cameras", "default")))),
            pack(SetProperty("position", local.tolist(), MPath(("Cameras", "default", "rotated", "<object>")))),
            pack(SetProperty("visible", False, MPath(("Axes",))))]

