"""The paper's Newton-Euler recursion (eqs. 5-17) and its base-motion terms (eqs. 25-39), written
from the paper's definitions alone (no Pinocchio), and the paper's equations of motion built on it
(``paper_equations``, the cross-check's "equations")."""
from __future__ import annotations

import numpy as np

from .kinematics import A01, A10, A_joint, omega0_matrix, omega0_matrix_rate


def newton_euler(params, p, pd, pdd, F_G=(0.0, 0.0, 0.0), eq6_as_printed: bool = False) -> np.ndarray:
    """Joint torques (tau1..tau4) [N m] from eqs. 5-8, written from the paper's definitions alone
    (no Pinocchio): frames of eqs. 11, 13, 15, angular velocities of eqs. 12, 14, 16, 17, centre-of-mass
    positions of eq. 9 differentiated twice, gravity G_i = m_i g E3, ground force F_G at the foot tip
    (E components [N]). p, pd, pdd: paper coordinates and their first and second time derivatives.
    tau1 is the e11 component of eq. 8's vector, tau_i (i = 2, 3, 4) the e_i3 components of eqs. 7, 6, 5.
    Erratum: eq. 6 (the knee) as printed drops -(x3 + x4) x F_G, which eqs. 5, 7, 8 and eq. 23's row 3
    have; it is included unless ``eq6_as_printed`` (then tau3 lacks the ground force's moment).
    """
    p, pd, pdd = (np.asarray(x, dtype=float) for x in (p, pd, pdd))
    F_G = np.asarray(F_G, dtype=float)
    g = params["g"]
    k = _paper_kinematics(params, p, pd, pdd)
    frames, axes, x, xc = k["frames"], k["axes"], k["x"], k["xc"]
    omegas, alphas, a_com = _link_motion(params, pdd, k)
    m = [params["m1"], params["m2"], params["m3"], params["m4"]]
    Idiag = [np.array([params[f"I{i}_11"], params[f"I{i}_22"], params[f"I{i}_33"]]) for i in (1, 2, 3, 4)]
    tau = np.zeros(4)
    E3 = np.array([0.0, 0.0, 1.0])
    for i in range(4):        # eq. 8 (i = 0), 7, 6, 5: links i..4 about joint i
        total = np.zeros(3)
        for j in range(i, 4):
            Ij = frames[j].T @ np.diag(Idiag[j]) @ frames[j]           # inertia tensor in E
            dH = Ij @ alphas[j] + np.cross(omegas[j], Ij @ omegas[j])  # d(I_j . omega_j)/dt
            r = sum(x[i:j], np.zeros(3)) + xc[j]                        # x_i + ... + x_{j-1} + x_Cj
            total += dH + np.cross(r, m[j] * a_com[j] - m[j] * g * E3)
        if not (eq6_as_printed and i == 2):     # i = 2: eq. 6, the knee
            total -= np.cross(sum(x[i:], np.zeros(3)), F_G)
        tau[i] = total @ axes[i]
    return tau


def _link_motion(params, pdd, k):
    """Angular velocities, angular accelerations and centre-of-mass accelerations of links 1..4 (E
    components), outward from the body (``k``: ``_paper_kinematics``) by eq. 17 and its derivative."""
    w, alpha = k["w0"], k["alpha0"]
    X0 = k["A0"].T @ np.array([params["X01"], params["X02"], params["X03"]])
    # acceleration of the shoulder point (eq. 26): R0'' + alpha0 x X0 + omega0 x (omega0 x X0)
    a_joint = pdd[:3] + np.cross(alpha, X0) + np.cross(w, np.cross(w, X0))
    omegas, alphas, a_com = [], [], []
    for i in range(4):
        Omega, xi, xci = k["Omega"][i], k["x"][i], k["xc"][i]
        alpha = alpha + pdd[6 + i] * k["axes"][i] + np.cross(w, Omega)   # d/dt of eq. 17
        w = w + Omega                                                    # eq. 17
        a_com.append(a_joint + np.cross(alpha, xci) + np.cross(w, np.cross(w, xci)))
        a_joint = a_joint + np.cross(alpha, xi) + np.cross(w, np.cross(w, xi))
        omegas.append(w.copy())
        alphas.append(alpha.copy())
    return omegas, alphas, a_com


def _paper_kinematics(params, p, pd, pdd):
    """E components from the paper's definitions (eqs. 9, 11-17): body rate omega0 and its derivative
    alpha0, the frames' unit vectors (rows of A_{i,E}, i = 1..4), the joint axes e11, e23, e33, e43,
    the link vectors x_i = L_i e_i1 and x_Ci = x_Ci e_i1, and the relative rates Omega_i = q_i' axis_i."""
    phi, theta, _ = p[3:6]
    dphi, dtheta, _ = pd[3:6]
    A0 = A01(*p[3:6])
    W = omega0_matrix(phi, theta)
    Wdot = omega0_matrix_rate(phi, theta, dphi, dtheta)
    frames, A = [], A10(p[6]) @ A0
    frames.append(A)
    for i in (7, 8, 9):
        A = A_joint(p[i]) @ A
        frames.append(A)
    axes = [frames[0][0]] + [frames[k][2] for k in (1, 2, 3)]
    L = [params[f"L{i}"] for i in (1, 2, 3, 4)]
    xC = [params[f"xC{i}"] for i in (1, 2, 3, 4)]
    return {"w0": A0.T @ W @ pd[3:6], "alpha0": A0.T @ (W @ pdd[3:6] + Wdot @ pd[3:6]), "A0": A0,
            "frames": frames, "axes": axes, "x": [L[i] * frames[i][0] for i in range(4)],
            "xc": [xC[i] * frames[i][0] for i in range(4)], "Omega": [pd[6 + i] * axes[i] for i in range(4)]}


