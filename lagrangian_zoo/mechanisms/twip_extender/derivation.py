"""twip_extender's sympy derivation, independent of Pinocchio: the parts' energies in paper
coordinates (yaw included), the mass matrix and the exact reduced equations of motion.

Symbolic derivation (sympy), independent of Pinocchio: the physically consistent kinetic and
potential energy of every part in paper coordinates, in three dimensions (yaw included).
Each part's velocity is written in the chassis frame, which moves forward at s = RW (dL'+dR')/2
and turns at phi' = RW (dR' - dL') / H: v = s e_x + phi' e_z x r + r', omega = phi' e_z + pitch'
e_y; inertias about each part's COM, rotated by its pitch. Used by the tests (M_p against J^T M J
from Pinocchio), by the cross-check as the corrected component energies, and by the LQR design.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .model import PARAMETERS

PARTS = ("T_c", "T_axle", "T_1", "T_m", "T_2l", "T_a", "T_2u", "T_M")


def _parts_energies(P, q, qd, base_v, wz):
    """Kinetic and potential energy of every part (sympy): the chassis frame moves with velocity
    base_v (3-vector, chassis axes) and turns at wz about z; see ``symbolic_model``."""
    import sympy as sp
    dL, dR, th1, th2, Q = q
    ddL, ddR, dth1, dth2, dQ = qd
    RW, H, r = P["RW"], P["H"], P["r_link"]
    ez = sp.Matrix([0, 0, 1])

    def Ry(a):
        return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])

    def part(m, inertia_local, pitch, pitch_rate, r_pos):
        r_dot = sp.zeros(3, 1)   # r' by the chain rule over the coordinates it depends on
        for c_, rate in zip(q, qd):
            r_dot += r_pos.diff(c_) * rate
        v = base_v + ez.cross(r_pos) * wz + r_dot
        om = sp.Matrix([0, pitch_rate, wz])
        R = Ry(pitch)
        Iw = R * inertia_local * R.T
        return sp.Rational(1, 2) * m * (v.T * v)[0] + sp.Rational(1, 2) * (om.T * Iw * om)[0], m * r_pos[2]

    axle = sp.Matrix([0, 0, RW])
    u1 = sp.Matrix([sp.sin(th1), 0, sp.cos(th1)])
    u2 = sp.Matrix([sp.sin(th2), 0, sp.cos(th2)])
    O2 = axle + 2 * P["L1"] * u1
    diag = sp.diag
    wheel_t = P["MW"] * (3 * RW ** 2 + P["wW"] ** 2) / 12
    ax_r = sp.Rational(1, 100)
    T, V = {}, {}
    tl, _ = part(P["MW"], diag(wheel_t, P["JW"], wheel_t), 0, ddL, axle + sp.Matrix([0, H / 2, 0]))
    tr, _ = part(P["MW"], diag(wheel_t, P["JW"], wheel_t), 0, ddR, axle - sp.Matrix([0, H / 2, 0]))
    T["T_c"] = tl + tr
    axle_t = P["Maxle"] * (3 * ax_r ** 2 + H ** 2) / 12
    T["T_axle"], _ = part(P["Maxle"], diag(axle_t, P["Maxle"] * ax_r ** 2 / 2, axle_t), 0, 0, axle)
    specs = {
        "1": (P["M1"], P["J1"], th1, dth1, axle + P["L1"] * u1),
        "m": (P["Mm"], P["Jm"], th1, dth1, O2),
        "2l": (P["M2l"], P["J2l"], th2, dth2, O2 + P["L2l"] * u2),
        "a": (P["Ma"], P["Ja"], th2, dth2, O2 + P["La"] * u2),
        "2u": (P["M2u"], P["J2u"], th2, dth2, O2 + (2 * P["L2l"] + P["L2u"] + Q) * u2),
        "M": (P["M"], P["JM"], th2, dth2, O2 + (2 * P["L2l"] + 2 * P["L2u"] + Q) * u2),
    }
    for key, (m, J, pitch, rate, pos) in specs.items():
        axial = P["JM"] if key == "M" else m * r ** 2 / 2
        T["T_" + key], z = part(m, diag(J, J, axial), pitch, rate, pos)
        V["V_" + key] = P["g"] * (z - m * RW)   # height above the axle: the paper's zero (eqs. 13-18)
    return T, V


@lru_cache(maxsize=None)
def symbolic_model():
    """dict of sympy objects: symbols (p, pd, params), per-part kinetic energies (PARTS), per-part
    potential energies V_1 ... V_M (gravity potential from the axle height), T, V, M (5 x 5)."""
    import sympy as sp
    P = {p.name: sp.Symbol(p.name, real=True) for p in PARAMETERS}
    q = sp.symbols("deltaL deltaR theta1 theta2 Q", real=True)
    qd = sp.symbols("ddeltaL ddeltaR dtheta1 dtheta2 dQ", real=True)
    s = P["RW"] * (qd[0] + qd[1]) / 2
    wz = P["RW"] * (qd[1] - qd[0]) / P["H"]
    T, V = _parts_energies(P, q, qd, sp.Matrix([s, 0, 0]), wz)
    Ttot = sum(T.values())
    Vtot = sum(V.values())
    Mp = sp.hessian(Ttot, qd)
    return {"P": P, "q": q, "qd": qd, "T": T, "V": V, "Ttot": Ttot, "Vtot": Vtot, "M": Mp}


@lru_cache(maxsize=None)
def exact_reduced_eom(chassis: bool = False):
    """The exact equations of motion in paper coordinates with rolling without slipping (sympy,
    no Pinocchio): Lagrange-d'Alembert. The parts' kinetic energy (``_parts_energies``; the chassis
    only if ``chassis``: the paper has none) is written with the chassis's world velocity (x', y')
    and yaw phi as free coordinates; the Euler-Lagrange expressions E_k of all eight coordinates
    are projected on the constraint's tangent space, EOM = Jw^T E with q' = Jw p' (x' = s cos phi,
    y' = s sin phi, phi' = RW (deltaR' - deltaL') / H, s = RW (deltaL' + deltaR') / 2) and
    q'' = Jw p'' + Jw' p', then phi = 0 (the equations do not depend on the heading).
    Returns the five left-hand sides over the paper's symbols (dd+name accelerations)."""
    import sympy as sp
    sm = symbolic_model()
    P, q, qd = sm["P"], sm["q"], sm["qd"]
    qdd = sp.symbols("dddeltaL dddeltaR ddtheta1 ddtheta2 ddQ", real=True)
    x, y, phi, dx, dy, dphi, ddx, ddy, ddphi = sp.symbols("x y phi dx dy dphi ddx ddy ddphi", real=True)
    u = dx * sp.cos(phi) + dy * sp.sin(phi)
    w = -dx * sp.sin(phi) + dy * sp.cos(phi)
    T, V = _parts_energies(P, q, qd, sp.Matrix([u, w, 0]), dphi)
    if not chassis:
        T.pop("T_axle")
    Tf, Vf = sum(T.values()), sum(V.values())
    Q = [x, y, phi] + list(q)
    Qd = [dx, dy, dphi] + list(qd)
    Qdd = [ddx, ddy, ddphi] + list(qdd)
    E = []
    for k in range(8):
        dT = sp.diff(Tf, Qd[k])
        e = sum(sp.diff(dT, Qd[j]) * Qdd[j] + sp.diff(dT, Q[j]) * Qd[j] for j in range(8))
        E.append(e - sp.diff(Tf, Q[k]) + sp.diff(Vf, Q[k]))
    s = P["RW"] * (qd[0] + qd[1]) / 2
    sd = P["RW"] * (qdd[0] + qdd[1]) / 2
    wz = P["RW"] * (qd[1] - qd[0]) / P["H"]
    wzd = P["RW"] * (qdd[1] - qdd[0]) / P["H"]
    rolling = {dx: s * sp.cos(phi), dy: s * sp.sin(phi), dphi: wz,
               ddx: sd * sp.cos(phi) - s * wz * sp.sin(phi), ddy: sd * sp.sin(phi) + s * wz * sp.cos(phi),
               ddphi: wzd}
    E = [e.subs(rolling).subs(phi, 0) for e in E]
    # Jw^T at phi = 0: x' = s, y' = 0, phi' = wz
    rw, h = P["RW"], P["H"]
    return [E[0] * rw / 2 - E[2] * rw / h + E[3], E[0] * rw / 2 + E[2] * rw / h + E[4], E[5], E[6], E[7]]


@lru_cache(maxsize=None)
def _lambdified(key):
    import sympy as sp
    sm = symbolic_model()
    args = list(sm["q"]) + list(sm["qd"]) + [sm["P"][p.name] for p in PARAMETERS]
    expr = {"M": sm["M"], "Ttot": sm["Ttot"], "Vtot": sm["Vtot"]}.get(key)
    if expr is None:
        expr = sm["T"].get(key, sm["V"].get(key))
    return sp.lambdify(args, expr, "numpy")


def symbolic_mass_matrix(params, p) -> np.ndarray:
    """M in paper coordinates from the sympy derivation (no Pinocchio) at p (5,), parameters params."""
    f = _lambdified("M")
    return np.array(f(*p, *np.zeros(5), *[params[x.name] for x in PARAMETERS]), dtype=float)


def symbolic_energy(params, key, p, pd) -> float:
    """A part's energy (PARTS, "V_1" ... "V_M") or "Ttot" / "Vtot" from the sympy derivation [J]."""
    f = _lambdified(key)
    return float(f(*p, *pd, *[params[x.name] for x in PARAMETERS]))
