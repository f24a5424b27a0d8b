"""The paper's printed terms as transcribed (eqs. 9, 11-17, 19-24): the tables, their
abbreviations and the reconstructions of the unreadable entries. Data only (one table per printed
matrix; ``paper.py`` assembles them into the cross-check's terms)."""
from __future__ import annotations

# ==============================================================================================
# Printed terms of the paper, for the cross-check (kind "quantity"; lagrangian_zoo.crosscheck)
#
# Transcribed from the paper's eqs. 9, 11-17 and 20-24 in sympy syntax over the paper coordinates
# (R01 R02 R03 phi theta psi q1..q4), their rates (d + name) and the parameters above. Each term
# is compared with a reference computed from Pinocchio on the URDF (frames, velocities, CRBA, RNEA,
# the foot's frame Jacobian), never from these formulas. Where the transcription is garbled, the
# term is "unreadable" (what can be read is kept) and reconstructed from the paper's own
# definitions (eqs. 19-20: alpha, beta, J, K); where it is legible but wrong, a correction says why.
#
# Readings (stated in the model card, with the counts of each): beta13 = L4 S234 and beta23 = L4 C234
# follow the printed pattern of eq. 19 (their definitions are lost in the transcription), the gammas
# are read from the printed entries (_DEF); eq. 22's product vector: joint rates (chosen) or link
# rates; eq. 23's F_G: on the foot's axes (chosen) or the shoulder's (e11, e12, e13), both with one
# entry in row 1's column 3; the gravity vector of eq. 24 is the gravity acceleration resolved on
# (e13, e11, e12), the order that puts row 1's one entry in column 1 and rows 2-4's in columns 2-3.
# ==============================================================================================

_S = {"S2": "sin(q2)", "C2": "cos(q2)", "S23": "sin(q2 + q3)", "C23": "cos(q2 + q3)",
      "S234": "sin(q2 + q3 + q4)", "C234": "cos(q2 + q3 + q4)"}
_DEF = {  # eq. 19 (and the pattern for beta13, beta23)
    "alpha11": "xC2*S2", "alpha21": "xC2*C2", "alpha12": "xC3*S23", "alpha22": "xC3*C23",
    "alpha13": "xC4*S234", "alpha23": "xC4*C234", "beta11": "L2*S2", "beta21": "L2*C2",
    "beta12": "L3*S23", "beta22": "L3*C23", "beta13": "L4*S234", "beta23": "L4*C234",
    # eq. 20
    "J1": "(I4_33 + m4*xC4**2)", "J2": "(I4_33 + m4*xC4**2 + I3_33 + m3*xC3**2)",
    "J3": "(I4_33 + m4*xC4**2 + I3_33 + m3*xC3**2 + I2_33 + m2*xC2**2)",
    # the gammas of eqs. 21-23 are never defined in the transcription (the text after eq. 19 is lost).
    # Read from the printed entries themselves: lever arms of the links' relative angles, gamma1k the
    # sines, gamma2k the cosines (k = 1: shank-foot, 2: thigh-foot, 3: thigh-shank), gamma14 = L4. With
    # these, eq. 23 in the foot frame agrees entry by entry, and eq. 22's b26, b27, b35 in joint rates
    # show the pattern of the Christoffel terms (model card, "Readings").
    "gamma11": "L3*sin(q4)", "gamma12": "L2*sin(q3 + q4)", "gamma13": "L2*sin(q3)",
    "gamma21": "L3*cos(q4)", "gamma22": "L2*cos(q3 + q4)", "gamma23": "L2*cos(q3)", "gamma14": "L4",
}


def _expand(text: str) -> str:
    """The paper's abbreviations (eqs. 19-20) written out, so every term is over coordinates and
    parameters only."""
    import re
    for key in sorted(_DEF, key=len, reverse=True):
        text = re.sub(rf"\b{key}\b", f"({_DEF[key]})", text)
    for key in sorted(_S, key=len, reverse=True):
        text = re.sub(rf"\b{key}\b", _S[key], text)
    return text


# eq. 11's three printed factors multiplied out (by hand; the check compares each entry)
_A01 = (("cos(theta)*cos(psi)", "cos(theta)*sin(psi)", "-sin(theta)"),
        ("sin(phi)*sin(theta)*cos(psi) - cos(phi)*sin(psi)", "sin(phi)*sin(theta)*sin(psi) + cos(phi)*cos(psi)",
         "sin(phi)*cos(theta)"),
        ("cos(phi)*sin(theta)*cos(psi) + sin(phi)*sin(psi)", "cos(phi)*sin(theta)*sin(psi) - sin(phi)*cos(psi)",
         "cos(phi)*cos(theta)"))


