"""Trajectory files round-trip; replay pages are self-contained and small."""
import base64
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
    objects = [c for c in cmds if c["type"] == "set_object"]
    assert len(objects) == 4  # base, two arms, pendulum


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
