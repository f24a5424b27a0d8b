"""The MJCF's spatial tendons (a spring-damper between two links' sites) and its motors (one per
actuated joint, gear 1, ``ctrlrange`` the input limit)."""
from __future__ import annotations

import xml.etree.ElementTree as ET

from .urdf import num, vec


def add_tendons(root, tendons) -> list[str]:
    """A ``<tendon><spatial>`` per SpringDamper (stiffness, springlength, damping) between the sites
    ``frame_<link>``; returns the notes on what it says differently (a rest length of 0)."""
    notes = []
    if not tendons:
        return notes
    ten = ET.SubElement(root, "tendon")
    for k, el in enumerate(tendons):
        attrs = {"name": f"spring{k}_{el.frame_a}_{el.frame_b}", "stiffness": num(el.k),
                 "springlength": num(el.l0), "damping": num(el.c)}
        sp = ET.SubElement(ten, "spatial", attrs)
        ET.SubElement(sp, "site", site=f"frame_{el.frame_a}")
        ET.SubElement(sp, "site", site=f"frame_{el.frame_b}")
        if el.l0 == 0:
            notes.append(f"spring {el.frame_a}-{el.frame_b} has rest length 0: its direction is undefined "
                         "where the sites meet (both models)")
    return notes


def add_motors(root, actuated, limits) -> None:
    """A motor per actuated joint in ``actuated`` order (ctrl[k] = u[k]), limited to |u_k| <= L_k
    where ``limits[k]`` is a number, unlimited where it is None."""
    if not actuated:
        return
    act = ET.SubElement(root, "actuator")
    for joint_name, lim in zip(actuated, limits):
        attrs = {"name": joint_name, "joint": joint_name, "gear": "1"}
        if lim is not None:
            attrs.update(ctrllimited="true", ctrlrange=vec([-lim, lim]))
        else:
            attrs["ctrllimited"] = "false"
        ET.SubElement(act, "motor", attrs)