_OMEGA0 = ("dphi - dpsi*sin(theta)", "dtheta*cos(phi) + dpsi*sin(phi)*cos(theta)",
           "dpsi*cos(phi)*cos(theta) - dtheta*sin(phi)")                  # eq. 12
_A10 = {"11": "0", "12": "0", "13": "1", "21": "-sin(q1)", "22": "cos(q1)", "23": "0"}  # eq. 13, rows 1-2
_A10_ROW3 = ("-cos(q1)", "-sin(q1)", "0")   # reconstructed: e13 = e11 x e12
_AJ = {"11": "cos({q})", "12": "sin({q})", "13": "0", "21": "-sin({q})", "22": "cos({q})", "23": "0",
       "31": "0", "32": "0", "33": "1"}                                      # eq. 15


def _omega_chain():
    """Eq. 17 with eqs. 12, 14, 16: omega_i in e0 components (e11 = e03; e_i3 = e13 = (-c1, -s1, 0))."""
    out = {}
    for i in (1, 2, 3, 4):
        rates = " + ".join(f"dq{k}" for k in range(2, i + 1))
        w = list(_OMEGA0)
        w[2] = f"{w[2]} + dq1"
        if i > 1:
            w[0] = f"{w[0]} - ({rates})*cos(q1)"
            w[1] = f"{w[1]} - ({rates})*sin(q1)"
        for k in range(3):
            out[f"omega{i}_{k + 1}"] = w[k]
    return out


def _com_terms():
    """Eq. 9, R_Ci = R0 + X0 + sum x_j + x_Ci, E components: x_1 = L1 e11, x_i = L_i e_i1 with
    e_i1 = C e11 + S e12 from eqs. 13, 15 (rows 1-2 of eq. 13 only), e0 -> E by eq. 11 (A01^T)."""
    angles = ("", "q2", "q2 + q3", "q2 + q3 + q4")
    out = {}
    for i in range(4):
        # the point in e0 components: along e11 = e03 (vertical) and e12 = (-s1, c1, 0) (horizontal)
        vert = [f"L{j + 1}*cos({angles[j]})" if j else "L1" for j in range(i)]
        horiz = [f"L{j + 1}*sin({angles[j]})" for j in range(1, i)]
        vert.append(f"xC{i + 1}*cos({angles[i]})" if i else "xC1")
        if i:
            horiz.append(f"xC{i + 1}*sin({angles[i]})")
        h = "(" + " + ".join(horiz) + ")" if horiz else "0"
        r = (f"(X01 - sin(q1)*{h})", f"(X02 + cos(q1)*{h})", f"(X03 + {' + '.join(vert)})")
        for k in range(3):
            terms = " + ".join(f"({_A01[j][k]})*{r[j]}" for j in range(3))
            out[f"RC{i + 1}_{k + 1}"] = f"R0{k + 1} + {terms}"
    return out


