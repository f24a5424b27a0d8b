"""What a replay page draws so that a person does not misread the model (issue 22, after looking at
headless-Chromium screenshots of every mechanism's default scenario):
- rail_vehicle: the car body, which hides the bogies and wheelsets from the camera above, is
  translucent; the bogies and wheelsets themselves stay opaque;
- twip_extender: the payload's slider has its guide drawn over the whole stroke (Qmin..Qmax from
  the parameters), fixed to the link it slides on, so the payload does not float;
- walking_leg (stance): the ground of the run's contact is drawn at its height, and a marker
  under the foot is shown exactly at the frames where the foot tip is at or below the ground
  (checked against the foot's height computed here from the animated configurations);
- mechanisms without such features get none of them (no translucent body, rail or ground).
The page's commands are decoded from the HTML (msgpack, as meshcat's viewer reads them).
"""
import base64
import json
import re

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

import lagrangian_zoo as lz
from lagrangian_zoo.replay import replay_html, resample


def _commands(page):
    blob = re.search(r"var ZOO_COMMANDS = (\[.*?\]);", page, re.S).group(1)
    return [umsgpack.unpackb(base64.b64decode(c)) for c in json.loads(blob)]


def _objects(cmds):
    return {c["path"]: c["object"] for c in cmds if c["type"] == "set_object"}


def _opacity(obj):
    return obj["materials"][0].get("opacity", 1.0), obj["materials"][0].get("transparent", False)


def _short(name, t_final=0.05, **options):
    mech = lz.load(name)
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    import dataclasses
    return mech, lz.run_scenario(mech, dataclasses.replace(sc, t_final=t_final, **options))


@pytest.fixture(scope="module")
def pages():
    out = {}
    for name in lz.list_mechanisms():
        mech, traj = _short(name)
        out[name] = (mech, traj, _commands(replay_html(traj, fps=20, mech=mech)))
    return out


def test_car_body_is_translucent_over_its_bogies(pages):
    _, _, cmds = pages["rail_vehicle"]
    objs = _objects(cmds)
    body = [p for p in objs if "car_body" in p]
    assert body and all(_opacity(objs[p])[0] < 0.5 and _opacity(objs[p])[1] for p in body)
    for part in ("bogie4", "wheelset6"):
        shown = [p for p in objs if part in p]
        assert shown and all(_opacity(objs[p])[0] == 1.0 for p in shown), part


def test_payload_slider_has_its_guide_over_the_stroke(pages):
    mech, _, cmds = pages["twip_extender"]
    objs = _objects(cmds)
    rails = [p for p in objs if "rail_payload_joint" in p]
    assert len(rails) == 1
    geom = objs[rails[0]]["geometries"][0]
    stroke = mech.params["Qmax"] - mech.params["Qmin"]
    assert geom["type"] == "CylinderGeometry" and geom["height"] == pytest.approx(stroke, rel=1e-12)


def test_walking_leg_ground_and_foot_contact_are_drawn():
    mech = lz.load("walking_leg")
    traj = lz.run_scenario(mech, "stance", options={"t_final": 0.3})
    cmds = _commands(replay_html(traj, fps=20, mech=mech))
    objs = _objects(cmds)
    assert [p for p in objs if "/ground_" in p], "no ground plane"
    marker = [p for p in objs if "/contact_" in p]
    assert len(marker) == 1
    clip = next(c for c in cmds[-1]["animations"] if c["path"] == marker[0])["clip"]
    scale = next(tr for tr in clip["tracks"] if tr["name"] == ".scale")["keys"]
    shown = np.array([k["value"][0] > 0.5 for k in scale])
    # the foot tip's height at the page's frames, computed here from the resampled configurations
    _, Q = resample(mech.model, traj.t, traj.q, 20)
    data = mech.model.createData()
    fid = mech.model.getFrameId("foot_tip")
    z = []
    for q in Q:
        pin.framesForwardKinematics(mech.model, data, q)
        z.append(data.oMf[fid].translation[2])
    touching = np.array(z) <= 0.0
    assert touching.any() and (~touching).any()  # stance drops the foot from 3 cm onto the ground
    np.testing.assert_array_equal(shown, touching)


def test_plain_mechanisms_get_no_extra_scenery(pages):
    for name in ("rotary_pendulum", "twip"):
        _, _, cmds = pages[name]
        objs = _objects(cmds)
        assert not [p for p in objs if "/rail_" in p or "/ground_" in p or "/contact_" in p], name
        assert all(_opacity(o)[0] == 1.0 for p, o in objs.items() if p.startswith("/meshcat/zoo/g")), name