def base_motion_terms(params, p, pd, pdd, q4_as_printed: bool = True) -> dict:
    """Eqs. 25-39, the leg's base-motion terms, as printed (E components; p, pd, pdd: paper coordinates
    and their derivatives; the leg's accelerations do not enter). Keys: a0 (eq. 25), a1 (eq. 26), p1,
    p2, p3, p4 (eqs. 27-30; eq. 28, p2, is missing from the transcription and follows the pattern of
    eqs. 27, 29, 30), Q1..Q4 (eqs. 31-34), d1..d4 (eqs. 35-38, vectors) and d1_axis..d4_axis (eq. 39:
    each d_i along its joint's motor axis e11, e23, e33, e43 [N m]).
    Erratum: eq. 34's last bracket has I3 where I4 belongs; ``q4_as_printed=False`` corrects it."""
    p, pd, pdd = (np.asarray(x, dtype=float) for x in (p, pd, pdd))
    k = _paper_kinematics(params, p, pd, pdd)
    w0, a0, x, xc, Om = k["w0"], k["alpha0"], k["x"], k["xc"], k["Omega"]
    m = [params[f"m{i}"] for i in (1, 2, 3, 4)]
    inertia = [k["frames"][i].T @ np.diag([params[f"I{i + 1}_{a}"] for a in ("11", "22", "33")]) @ k["frames"][i]
               for i in range(4)]

    def cr(u):                       # the tensor u x I as the matrix [u]x
        return np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    X0 = k["A0"].T @ np.array([params["X01"], params["X02"], params["X03"]])
    out = {"a0": a0, "a1": pdd[:3] + np.cross(a0, X0) + np.cross(w0, np.cross(w0, X0))}   # eqs. 25, 26
    for i in range(4):               # eqs. 27-30: r = x_1 + ... + x_i-1 + x_Ci, its rate relative to e0
        r = sum(x[:i], np.zeros(3)) + xc[i]
        rel = sum((np.cross(Om[j], sum(x[j:i], np.zeros(3)) + xc[i]) for j in range(i + 1)), np.zeros(3))
        out[f"p{i + 1}"] = (out["a1"] + np.cross(a0, r) + np.cross(w0, np.cross(w0, r))
                            + 2 * np.cross(w0, rel))
    for i in range(4):               # eqs. 31-34
        Om_sum = sum(Om[:i + 1], np.zeros(3))
        I_i = inertia[i]
        I_last = inertia[2] if (i == 3 and q4_as_printed) else I_i
        out[f"Q{i + 1}"] = (I_i @ (a0 + np.cross(w0, Om_sum)) + (cr(w0) @ I_i - I_i @ cr(w0)) @ (w0 + Om_sum)
                            + (cr(Om_sum) @ I_last - I_last @ cr(Om_sum)) @ w0)
    for i in range(4):               # eqs. 35-38: links i..4 about joint i
        d = np.zeros(3)
        for j in range(i, 4):
            d -= out[f"Q{j + 1}"] + m[j] * np.cross(sum(x[i:j], np.zeros(3)) + xc[j], out[f"p{j + 1}"])
        out[f"d{i + 1}"] = d
        out[f"d{i + 1}_axis"] = float(d @ k["axes"][i])      # eq. 39
    return out


def paper_equations(mech):
    """The paper's equations of motion (eqs. 5-8, ``newton_euler``, eq. 6 corrected) as
    acceleration(p, pd, u, body_acc=None, F_G=(0, 0, 0)) -> pdd (10,) [m/s^2, rad/s^2].

    The paper's equations assume a prescribed body motion: they give the joint torques for a given
    motion of the body (R0, phi, theta, psi), not the body's acceleration. So the body's six
    accelerations are an input (body_acc, default 0: the body at constant rates) returned as given,
    and the leg's four follow from tau(q'') = (tau1, tau2, tau3, foot spring -k4 (q4 - q40)) with u =
    (tau1, tau2, tau3) [N m] and the ground force F_G [N, E components] at the foot tip; tau is
    affine in the leg's accelerations, its matrix formed from five evaluations. Foot damper c4 off
    (the joint friction's, as the other mechanisms' paper equations)."""
    params = dict(mech.params)

    def acceleration(p, pd, u, body_acc=None, F_G=(0.0, 0.0, 0.0)):
        p, pd = np.asarray(p, dtype=float), np.asarray(pd, dtype=float)
        pdd = np.zeros(10)
        pdd[:6] = 0.0 if body_acc is None else np.asarray(body_acc, dtype=float)
        b = newton_euler(params, p, pd, pdd, F_G)
        H = np.empty((4, 4))
        for k in range(4):
            e = pdd.copy()
            e[6 + k] = 1.0
            H[:, k] = newton_euler(params, p, pd, e, F_G) - b
        tau = np.array([*np.asarray(u, dtype=float), -params["k4"] * (p[9] - params["q40"])])
        pdd[6:] = np.linalg.solve(H, tau - b)
        return pdd
    return acceleration