# eq. 21: H; eq. 20 K's enter B only
_H = {
    "11": None, "12": "0", "13": "0", "14": "0",
    "22": None, "23": None, "24": None, "33": None, "34": None, "44": "I4_33 + m4*xC4**2",
}
_H_UNREADABLE = {
    "11": "b11 = I1,11 + I2,11 C1^2 + I3,12 S2^2 + m1 s11^2 + I3,11 C11^2 + I3,12 S21^2 + m2(t11 + t12 + t13 + t14)^2",
    "22": "J3 + m3(L1^2 + 2 xCI tII) + m4[L1^2 + L3^2 + 2(L3 tII + xC4(t24 + tII))] (the gamma/tau are never defined)",
    "23": "J1 + m4 L3^2 + (m1 xC1 + m4 L2) g23 + m4 xC4(2 g11 + g22) (printed as h12; gammas undefined)",
    "24": "J1 + m4 xC4(g21 + g21) (printed as h42 = h14)",
    "33": "J1 + m4(L3^2 + 2 xC4 g11) (printed as h13)",
    "34": "I1 + m4 xC4 g21 (printed as n43 h34)",
}
# reading "gammas" of h23, h24, h33, h34: the printed texts taken as the entries they stand beside (their
# labels h12, h42 = h14, h13, n43 h34 are garbled), "I1" (undefined: a random symbol) as printed
_H_GAMMA = {
    "23": ("J1 + m4*L3**2 + (m1*xC1 + m4*L2)*gamma23 + m4*xC4*(2*gamma11 + gamma22)",
           "J2 (not J1), m3 xC3 + m4 L3 (not m1 xC1 + m4 L2) and gamma21 (not gamma11): four misprints"),
    "24": ("J1 + m4*xC4*(gamma21 + gamma21)", "gamma22 + gamma21: the second gamma21 is gamma22"),
    "33": ("J1 + m4*(L3**2 + 2*xC4*gamma11)", "J2 (not J1) and gamma21 (not gamma11)"),
    "34": ("I1 + m4*xC4*gamma21", "J1 printed as I1 (undefined)"),
}
_H_RECON = {   # from eqs. 19-20 and the links of eq. 9 (the shoulder axis e11, the planar hip-knee-foot)
    "11": "I1_11 + I2_11*C2**2 + I2_22*S2**2 + I3_11*C23**2 + I3_22*S23**2 + I4_11*C234**2 + I4_22*S234**2"
          " + m2*alpha11**2 + m3*(beta11 + alpha12)**2 + m4*(beta11 + beta12 + alpha13)**2",
    "22": "J3 + m3*(L2**2 + 2*L2*xC3*cos(q3)) + m4*(L2**2 + L3**2 + 2*(L2*L3*cos(q3) + xC4*(L2*cos(q3 + q4)"
          " + L3*cos(q4))))",
    "23": "J2 + m4*L3**2 + (m3*xC3 + m4*L3)*L2*cos(q3) + m4*xC4*(2*L3*cos(q4) + L2*cos(q3 + q4))",
    "24": "J1 + m4*xC4*(L2*cos(q3 + q4) + L3*cos(q4))",
    "33": "J2 + m4*(L3**2 + 2*xC4*L3*cos(q4))",
    "34": "J1 + m4*xC4*L3*cos(q4)",
}
# eq. 23, reading "e1 frame": F_G on (e11, e12, e13); tau = ... + A F_G
_A = {"11": "0", "12": "0", "13": "-beta11 - beta12 - beta13", "21": None, "22": None, "23": "0",
      "31": None, "32": None, "33": "0", "41": "0", "42": None, "43": "0"}
_A_UNREADABLE = {"21": "a2 = g11 + g12 (gamma undefined)", "22": "a3 = g21 + g22 + g14",
                 "31": "a4 = g11", "32": "a5 = g21 + g14", "42": "a6 = g14"}
_A_RECON = {"21": "beta11 + beta12 + beta13", "22": "-(beta21 + beta22 + beta23)",
            "31": "beta12 + beta13", "32": "-(beta22 + beta23)", "42": "-beta23"}
# eq. 23, reading "foot frame" (chosen): F_G on the foot's axes (e41, e42, e43), the frame of the foot's
# force sensor (Fig. 1), and tau + A F_G = ... (A = J^T of the foot tip): every printed entry of rows
# 2-4 reads with the gammas above; a force along e41 has no lever about the ankle (A_41 = 0)
_A_FOOT = {"11": "0", "12": "0", "13": "-beta11 - beta12 - beta13", "21": "gamma11 + gamma12",
           "22": "gamma21 + gamma22 + gamma14", "23": "0", "31": "gamma11", "32": "gamma21 + gamma14", "33": "0",
           "41": "0", "42": "gamma14", "43": "0"}
_A_FOOT_CORR = {"13": ("beta11 + beta12 + beta13",
                       "row 1 of eq. 23 has the opposite sign convention from rows 2-4 (tau + A F_G = ...; with "
                       "rows 2-4's convention the shoulder's lever is +(beta11 + beta12 + beta13)); eq. 24's row 1 "
                       "has the same sign flip against its rows 2-4 (G_11)")}
# eq. 24: gravity acceleration on (e13, e11, e12); tau = ... + G g
_G = {"11": "m2*alpha11 + m2*(beta11 + alpha12) + m4*(beta11 + beta12 + alpha13)",
      "12": "0", "13": "0", "21": "0", "22": "g1", "23": None, "31": "0", "32": None,
      "33": "-m3*alpha22 - m4*(beta22 + alpha23)", "41": "0", "42": None, "43": None}
_G_UNREADABLE = {"23": "g2 = -m1 a21 - m2(b21 + a22) - m4(b12 + b22 + a23)",
                 "32": "g3 = m3 a12 + m4(b12 + a12)", "42": "g5 = -m4 a21 - m4 a22",
                 "43": "u_n = -m_n n_23 (g6)"}
_G1 = "m2*alpha11 + m3*(beta11 + alpha12) + m4*(beta11 + beta12 + alpha13)"
_G_RECON = {"23": "-m2*alpha21 - m3*(beta21 + alpha22) - m4*(beta21 + beta22 + alpha23)",
            "32": "m3*alpha12 + m4*(beta12 + alpha13)", "42": "m4*alpha13", "43": "-m4*alpha23"}


