"""Trajectory files round-trip; replay pages are self-contained and small."""
import base64
import html
import json
import re

import numpy as np
import pytest
import umsgpack

from lagrangian_zoo.replay import replay_html, write_replay
from lagrangian_zoo.trajectory import ARRAY_FIELDS, Trajectory


def test_npz_round_trip(torque_test, tmp_path):
    path = torque_test.save(tmp_path / "t.npz")
    back = Trajectory.load(path)
    for k in ARRAY_FIELDS:
        np.testing.assert_array_equal(getattr(back, k), getattr(torque_test, k))
    assert back.params == torque_test.params
    assert back.joint_names == ["joint1", "joint2", "joint3"]
    assert (back.mechanism, back.scenario, back.integrator) == ("rotary_pendulum", "paper_torque_test", "rk4")
    with np.load(path, allow_pickle=False) as z:  # plain arrays, no pickles
        assert {"t", "q", "v", "tau", "energy", "joint_names", "mechanism", "params"} <= set(z.files)


def test_npz_round_trip_keeps_every_metadata_field(tmp_path):
    """Non-default metadata (variant, dt, names) must survive: load() has defaults that would hide a
    field dropped on save."""
    import lagrangian_zoo as lz
    mech = lz.load("rotary_pendulum", variant="paper_assumptions", m3=0.05)
    tr = lz.run_scenario(mech, "passive", t_final=0.05, dt=7e-4)
    back = Trajectory.load(tr.save(tmp_path / "m.npz"))
    for k in ("variant", "scenario", "integrator", "mechanism", "dt", "joint_names", "coordinate_names",
              "input_names", "params"):
        assert getattr(back, k) == getattr(tr, k), k
    assert back.variant == "paper_assumptions" and back.dt == 7e-4 and back.params["m3"] == 0.05


def _commands(page):
    blob = re.search(r"var ZOO_COMMANDS = (\[.*?\]);", page, re.S).group(1)
    return [umsgpack.unpackb(base64.b64decode(c)) for c in json.loads(blob)]


def test_replay_is_self_contained_and_small(torque_test, tmp_path):
    info = write_replay(torque_test, tmp_path / "r.html", fps=30)
    page = (tmp_path / "r.html").read_text()
    assert info["bytes"] < 3e6
    assert "MeshCat.Viewer" in page and "viewer.connect" not in page
    # no external resource: no src= or href= pointing anywhere, no websocket
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//|ws:)""", page)
    cmds = _commands(page)
    anim = [c for c in cmds if c["type"] == "set_animation"]
    assert len(anim) == 1
    clips = anim[0]["animations"]
    # 2 s at 30 fps: frames 0..60 for every animated geometry, played at the clip's own fps
    for clip in clips:
        assert clip["clip"]["fps"] == 30
        keys = clip["clip"]["tracks"][0]["keys"]
        assert [k["time"] for k in keys] == list(range(61))
    objects = [c for c in cmds if c["type"] == "set_object" and c["path"] != "/meshcat/zoo_floor"]
    assert len(objects) == 4  # base, two arms, pendulum (and the floor)


def test_replay_pendulum_tip_follows_the_state(torque_test):
    """The pendulum geometry's animated position is its pivot-to-centre placement at each frame:
    compare with forward kinematics computed independently from the paper coordinates."""
    cmds = _commands(replay_html(torque_test, fps=10))
    clips = {c["path"]: c["clip"] for c in cmds[-1]["animations"]}
    pend = next(v for k, v in clips.items() if "pendulum" in k)
    pos = {k["time"]: np.array(k["value"]) for k in pend["tracks"][0]["keys"]}
    p = torque_test.params
    for frame in (0, 10, 20):
        i = int(np.argmin(np.abs(torque_test.t - frame / 10)))
        q1, q2, q3 = torque_test.p[i]
        phi = q1 + q2
        pivot = p["L1"] * np.array([np.cos(q1), np.sin(q1), 0]) + p["L2"] * np.array([np.cos(phi), np.sin(phi), 0])
        pivot[2] += 0.02  # display offset of arm 2 (xacro dz)
        n = np.array([-np.sin(phi), np.cos(phi), 0])
        centre = pivot + p["L3"] / 2 * (-np.sin(q3) * n + np.array([0, 0, np.cos(q3)]))
        np.testing.assert_allclose(pos[frame], centre, atol=1e-9)


