"""The paper's own relative kinematic chain (eqs. 17-22, 37-40) as a Pinocchio model, and its symbols.

The references of the cross-check (references.py) evaluate the paper's printed quantities on this
tree where the paper's coordinates are relative (the bolster's roll to the car body, the bogie's chain).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pinocchio as pin

from ...errors import ZooError


def paper_symbols(p: dict) -> dict:
    """The paper's geometric symbols in this model's parameters (model card, coordinates)."""
    return {"x12": p["x_bogie"], "z12": p["z_c"] - p["z_b"], "z24": p["z_b"] - p["z_bf"],
            "x46": p["a"], "z46": p["z_bf"] - p["r0"], "a_L": p["l0"], "r": p["r0"], "tC": p["tC"],
            "tB": p["tB"], "hC": p["z_sb"] - p["z_c"], "hB": p["z_sb"] - p["z_b"], "h2": p["z_sec"] - p["z_b"],
            "h4": p["z_sec"] - p["z_bf"], "kz_CB": p["kz_cb"], "ky_CB": p["ky_cb"], "cz_CB": p["cz_cb"],
            "cy_CB": p["cy_cb"], "kz_BBF": p["kz_s"] / 2, "ky_BBF": 2 * p["ky_s"],
            "kpsi_BBF": 2 * p["kx_s"] * p["tB"] ** 2, "kx_BBF": p["kx_s"],
            "cz_BBF": p["cz_s"], "cy_BBF": 2 * p["cy_s"], "k": 1.0}


def paper_tree(mech, bolster: str = "eq. 39") -> pin.Model:
    """Pinocchio model of the paper's own relative chain, car body -> front bolster -> front bogie ->
    its wheelsets 6, 7, with the contact frames L1, R1 (wheelset 6) and L2, R2 (wheelset 7).

    Each body's coordinates are relative to the body above, as eqs. 17-22 and 37-40 use them:
      car body: y1, z1 (track frame), then psi1, phi1, theta1;
      bolster at (x12, 0, -z12) in car-body axes: bolster="eq. 31": y2, z2 along the car body's axes,
        then theta2 (eq. 31: T1^T [x12, y2, z2 - z12]); bolster="eq. 39": theta2 first, then y2, z2
        along the bolster's own axes ([0, y2, z2 + z24][i2 j2 k2]); eq. 17: the bolster has only roll
        relative to the car body and so shares its yaw and pitch;
      bogie at (0, 0, -z24) in bolster axes (eq. 39 prints +z24), psi4, phi4, theta4, then y4, z4 in
        its own axes; wheelsets at (+-x46, 0, -z46) in bogie axes, psi6, theta6, then y6, z6 in their
        axes; contact points at (0, +-a_L, -r) in wheelset axes.
    Inertias are the model's (they do not enter the kinematic checks).
    """
    if bolster not in ("eq. 31", "eq. 39"):
        raise ZooError(f"paper_tree: bolster must be 'eq. 31' or 'eq. 39', not {bolster!r}")
    p = mech.params
    s = paper_symbols(p)
    model = pin.Model()
    I3 = np.eye(3)

    def chain(parent, placement, kinds, prefix, inertia):
        j = parent
        for k, (kind, name) in enumerate(kinds):
            jm = {"PY": pin.JointModelPY, "PZ": pin.JointModelPZ, "RX": pin.JointModelRX,
                  "RY": pin.JointModelRY, "RZ": pin.JointModelRZ}[kind]()
            j = model.addJoint(j, jm, placement if k == 0 else pin.SE3.Identity(), name)
        model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
        model.addFrame(pin.Frame(prefix, j, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
        return j

    def inertia(m, ixx, iyy, izz):
        return pin.Inertia(m, np.zeros(3), np.diag([ixx, iyy, izz]))

    jc = chain(0, pin.SE3(I3, np.array([0.0, 0.0, p["z_c"]])),
               [("PY", "y1"), ("PZ", "z1"), ("RZ", "psi1"), ("RY", "phi1"), ("RX", "theta1")], "car_body",
               inertia(p["m_c"], p["Ixx_c"], p["Iyy_c"], p["Izz_c"]))
    bolster_dofs = ([("PY", "y2"), ("PZ", "z2"), ("RX", "theta2")] if bolster == "eq. 31"
                    else [("RX", "theta2"), ("PY", "y2"), ("PZ", "z2")])
    jb = chain(jc, pin.SE3(I3, np.array([s["x12"], 0.0, -s["z12"]])), bolster_dofs, "bolster2",
               inertia(p["m_b"], p["Ixx_b"], p["Iyy_b"], p["Izz_b"]))
    jf = chain(jb, pin.SE3(I3, np.array([0.0, 0.0, -s["z24"]])),
               [("RZ", "psi4"), ("RY", "phi4"), ("RX", "theta4"), ("PY", "y4"), ("PZ", "z4")], "bogie4",
               inertia(p["m_bf"], p["Ixx_bf"], p["Iyy_bf"], p["Izz_bf"]))
    for ws, x, pts in ((6, s["x46"], ("1", "2")), (7, -s["x46"], ("3", "4"))):
        jw = chain(jf, pin.SE3(I3, np.array([x, 0.0, -s["z46"]])),
                   [("RZ", f"psi{ws}"), ("RX", f"theta{ws}"), ("PY", f"y{ws}"), ("PZ", f"z{ws}")], f"wheelset{ws}",
                   inertia(p["m_w"], p["Ixx_w"], p["Iyy_w"], p["Izz_w"]))
        for point, side in zip(pts, (1.0, -1.0)):
            model.addFrame(pin.Frame(f"contact{point}", jw, pin.SE3(I3, np.array([0.0, side * s["a_L"], -s["r"]])),
                                     pin.FrameType.OP_FRAME))
    return model


def paper_tree_state(model, values: dict):
    """(q, v) of a paper-tree model from the paper's coordinates and rates by name (missing: 0)."""
    q, v = np.zeros(model.nq), np.zeros(model.nv)
    for name, iq, iv in _tree_slots(model):
        q[iq] = values.get(name, 0.0)
        v[iv] = values.get("d" + name, 0.0)
    return q, v


_SLOTS: dict = {}   # id(model) -> (model, slots, data): the model is kept, so its id is not reused


def _tree_entry(model):
    """(model, [(joint name, idx_q, idx_v)], data) of a paper-tree model, made once per model object:
    the cross-check calls the references ~10^4 times, and each model.joints[j] access copies the
    joint (most of a reference value's time), as does createData."""
    entry = _SLOTS.get(id(model))
    if entry is None or entry[0] is not model:
        if len(_SLOTS) > 16:
            _SLOTS.clear()
        slots = [(model.names[j], model.joints[j].idx_q, model.joints[j].idx_v) for j in range(1, model.njoints)]
        entry = _SLOTS[id(model)] = (model, slots, model.createData())
    return entry


def _tree_slots(model):
    return _tree_entry(model)[1]


def tree_data(model):
    """One pin.Data per paper-tree model, reused: every reference refreshes what it reads."""
    return _tree_entry(model)[2]


@lru_cache(maxsize=8)
def _cached_tree(bolster, items):
    from types import SimpleNamespace
    return paper_tree(SimpleNamespace(params=dict(items)), bolster)


def cached_tree(mech, bolster):
    """``paper_tree(mech, bolster)``, built once per parameter set (the references call it ~10^4 times)."""
    return _cached_tree(bolster, tuple(sorted(mech.params.items())))

