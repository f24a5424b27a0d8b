"""Every printed quantity of twip_extender computed from Pinocchio at one state (the cross-check's
reference values).
"""
from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin

from .model import NAMES

def _inertias(mech) -> dict:
    """pin.Inertia of every URDF link with mass, read from the URDF text (not from the parameters):
    Pinocchio merges fixed links, so per-part energies need them. A fresh dict of fresh copies
    (callers may keep or change them)."""
    return {link: pin.Inertia(I) for link, I in _urdf_inertias(mech.urdf).items()}


@functools.lru_cache(maxsize=16)
def _urdf_inertias(urdf: str) -> dict:
    """The links' inertias of one URDF text, read once per process (the cross-check asks at every
    state). Inertial frames without rotation (this model's) are read with ElementTree, which gives
    yourdfpy's numbers exactly (R = I) without importing it (~0.7 s of CPU with trimesh); rotated
    ones go through yourdfpy's own rpy convention."""
    import xml.etree.ElementTree as ET
    inertials = [(link.get("name"), link.find("inertial")) for link in ET.fromstring(urdf).findall("link")]
    inertials = [(name, e) for name, e in inertials if e is not None and e.find("mass") is not None]
    origins = [e.find("origin") for _, e in inertials]
    if any(o is not None and any(float(x) != 0.0 for x in o.get("rpy", "0 0 0").split()) for o in origins):
        return _urdf_inertias_yourdfpy(urdf)
    out = {}
    for (name, e), o in zip(inertials, origins):
        c = np.array([float(x) for x in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()])
        i = {k: float(v) for k, v in e.find("inertia").attrib.items()}
        inertia = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]],
                            [i["ixz"], i["iyz"], i["izz"]]])
        out[name] = pin.Inertia(float(e.find("mass").get("value")), c, inertia)
    return out


def _urdf_inertias_yourdfpy(urdf: str) -> dict:
    """As ``_urdf_inertias``, read by yourdfpy (inertial frames rotated by rpy)."""
    import io
    import yourdfpy
    robot = yourdfpy.URDF.load(io.StringIO(urdf), build_scene_graph=False, load_meshes=False)
    out = {}
    for link in robot.robot.links:
        if link.inertial is None or link.inertial.mass is None:
            continue
        T = link.inertial.origin if link.inertial.origin is not None else np.eye(4)
        R = T[:3, :3]
        out[link.name] = pin.Inertia(float(link.inertial.mass), T[:3, 3].copy(), R @ link.inertial.inertia @ R.T)
    return out


PART_LINKS = {"T_1": "link1", "T_m": "motor", "T_2l": "link2_lower", "T_a": "actuator", "T_2u": "link2_upper",
              "T_M": "payload"}
POTENTIAL_LINKS = {"V_1": "link1", "V_m": "motor", "V_2l": "link2_lower", "V_a": "actuator", "V_2u": "link2_upper",
                   "V_M": "payload"}