def test_replay_orientation_and_interpolation(torque_test):
    """Frame k at t = k/fps between samples: the pendulum's animated pose, times the fixed shape
    correction, must map meshcat's cylinder axis (y) onto the rod axis given by Pinocchio's
    interpolated configuration (pin.interpolate between the bracketing samples)."""
    import pinocchio as pin
    from meshcat.transformations import quaternion_matrix

    import lagrangian_zoo as lz
    fps = 30.0
    cmds = _commands(replay_html(torque_test, fps=fps))
    clips = {c["path"]: c["clip"] for c in cmds[-1]["animations"]}
    path = next(k for k in clips if "pendulum" in k)
    tracks = {tr["name"]: {k["time"]: np.array(k["value"]) for k in tr["keys"]} for tr in clips[path]["tracks"]}
    shape_fix = next(c for c in cmds if c["type"] == "set_transform" and c["path"] == path + "/shape")
    fix = np.array(shape_fix["matrix"]).reshape(4, 4).T
    mech = lz.load("rotary_pendulum")
    model, data = mech.model, mech.model.createData()
    fid = model.getFrameId("pendulum")
    for frame in (1, 7, 31):  # t = 1/30 s etc.: between the 1 ms samples' grid points
        t = frame / fps
        i = int(np.searchsorted(torque_test.t, t, side="right")) - 1
        alpha = (t - torque_test.t[i]) / (torque_test.t[i + 1] - torque_test.t[i])
        q = pin.interpolate(model, torque_test.q[i], torque_test.q[i + 1], alpha)
        pin.framesForwardKinematics(model, data, q)
        rod_axis = data.oMf[fid].rotation[:, 2]
        x, y, z, w = tracks[".quaternion"][frame]
        R = quaternion_matrix([w, x, y, z])[:3, :3] @ fix[:3, :3]
        np.testing.assert_allclose(R @ [0, 1, 0], rod_axis, atol=1e-9)


def test_replay_rejects_bad_fps(torque_test):
    from lagrangian_zoo.errors import ZooError
    with pytest.raises(ZooError, match="fps = 0"):
        replay_html(torque_test, fps=0)


# ---------------------------------------------------------------- camera framing and caption

def _main_js():
    from pathlib import Path

    import meshcat
    return (Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js").read_text(encoding="utf-8")


def _matrix(cmds, path):
    """The 4x4 of the last set_transform on ``path`` (meshcat sends column-major); identity if none."""
    found = [c for c in cmds if c["type"] == "set_transform" and c["path"] == path]
    return np.array(found[-1]["matrix"]).reshape(4, 4).T if found else np.eye(4)


def _still(p0, t_final=0.3):
    """The passive scenario (no input, no friction) released at rest at the equilibrium p0."""
    import dataclasses

    import lagrangian_zoo as lz
    mech = lz.load("rotary_pendulum")
    return lz.run_scenario(mech, dataclasses.replace(mech.spec.scenario("passive", mech), p0=p0, t_final=t_final))


@pytest.fixture(scope="module")
def framed_trajectories(torque_test):
    import lagrangian_zoo as lz
    return {"paper_torque_test": torque_test,
            "swing_up_and_balance": lz.run_scenario("rotary_pendulum", "swing_up_and_balance",
                                                    options={"t_final": 2.0}),
            "still upright": _still([0.0, 0.0, 0.0]), "still hanging": _still([0.0, 0.0, np.pi])}


def _corners(g) -> np.ndarray:
    """The 8 corners of a meshcat geometry's own box (three.js: a cylinder's axis is y)."""
    if g["type"] == "BoxGeometry":
        half = np.array([g["width"], g["height"], g["depth"]]) / 2
    elif g["type"] == "CylinderGeometry":
        half = np.array([g["radiusTop"], g["height"] / 2, g["radiusTop"]])
    else:
        assert g["type"] == "SphereGeometry"
        half = np.full(3, g["radius"])
    return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half


def _rotation(quat_xyzw) -> np.ndarray:
    x, y, z, w = quat_xyzw
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _camera_model():
    """(tan of meshcat's vertical half field of view, its camera's parent rotation): parsed from
    main.min.js, a PerspectiveCamera under a fixed Rx(pi/2) looking at the world origin (its
    OrbitControls target is never moved)."""
    js = _main_js()
    fov = float(re.search(r"create_camera\(\)\{.*?new THREE\.PerspectiveCamera\(([\d.]+),", js).group(1))
    assert 'makeRotationX(Math.PI/2),this.set_transform(["Cameras","default","rotated"]' in js
    assert "controls.target" not in js  # the camera keeps looking at the world origin
    return np.tan(np.radians(fov) / 2), np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)