# eq. 22: B (4 x 7) times the velocity products; the product vector is not printed. Reading "link
# rates" (the other reading, "joint rates", is below and chosen): (q1'^2, q1'q2', q1'q3', q1'q4',
# w2^2, w3^2, w4^2) with w2 = q2', w3 = q2' + q3', w4 = q2' + q3' + q4'
# (the link rates of the hip-knee-foot plane): row 1's only entries are the q1' q_j' products of
# d(h11 q1')/dt, rows 2-4 the centrifugal q1'^2 of -(1/2) dh11/dq_i and the planar chain's, whose
# velocity terms are centripetal, w_k^2 only. K1..K3 of eq. 20.
_K = {"K1": "2*(I2_11 - I2_22)*S2*C2", "K2": "2*(I3_11 - I3_22)*S23*C23", "K3": "2*(I4_11 - I4_22)*S234*C234"}
_B = {
    "12": "K1 + K2 + K3 + 2*m2*alpha11*alpha21 + 2*m3*(beta11 + alpha12)*(beta21 + alpha22)"
          " + 2*m4*(beta11 + beta12 + alpha13)*(beta21 + beta22 + alpha23)",   # printed alpha32: read alpha23
    "13": "K2 + K1 + 2*m3*(beta11 + alpha12)*alpha22 + 2*m4*(beta11 + beta12 + alpha13)*(beta22 + alpha23)",
    "14": "K3 + 2*m4*(beta11 + beta12 + alpha12)*alpha22",
    "21": "1/2*(K1 + K2 + K3) - m2*alpha11*alpha21 - m3*(beta11 + alpha12)*(beta21 + alpha22)"
          " - m4*(beta11 + beta12 + alpha13)*(beta21 + beta22 + alpha23)",
    "31": "1/2*(K1 + K3) - m3*(beta11 + alpha12)*alpha22 - m4*(beta11 + beta12 + alpha13)*(beta11 + alpha23)",
    "41": "1/2*K3 - m4*(beta11 + beta12 + alpha13)*alpha22",
    "11": "0", "15": "0", "16": "0", "17": "0", "22": "0", "23": "0", "24": "0", "25": "0", "26": None,
    "27": None, "32": "0", "33": "0", "34": "0", "35": None, "36": "0", "37": "0", "42": "0", "43": "0",
    "44": "0", "45": None, "46": None, "47": None,
}
_B_CORR = {
    "12": ("-(K1 + K2 + K3) + 2*m2*alpha11*alpha21 + 2*m3*(beta11 + alpha12)*(beta21 + alpha22)"
           " + 2*m4*(beta11 + beta12 + alpha13)*(beta21 + beta22 + alpha23)",
           "b12 = dh11/dq2: the K's enter with the sign of b21 = -(1/2) dh11/dq2 (eq. 20's K_i = "
           "-d(I_i,11 C^2 + I_i,22 S^2)/dq2)"),
    "13": ("-(K2 + K3) + 2*m3*(beta11 + alpha12)*alpha22 + 2*m4*(beta11 + beta12 + alpha13)*(beta22 + alpha23)",
           "b13 = dh11/dq3: K3 (link 4 turns with q3), not K1, with the K's sign as in b12"),
    "14": ("-K3 + 2*m4*(beta11 + beta12 + alpha13)*alpha23",
           "b14 = dh11/dq4: alpha13 and alpha23 (link 4's COM), the K sign as in b12"),
    "31": ("1/2*(K2 + K3) - m3*(beta11 + alpha12)*alpha22 - m4*(beta11 + beta12 + alpha13)*(beta22 + alpha23)",
           "b31 = -(1/2) dh11/dq3 = -b13/2: K2 + K3 and beta22 (printed K1, beta11)"),
    "41": ("1/2*K3 - m4*(beta11 + beta12 + alpha13)*alpha23", "b41 = -b14/2: alpha23, not alpha22"),
    "25": (None, "printed 0, but the hip's centripetal acceleration L2 w2^2 carried by links 3 and 4 has "
           "the levers xC3 S3, L3 S3 + xC4 S34 about the hip (eq. 7)"),
    "36": (None, "printed 0, but link 4's COM is off the shank's line by xC4 S4: the shank's centripetal "
           "acceleration L3 w3^2 has a lever about the knee (eq. 6)"),
    "37": (None, "printed 0, but the foot's own centripetal acceleration xC4 w4^2 has the lever L3 S4 "
           "about the knee (eq. 6)"),
}
_B_UNREADABLE = {"26": "b28 = -2(m3 xC3 T13 + m4 xC4 T12)", "27": "b27 = -(m3 xC3 T13 + m4 xC4 T12)",
                 "35": "b35 = (m3 xC3 + m4 L3) g11 + m4 xC4 g12", "45": "b42 = m4 xC4(g11 + g12 + xC4)",
                 "46": "b46 = 2 m4 xC4(g11 + g12 + xC4)", "47": "b_st = m4 x_cs(g11 + g12 + x_cd)"}