def reference_quantities(mech, values: dict, inertias=None) -> dict:
    """Every printed quantity computed from Pinocchio on ``mech`` at one state ``values`` (paper
    coordinates, d+ rates, dd+ accelerations, inputs TL TR Tm Fa): the parts' energies from frame
    velocities and the URDF's link inertias, centerOfMass of the link-1 subtree (the intermediate
    body), J^T (M J p'' + h) and J^T B u in paper coordinates (J = the coordinate map's Jacobian).

    Planar parts (T_1 ... T_M) are the parts' kinetic energies with the chassis's yaw rate set to
    zero (the paper writes them for planar motion; a link's yaw energy has no cross term with its
    planar motion); T_c is the wheels' energy less their rotation about the vertical; T_vphi is all
    that remains (the yaw energy). The chassis (axle), which the paper's energy omits, is left out
    of every quantity (see the model card)."""
    model = pin.Model(mech.model)
    # the paper's energy has no chassis (M_c is defined but never used): it is massless here
    model.inertias[model.getJointId("root_joint")] = pin.Inertia.Zero()
    data = model.createData()
    inertias = inertias or _inertias(mech)
    p = np.array([values[n] for n in NAMES])
    pd = np.array([values["d" + n] for n in NAMES])
    pdd = np.array([values.get("dd" + n, 0.0) for n in NAMES])
    q, v = mech.to_model(p, pd)
    out = _kinetic_energies(model, data, inertias, q, v)
    out.update(_potential_energies(model, data, inertias, q, mech.params["g"], mech.params["RW"]))
    out["L"] = out["T"] - out["V"]
    out.update(_centre_of_mass(model, data, q))
    J = mech.coordinates.jacobian(model)
    Mq = pin.crba(model, data, q)
    Mq = np.triu(Mq) + np.triu(Mq, 1).T
    h = pin.nonLinearEffects(model, data, q, v)
    eom = J.T @ (Mq @ (J @ pdd) + h)
    for i in range(5):
        out[f"EOM{i + 1}"] = float(eom[i])
    u = np.array([values.get(k, 0.0) for k in ("TL", "TR", "Tm", "Fa")])
    Qf = J.T @ (mech.input_matrix() @ u)
    for i in range(5):
        out[f"Q{i + 1}"] = float(Qf[i])
    return out


def _kinetic_energies(model, data, inertias, q, v) -> dict:
    """T_1 ... T_M (planar: yaw rate zero), T_c, T_vphi and the total T [J] (see reference_quantities)."""
    iv_yaw = model.joints[model.getJointId("root_joint")].idx_v + 2

    def ke(link, vv):
        pin.forwardKinematics(model, data, q, vv)
        pin.updateFramePlacements(model, data)
        fid = model.getFrameId(link)
        return 0.5 * float(inertias[link].vtiv(pin.getFrameVelocity(model, data, fid, pin.LOCAL)))

    v_planar = v.copy()
    v_planar[iv_yaw] = 0.0
    out = {}
    for name, link in PART_LINKS.items():
        out[name] = ke(link, v_planar)
    total = sum(ke(link, v) for link in inertias if link != "chassis")
    tc = 0.0
    for w in ("wheel_left", "wheel_right"):
        Iw = inertias[w].inertia   # about the COM, wheel frame: its z axis stays vertical
        tc += ke(w, v) - 0.5 * v[iv_yaw] ** 2 * Iw[2, 2]
    out["T_c"] = tc
    out["T_vphi"] = total - sum(out[k] for k in PART_LINKS) - tc
    out["T"] = total
    return out


def _potential_energies(model, data, inertias, q, g, rw) -> dict:
    """V_1 ... V_M and V [J], gravity g [m/s^2] from the axle height rw [m] (the paper's zero)."""
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    out = {}
    for name, link in POTENTIAL_LINKS.items():
        fid = model.getFrameId(link)
        z = (data.oMf[fid].act(inertias[link].lever))[2]
        out[name] = inertias[link].mass * g * (z - rw)
    out["V"] = sum(out[k] for k in POTENTIAL_LINKS)
    return out


def _centre_of_mass(model, data, q) -> dict:
    """Eqs. 45-48: the intermediate body's COM about the axle, in the chassis's heading frame."""
    pin.centerOfMass(model, data, q, True)
    jid = model.getJointId("link1_joint")
    # data.com[i] (i > 0) is the subtree's COM in joint i's frame; link1_joint's frame is at the axle
    # and pitched by theta1: rotate back to the (level) chassis frame
    rel = model.jointPlacements[jid].rotation @ (data.liMi[jid].rotation @ data.com[jid])
    meq = data.mass[jid]
    return {"LgMeq_sin": meq * rel[0], "LgMeq_cos": meq * rel[2], "Lg": float(np.hypot(rel[0], rel[2])),
            "alpha": float(np.arctan2(rel[0], rel[2]))}