def _framed_points(cmds) -> np.ndarray:
    """World points whose hull holds every shape at every frame: the 8 corners of each shape's own
    box (sizes from the set_object geometry: meshcat's box/cylinder/sphere fields; the shape's fixed
    transform from its set_transform), posed by the animation's position and quaternion tracks and
    moved with the scene root."""
    root = _matrix(cmds, "/meshcat/zoo")
    np.testing.assert_array_equal(_matrix(cmds, "/meshcat/zoo_floor"), root)  # the floor moves with the mechanism
    corners = {}
    for c in cmds:
        if c["type"] == "set_object" and c["path"] != "/meshcat/zoo_floor":
            node = c["path"].rsplit("/", 1)[0]
            fix = _matrix(cmds, c["path"])
            corners[node] = _corners(c["object"]["geometries"][0]) @ fix[:3, :3].T + fix[:3, 3]
    clips = {c["path"]: c["clip"] for c in cmds[-1]["animations"]}
    assert set(clips) == set(corners)
    out = []
    for node, clip in clips.items():
        track = {tr["name"]: tr["keys"] for tr in clip["tracks"]}
        for kp, kq in zip(track[".position"], track[".quaternion"]):
            pts = corners[node] @ _rotation(kq["value"]).T + np.array(kp["value"])
            out.append(pts @ root[:3, :3].T + root[:3, 3])
    return np.concatenate(out)


