"""twip: an independent, hand-derived model of the reduced dynamics (sympy)."""
from __future__ import annotations

from functools import lru_cache

from .model import MOTORS_IN_BODY, rotor_inertia

# An independent derivation of the reduced dynamics, used (1) by the tests, to check Pinocchio's
# null-space dynamics term by term, and (2) for fast, accurate Lie brackets (controllability).
# Bodies: platform (mass M at the axle, yaw inertia Ip), two wheels (Mw; Iw about the axle, Id =
# Mw (3 r^2 + w^2)/12 about a diameter) at +-d/2, body (m at l above the axle, inertias Jroll, IM,
# Jyaw about its COM along its roll, pitch and yaw axes), two motor rotors (Jm each, gear ratio 1: each
# turns with its wheel). T is written in q = (x, y, theta, theta_r, theta_l, alpha), restricted by
# q' = S(q) nu, and projected: M_r = S^T M S,
# b_r = S^T (M S' nu + M' q' - dT/dq + dV/dq), f_r = S^T B u.

@lru_cache(maxsize=None)
def symbolic_reduced_model(variant: str = "consistent"):
    """(M_r, b_r, B_r, symbols) as sympy matrices over theta, alpha, v, omega, alpha_dot and the
    parameter symbols (r d M Ip Mw Iw Id m l IM Jyaw Jroll Jm g); B_r = S^T B (3 x 2) for u = (tau_r, tau_l).
    Cached per variant (the derivation takes seconds); sympy matrices are immutable in use here."""
    import sympy as sp
    x, y, th, thr, thl, al = sp.symbols("x y theta theta_r theta_l alpha")
    qd = sp.symbols("dx dy dtheta dtheta_r dtheta_l dalpha")
    dx, dy, dth, dthr, dthl, dal = qd
    r, d, M, Ip, Mw, Iw, Id, m, l, IM, Jyaw, Jroll, Jm, g = sp.symbols("r d M Ip Mw Iw Id m l IM Jyaw Jroll Jm g")
    q, qd = sp.Matrix([x, y, th, thr, thl, al]), sp.Matrix(qd)
    c, s = sp.cos(th), sp.sin(th)
    T = M * (dx ** 2 + dy ** 2) / 2 + Ip * dth ** 2 / 2
    for side, rate in ((1, dthl), (-1, dthr)):        # left wheel at +d/2, right at -d/2
        cx, cy = dx - side * d / 2 * c * dth, dy - side * d / 2 * s * dth
        T += Mw * (cx ** 2 + cy ** 2) / 2 + (Iw * rate ** 2 + Id * dth ** 2) / 2
        # its rotor, gear ratio 1: absolute rate alpha' + (theta_w' - alpha') with the stator in the body
        # (theta_w' with the stator on the platform, variant slides)
        T += Jm * (dal + (rate - dal)) ** 2 / 2
    com = (x + l * sp.sin(al) * c, y + l * sp.sin(al) * s, l * sp.cos(al))
    vel = [sum(sp.diff(e, qq) * dq for qq, dq in zip(q, qd)) for e in com]
    # body angular velocity in its own axes: yaw rate theta' about world z, pitch rate about its y
    T += m * sum(vv ** 2 for vv in vel) / 2 + (Jroll * (dth * sp.sin(al)) ** 2 + IM * dal ** 2
                                               + Jyaw * (dth * sp.cos(al)) ** 2) / 2
    V = m * g * l * sp.cos(al)
    Mq = sp.hessian(T, qd)
    Mdot = sum((sp.diff(Mq, qq) * dq for qq, dq in zip(q, qd)), sp.zeros(6))
    h = Mdot * qd - sp.Matrix([sp.diff(T, qq) for qq in q]) + sp.Matrix([sp.diff(V, qq) for qq in q])
    v, w, ad = sp.symbols("v omega alpha_dot")
    S = sp.Matrix([[c, 0, 0], [s, 0, 0], [0, 1, 0], [1 / r, d / (2 * r), 0], [1 / r, -d / (2 * r), 0], [0, 0, 1]])
    nu = sp.Matrix([v, w, ad])
    on = {dx: v * c, dy: v * s, dth: w, dthr: (v + d / 2 * w) / r, dthl: (v - d / 2 * w) / r, dal: ad}
    Sdot = sum((sp.diff(S, qq) * dq for qq, dq in zip(q, qd)), sp.zeros(6, 3)).subs(on)
    Mon = Mq.subs(on)
    Mr = sp.simplify(S.T * Mon * S)
    br = sp.simplify(S.T * (Mon * Sdot * nu + h.subs(on)))
    B = sp.zeros(6, 2)
    B[3, 0] = B[4, 1] = 1
    if MOTORS_IN_BODY[variant]:
        B[5, 0] = B[5, 1] = -1
    return Mr, br, S.T * B, {"theta": th, "alpha": al, "v": v, "omega": w, "alpha_dot": ad}


def symbolic_parameters(mech) -> dict:
    """Values of the symbols of ``symbolic_reduced_model`` for a loaded mechanism."""
    p = mech.params
    return {"r": p["r"], "d": p["d"], "M": p["M"], "Ip": p["Ip"], "Mw": p["Mw"], "Iw": p["Iw"],
            "Id": p["Mw"] * (3 * p["r"] ** 2 + p["w"] ** 2) / 12, "m": p["m"], "l": p["l"], "IM": p["IM"],
            "Jyaw": p["Jyaw"], "Jroll": p["Jroll"], "Jm": rotor_inertia(mech), "g": p["g"]}