def _centripetal(i, k):
    """Coefficient of w_k^2 in tau_i (i, k = 2..4) from eqs. 5-8: sum over links j >= i of
    m_j (s_i + ... + x_Cj) x (centripetal acceleration of C_j), the acceleration's w_k^2 part being
    -L_k e_k1 (k < j) or -x_Cj e_j1 (k = j); (e_l1 x e_k1) . e3 = sin(theta_k - theta_l)."""
    def angle(a, b):   # theta_b - theta_a of the links' absolute angles in the leg plane: (sign, sin)
        lo, hi = min(a, b), max(a, b)
        return (1 if b > a else -1), "sin(" + " + ".join(f"q{n}" for n in range(lo + 1, hi + 1)) + ")"
    text = ""
    for j in range(max(i, k), 5):
        acc = f"L{k}" if k < j else f"xC{j}"
        for l_ in range(i, j + 1):
            if l_ == k:
                continue
            lever = f"L{l_}" if l_ < j else f"xC{j}"
            sign, sn = angle(l_, k)
            text += (" - " if sign > 0 else " + ") + f"m{j}*{lever}*{acc}*{sn}"
    text = text.strip()
    return ("-" + text[2:] if text.startswith("- ") else text[2:]) if text else "0"


_B_RECON = {f"{i}{k + 3}": _centripetal(i, k) for i in (2, 3, 4) for k in (2, 3, 4)}
# the velocities that pick one column of the product vector (q1', q2', q3', q4')
_B_COLUMNS = {1: (1, 0, 0, 0), 5: (0, 1, -1, 0), 6: (0, 0, 1, -1), 7: (0, 0, 0, 1)}

# eq. 22, reading "joint rates" (chosen): the product vector is (q1'^2, q1'q2', q1'q3', q1'q4', q2'^2,
# q2'q3', q3'^2). Columns 1-4 read as in the link-rate reading; columns 5-7 as printed, with the gammas
# above. The vector has no q4' products: their coefficients in rows 2 and 3 are not zero, so the reading
# names six omitted entries b28 ... b3_10 (columns 8-10: q2'q4', q3'q4', q4'^2; row 4's are zero).
_B_JOINT = {"25": "0", "26": "-2*(m3*xC3*gamma13 + m4*xC4*gamma12)", "27": "-(m3*xC3*gamma13 + m4*xC4*gamma12)",
            "35": "(m3*xC3 + m4*L3)*gamma11 + m4*xC4*gamma12", "36": "0", "37": "0",
            "45": None, "46": None, "47": None}
_B_JOINT_CORR = {
    "26": ("-2*(m3*xC3*gamma13 + m4*L3*gamma13 + m4*xC4*gamma12)",
           "b26 = dh22/dq3 = 2 b27: the printed 2:1 pattern, but m4 L3 gamma13 (link 4's mass at the knee, "
           "L3 from it) is missing"),
    "27": ("-(m3*xC3*gamma13 + m4*L3*gamma13 + m4*xC4*gamma12)",
           "b27 = dh23/dq3 - (1/2) dh33/dq2: m4 L3 gamma13 is missing, as in b26"),
    "35": ("(m3*xC3 + m4*L3)*gamma13 + m4*xC4*gamma12",
           "b35 = -(1/2) dh22/dq3 = -b26/2: gamma13 (the thigh-shank angle q3), printed gamma11"),
}
_B_JOINT_RECON = {"45": "m4*xC4*(gamma11 + gamma12)", "46": "2*m4*xC4*gamma11", "47": "m4*xC4*gamma11"}
_B_JOINT_OMITTED = {"28": "-2*m4*xC4*(gamma11 + gamma12)", "29": "-2*m4*xC4*(gamma11 + gamma12)",
                    "2_10": "-m4*xC4*(gamma11 + gamma12)", "38": "-2*m4*xC4*gamma11", "39": "-2*m4*xC4*gamma11",
                    "3_10": "-m4*xC4*gamma11"}
_JOINT_PRODUCTS = {5: (2, 2), 6: (2, 3), 7: (3, 3), 8: (2, 4), 9: (3, 4), 10: (4, 4)}   # (k, l): q_k' q_l'