def _view_fraction(points, eye, tan_v, aspect) -> float:
    """The largest, over the points, of |x| / (depth tan_h) and |y| / (depth tan_v) for a camera at
    ``eye`` looking at the origin with world z up in a window of width/height ``aspect``
    (tan_h = aspect tan_v): <= 1 iff every point is in view."""
    forward = -eye / np.linalg.norm(eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = points - eye
    depth = rel @ forward
    assert np.all(depth > 0)
    sideways = np.max(np.abs(rel @ right) / (depth * aspect * tan_v))
    return float(max(sideways, np.max(np.abs(rel @ up) / (depth * tan_v))))


@pytest.mark.parametrize("case", ["paper_torque_test", "swing_up_and_balance", "still upright", "still hanging"])
def test_replay_camera_sees_every_shape_at_every_frame(framed_trajectories, case):
    """Every shape, at every frame, lies inside the view of meshcat's default camera as placed by
    the page's commands, in a window at least as wide as tall (aspect 1: the square pyramid of
    half-angle fov/2 about the view axis, screen up = world z), and the scene fills most of it (not
    a small mechanism under a big grid)."""
    tan_v, rx = _camera_model()
    cmds = _commands(replay_html(framed_trajectories[case], fps=10))
    cam_local = next(c["value"] for c in cmds if c["type"] == "set_property" and c["property"] == "position"
                     and c["path"] == "/Cameras/default/rotated/<object>")
    default = _matrix(cmds, "/Cameras/default")
    eye = default[:3, :3] @ rx @ np.asarray(cam_local) + default[:3, 3]
    worst = _view_fraction(_framed_points(cmds), eye, tan_v, 1.0)
    assert worst <= 1 + 1e-9, (case, worst)
    assert worst >= 0.8, (case, worst)  # fills the view: 0.9 of the half-height by design


@pytest.mark.parametrize("aspect", [0.6, 1.0, 1.5, 2.4])
def test_page_places_the_camera_for_its_window(framed_trajectories, aspect):
    """The page moves the camera for its own window's shape at load (``PAGE_FIT_JS`` evaluating
    ``ZOO_META.camera``; ``fit_distance`` is the same formula in Python): at every aspect every
    shape is in view and fills at least 0.8 of the limiting side; at aspect 1 it is where the
    commands put it. (That the page's JavaScript does what fit_distance says is test_browser's.)"""
    from lagrangian_zoo.replay.camera import fit_distance
    tan_v, rx = _camera_model()
    page = replay_html(framed_trajectories["paper_torque_test"], fps=10)
    meta = json.loads(re.search(r"var ZOO_META = (\{.*?\});\n", page).group(1))["camera"]
    cmds = _commands(page)
    eye = rx @ (fit_distance(meta, aspect) * np.asarray(meta["direction"]))
    worst = _view_fraction(_framed_points(cmds), eye, tan_v, aspect)
    assert 0.8 <= worst <= 1 + 1e-9, (aspect, worst)
    if aspect == 1.0:
        cam_local = next(c["value"] for c in cmds if c["type"] == "set_property" and c["property"] == "position"
                         and c["path"] == "/Cameras/default/rotated/<object>")
        np.testing.assert_allclose(rx @ np.asarray(cam_local), eye, rtol=1e-12)


def test_caption_tells_how_the_animation_plays(torque_test):
    """It plays by itself (play=True, looping) and meshcat's GUI names in the caption exist."""
    page = replay_html(torque_test, fps=10)
    caption = html.unescape(re.search(r'<div id="zoo-caption">(.*?)</div>', page, re.S).group(1))
    assert "plays automatically, looping" in caption
    anim = _commands(page)[-1]
    assert anim["type"] == "set_animation" and anim["options"]["play"] and anim["options"]["repetitions"] > 1
    js = _main_js()
    assert 'TEXT_OPEN="Open Controls"' in js and 'addFolder("Animations")' in js and 'addFolder("default")' in js
    assert 'n.add(this,"pause")' in js and 'n.add(this,"time"' in js
    assert "Open Controls > Animations > default" in caption and "pause" in caption and "time" in caption


# ---------------------------------------------------------------- bad trajectory files

def _fields(path):
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture()
def saved(torque_test, tmp_path):
    return torque_test.save(tmp_path / "good.npz")


def _rewrite(saved, tmp_path, **changes):
    data = _fields(saved)
    data.update(changes)
    path = tmp_path / "changed.npz"
    np.savez(path, **data)
    return path


def test_load_refuses_files_that_are_not_trajectories(tmp_path):
    from lagrangian_zoo.errors import TrajectoryFileError
    text = tmp_path / "notes.npz"
    text.write_text("t, q\n0, 1\n")
    bare = tmp_path / "bare.npz"
    with open(bare, "wb") as f:
        np.save(f, np.arange(3.0))
    objects = tmp_path / "objects.npz"
    np.savez(objects, t=np.array([{"a": 1}], dtype=object))
    for path in (text, bare, objects):
        with pytest.raises(TrajectoryFileError) as info:
            Trajectory.load(path)
        msg = str(info.value)
        assert "not a lagrangian-zoo trajectory" in msg and "pickled objects are never loaded" in msg
        assert "allow_pickle" not in msg and "unsafely" not in msg
    with pytest.raises(TrajectoryFileError, match="is a folder"):
        Trajectory.load(tmp_path)


def test_load_refuses_time_that_does_not_increase(saved, tmp_path):
    from lagrangian_zoo.errors import TrajectoryFileError
    t = _fields(saved)["t"]
    with pytest.raises(TrajectoryFileError, match="strictly increasing"):
        Trajectory.load(_rewrite(saved, tmp_path, t=t[::-1].copy()))
    repeated = t.copy()
    repeated[5] = repeated[4]
    with pytest.raises(TrajectoryFileError, match=r"strictly increasing; t\[4\]"):
        Trajectory.load(_rewrite(saved, tmp_path, t=repeated))
    swapped = t.copy()
    swapped[[7, 8]] = swapped[[8, 7]]
    with pytest.raises(TrajectoryFileError, match="strictly increasing"):
        Trajectory.load(_rewrite(saved, tmp_path, t=swapped))
    empty = {k: v[:0] for k, v in _fields(saved).items() if k in ARRAY_FIELDS}
    with pytest.raises(TrajectoryFileError, match="no samples"):
        Trajectory.load(_rewrite(saved, tmp_path, **empty))
    one = {k: v[:1] for k, v in _fields(saved).items() if k in ARRAY_FIELDS}
    assert len(Trajectory.load(_rewrite(saved, tmp_path, **one))) == 1  # a single sample is a trajectory


def test_load_refuses_arrays_that_do_not_fit_each_other(saved, tmp_path):
    from lagrangian_zoo.errors import TrajectoryFileError
    f = _fields(saved)
    cases = {"q rows": dict(q=f["q"][:-1]), "v rows": dict(v=f["v"][:-1]), "u rows": dict(u=f["u"][:-1]),
             "tau width": dict(tau=f["tau"][:, :2]), "pd width": dict(pd=f["pd"][:, :2]),
             "q narrower than v": dict(q=f["q"][:, :2]), "q 1-D": dict(q=f["q"][:, 0]),
             "text t": dict(t=f["t"].astype(str))}
    for case, change in cases.items():
        with pytest.raises(TrajectoryFileError) as info:
            Trajectory.load(_rewrite(saved, tmp_path, **change))
        assert str(tmp_path / "changed.npz") in str(info.value), case


# ---------------------------------------------------------------- replay CLI

def test_replay_cli_requires_an_html_output(saved, tmp_path, capsys):
    from lagrangian_zoo.cli import main
    for name in ("r.txt", "r", "r.npz"):
        assert main(["replay", str(saved), "-o", str(tmp_path / name)]) == 2
        err = capsys.readouterr().err
        assert ".html" in err and name in err and len(err.strip().splitlines()) == 1
        assert not (tmp_path / name).exists()
    assert main(["replay", str(saved), "-o", str(tmp_path / "r.HTM"), "--fps", "2"]) == 0
    assert (tmp_path / "r.HTM").read_text().startswith("<!DOCTYPE html>")
    with pytest.raises(Exception, match=r"\.html"):
        write_replay(Trajectory.load(saved), tmp_path / "r.txt")


def test_replay_cli_refuses_q_of_the_wrong_width(saved, tmp_path, capsys):
    """5 columns pass the file checks (nq >= nv = 3) but not the mechanism's nq = 6."""
    from lagrangian_zoo.cli import main
    bad = _rewrite(saved, tmp_path, q=_fields(saved)["q"][:, :5])
    assert main(["replay", str(bad), "-o", str(tmp_path / "r.html")]) == 2
    err = capsys.readouterr().err
    assert "q has 5 columns" in err and "nq = 6" in err
    assert not (tmp_path / "r.html").exists()


# ---------------------------------------------------------------- cross-check figure

def test_discrepancy_figure_keeps_its_legend_and_counts_every_state():
    """Saved as the notebook does (savefig, dpi=80), the legend lies inside the figure; the title
    counts the states evaluated: the random ones plus zero and each named special configuration,
    each at rest and moving (so 2 (1 + named) special states)."""
    import io

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lagrangian_zoo import crosscheck as cc
    from lagrangian_zoo.mechanisms import get
    report = cc.run_check("rotary_pendulum", n_states=5)
    ax = cc.plot_discrepancies(report)
    fig = ax.figure
    try:
        fig.savefig(io.BytesIO(), dpi=80)
        fig.set_dpi(80)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        for artist in (ax.get_legend(), ax.title):
            box = artist.get_window_extent(renderer)
            assert 0 <= box.x0 and box.x1 <= fig.bbox.x1 and 0 <= box.y0 and box.y1 <= fig.bbox.y1, artist
        evaluated = 5 + 2 * (1 + len(get("rotary_pendulum").printed_terms.special_states))
        assert f"({evaluated} states" in ax.get_title()
    finally:
        plt.close(fig)


# ---------------------------------------------------------------- meshes and the floor (issue 7)

STL = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.1 0 0
vertex 0 0.1 0
endloop
endfacet
endsolid t
"""
OBJ = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0.3\nf 1 2 3\n"


def _raw(x) -> bytes:
    """Bytes of a packed payload: text (OBJ), a msgpack extension (typed arrays, STL) or bytes."""
    if isinstance(x, str):
        return x.encode()
    return bytes(x.data) if hasattr(x, "data") else bytes(x)


def _mesh_mech(tmp_path, filename, scale="1 1 1"):
    """A one-joint mechanism whose link is drawn by a mesh file (written beside its xacro)."""
    import lagrangian_zoo as lz
    from lagrangian_zoo.coordinates import JointCoordinateMap
    from lagrangian_zoo.spec import MechanismSpec, Scenario
    xacro = tmp_path / "meshy.urdf.xacro"
    xacro.write_text(f"""<robot name="meshy"><link name="base"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
  </inertial><visual><origin xyz="0.2 0 0"/><geometry><mesh filename="{filename}" scale="{scale}"/></geometry>
  </visual></link></robot>""")
    spec = MechanismSpec(name="meshy", title="mesh test", paper="none", xacro=xacro, parameters=(),
                         coordinates=JointCoordinateMap(("a",), ("j",)), actuated=(),
                         scenarios={"spin": lambda m: Scenario("spin", "", p0=[0.0], pd0=[3.0], t_final=0.5)},
                         default_scenario="spin")
    mech = lz.load(spec)
    return mech, lz.run_scenario(mech)


@pytest.mark.parametrize("ext, text, fmt", [(".stl", STL, "stl"), (".obj", OBJ, "obj")])
def test_replay_inlines_mesh_files(tmp_path, ext, text, fmt):
    path = tmp_path / f"part{ext}"
    path.write_text(text)
    mech, traj = _mesh_mech(tmp_path, str(path), scale="2 2 2")
    cmds = _commands(replay_html(traj, fps=10, mech=mech))
    meshes = [c for c in cmds if c["type"] == "set_object" and c["path"].startswith("/meshcat/zoo/")]
    assert len(meshes) == 1
    g = meshes[0]["object"]["geometries"][0]
    assert g["type"] == "_meshfile" and g["format"] == fmt
    assert _raw(g["data"]) == text.encode()   # the file, inlined
    # the URDF's scale is applied by the shape's fixed transform
    np.testing.assert_allclose(np.diag(_matrix(cmds, meshes[0]["path"]))[:3], [2, 2, 2])


def test_replay_refuses_what_it_cannot_draw(tmp_path):
    from lagrangian_zoo.errors import ZooError
    with pytest.raises(ZooError, match=r"link 'arm': its visual mesh '.*missing\.stl' cannot be read"):
        mech, traj = _mesh_mech(tmp_path, str(tmp_path / "missing.stl"))
        replay_html(traj, fps=10, mech=mech)
    ply = tmp_path / "part.ply"
    ply.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    mech, traj = _mesh_mech(tmp_path, str(ply))
    with pytest.raises(ZooError, match=r"link 'arm': its visual mesh '.*part\.ply' cannot be drawn.*\.stl, \.obj"):
        replay_html(traj, fps=10, mech=mech)


def test_floor_grid_lies_at_world_z0_under_the_mechanism(torque_test):
    """The floor's segments are at z = 0 in the mechanism's frame and carry the mechanism's own
    transform, so in the page's world they lie in the plane of the base's joint (z = 0 of the URDF
    world), under the pendulum, spanning beyond its reach; meshcat's grid is hidden."""
    cmds = _commands(replay_html(torque_test, fps=10))
    floor = next(c for c in cmds if c["type"] == "set_object" and c["path"] == "/meshcat/zoo_floor")
    array = floor["object"]["geometries"][0]["data"]["attributes"]["position"]["array"]
    pos = np.frombuffer(_raw(array), dtype=np.float32).reshape(-1, 3)
    assert np.all(pos[:, 2] == 0)
    np.testing.assert_array_equal(_matrix(cmds, "/meshcat/zoo_floor"), _matrix(cmds, "/meshcat/zoo"))
    reach = 0.1318 + 0.09312 + 0.49          # arm 1 + arm 2 + pendulum (Table 1): the farthest a part gets
    assert np.abs(pos[:, :2]).max() >= reach
    assert any(c["type"] == "set_property" and c["path"] == "/Grid" and c["property"] == "visible"
               and c["value"] is False for c in cmds)


def test_missing_inputs_and_work_are_absent_not_zero(saved, tmp_path):
    """A file without u or work_* loads with those fields marked absent (NaN, not 0): the energy
    balance refuses instead of reporting the whole energy change as its error; saved again, they
    stay absent; the replay and the plot still work."""
    from lagrangian_zoo.errors import TrajectoryFileError
    from lagrangian_zoo.plotting import plot_trajectory
    full = Trajectory.load(saved)
    assert full.absent == () and full.energy_balance_error() < 1e-6
    data = {k: v for k, v in _fields(saved).items() if k not in ("u", "work_input")}
    path = tmp_path / "partial.npz"
    np.savez(path, **data)
    tr = Trajectory.load(path)
    assert set(tr.absent) == {"u", "work_input"}
    assert np.isnan(tr.u).all() and tr.u.shape == full.u.shape and np.isnan(tr.work_input).all()
    with pytest.raises(TrajectoryFileError, match="no work_input .*absent from its file.*energy balance"):
        tr.energy_balance_error()
    again = Trajectory.load(tr.save(tmp_path / "again.npz"))
    assert set(again.absent) == {"u", "work_input"}
    assert "<html>" in replay_html(tr, fps=5)
    import matplotlib.pyplot as plt
    fig = plot_trajectory(tr)
    assert "not in the trajectory file" in fig.axes[-1].get_title()  # the energy panel, last
    assert "inputs u: not in the trajectory file" in fig.get_supxlabel()  # the note under the panels
    plt.close(fig)
