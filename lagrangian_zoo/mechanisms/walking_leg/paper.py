"""walking_leg's paper: the citation, the readings of its printed terms and their assembly into the
cross-check's ``PrintedTerms`` (terms, corrections with their reasons, references, errata)."""
from __future__ import annotations

from ...errors import ZooError
from ...spec import Citation
from .model import LEG_JOINTS
from .newton_euler import paper_equations
from .paper_terms import (_A, _A01, _A10, _A10_ROW3, _A_FOOT, _A_FOOT_CORR, _A_RECON, _A_UNREADABLE, _AJ, _B,
                          _B_CORR, _B_JOINT, _B_JOINT_CORR, _B_JOINT_OMITTED, _B_JOINT_RECON, _B_RECON, _B_UNREADABLE,
                          _G, _G1, _G_RECON, _G_UNREADABLE, _H, _H_GAMMA, _H_RECON, _H_UNREADABLE, _JOINT_PRODUCTS,
                          _K, _OMEGA0, _com_terms, _expand, _omega_chain)
from .references import (_ref_A, _ref_A_foot, _ref_B, _ref_B_joint, _ref_com, _ref_G, _ref_H, _ref_omega,
                         _ref_rotation)

CITATION = Citation(
    title="Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle",
    kind="journal article", venue="Journal of the Arkansas Academy of Science 53", year=1999,
    url="http://scholarworks.uark.edu/jaas/vol53/iss1/24",
    note="the authors are not given in the transcription the model was built from; the URL is the one "
         "printed in it; no DOI is known")


READINGS = {"B": ("joint rates", "link rates"), "A": ("foot frame", "e1 frame"),
            "H": ("unreadable", "gammas")}   # the chosen one first


def printed_term_data(b_basis: str = "joint rates", a_frame: str = "foot frame", h_form: str = "unreadable"):
    """The terms as plain data: (name, printed or None, equation, reference key, unreadable text,
    correction expression or None, correction reason), and the reference functions.

    b_basis: eq. 22's product vector, "joint rates" (q1'^2, q1'q2', q1'q3', q1'q4', q2'^2, q2'q3', q3'^2)
    or "link rates" (..., w2^2, w3^2, w4^2); a_frame: eq. 23's F_G on "foot frame" (e41, e42, e43;
    tau + A F_G = ...) or "e1 frame" (e11, e12, e13; tau = ... + A F_G); h_form: h23, h24, h33, h34
    "unreadable" (mislabelled, J's and gammas mixed up) or read as printed with the gammas ("gammas").
    See ``READINGS``."""
    if b_basis not in READINGS["B"] or a_frame not in READINGS["A"] or h_form not in READINGS["H"]:
        raise ZooError(f"walking_leg readings: b_basis {b_basis!r} must be one of {READINGS['B']}, "
                       f"a_frame {a_frame!r} one of {READINGS['A']}, h_form {h_form!r} one of {READINGS['H']}")
    rows, refs = [], {}

    def add(name, printed, eq, ref_fn, unreadable="", corrected=None, reason=""):
        refs[name] = ref_fn
        reason = reason + "." if reason and not reason.endswith(".") else reason
        rows.append((name, None if printed is None else _expand(printed), eq, name, unreadable,
                     None if corrected is None else _expand(corrected), reason))

    _add_kinematics(add)
    _add_H(add, h_form)
    _add_A(add, a_frame)
    _add_G(add)
    _add_eq6(add)
    if b_basis == "joint rates":
        _add_B_joint(add)
    else:
        _add_B_link(add)
    return rows, refs


def _add_kinematics(add):
    """Eqs. 9, 11-17: the frames, the angular velocities and the centres of mass."""
    for i in range(3):
        for j in range(3):
            add(f"A01_{i + 1}{j + 1}", _A01[i][j], "eq. 11", _ref_rotation("E", "body_e0", i, j))
    for k, text in enumerate(_OMEGA0):
        add(f"omega0_{k + 1}", text, "eq. 12", _ref_omega("root_joint", k))
    for ij, text in _A10.items():
        add(f"A10_{ij}", text, "eq. 13", _ref_rotation("body_e0", "shoulder", int(ij[0]) - 1, int(ij[1]) - 1))
    for k, text in enumerate(_A10_ROW3):
        add(f"A10_3{k + 1}", None, "eq. 13", _ref_rotation("body_e0", "shoulder", 2, k),
            unreadable="row 3 prints two entries, '-cos q1 - sin q1' and '0', for three columns",
            corrected=text, reason="row 3 is e13 = e11 x e12 of rows 1-2 (a right-handed frame)")
    for i, (joint, parent) in enumerate((("hip", "shoulder"), ("knee", "hip"), ("foot", "knee")), start=2):
        for ij, text in _AJ.items():
            add(f"A{i}{i - 1}_{ij}", text.format(q=f"q{i}"), "eq. 15",
                _ref_rotation(parent, joint, int(ij[0]) - 1, int(ij[1]) - 1))
    for name, text in _omega_chain().items():
        i, k = int(name[5]), int(name[7]) - 1
        add(name, text, "eqs. 12, 14, 16, 17", _ref_omega(LEG_JOINTS[i - 1], k))
    for name, text in _com_terms().items():
        i, k = int(name[2]), int(name[4]) - 1
        add(name, text, "eq. 9 (with eqs. 11, 13, 15)", _ref_com(LEG_JOINTS[i - 1], k))


def _add_H(add, h_form):
    """Eq. 21: the leg's mass matrix H (h23-h34 per ``h_form``)."""
    for ij, text in _H.items():
        i, j = int(ij[0]), int(ij[1])
        if h_form == "gammas" and ij in _H_GAMMA:
            printed, reason = _H_GAMMA[ij]
            add(f"h{ij}", printed, "eq. 21", _ref_H(i, j), corrected=_H_RECON[ij], reason=reason)
        elif text is None:
            add(f"h{ij}", None, "eq. 21", _ref_H(i, j), unreadable=_H_UNREADABLE[ij], corrected=_H_RECON[ij],
                reason="the leg's inertia about the joint axes, from eqs. 19-20 and the link geometry of eq. 9")
        else:
            add(f"h{ij}", text, "eq. 21", _ref_H(i, j))


def _add_A(add, a_frame):
    """Eq. 23: the ground force's matrix A, F_G on the foot's axes or the shoulder's (``a_frame``)."""
    for ij, text in (_A_FOOT.items() if a_frame == "foot frame" else ()):
        i, j = int(ij[0]), int(ij[1]) - 1
        fix = _A_FOOT_CORR.get(ij)
        add(f"A_{ij}", text, "eq. 23", _ref_A_foot(i, j), corrected=fix and fix[0], reason=fix[1] if fix else "")
    for ij, text in (_A.items() if a_frame == "e1 frame" else ()):
        i, j = int(ij[0]), int(ij[1]) - 1
        if text is None:
            add(f"A_{ij}", None, "eq. 23", _ref_A(i, j), unreadable=_A_UNREADABLE[ij], corrected=_A_RECON[ij],
                reason="-(s_i + ... + s_4) x F_G of eqs. 5-8 along the joint axis, with eq. 19's beta")
        elif ij == "41":
            add(f"A_{ij}", text, "eq. 23", _ref_A(i, j), corrected="beta13",
                reason="printed 0, but a force along e11 has the lever L4 S234 about the ankle (eq. 5: "
                       "-s_4 x F_G), as row 3's entry a4 does about the knee")
        else:
            add(f"A_{ij}", text, "eq. 23", _ref_A(i, j))


def _add_G(add):
    """Eq. 24: the gravity matrix G (gravity acceleration on e13, e11, e12)."""
    for ij, text in _G.items():
        i, j = int(ij[0]), int(ij[1]) - 1
        if ij == "11":
            add(f"G_{ij}", text, "eq. 24", _ref_G(i, j), corrected=f"-({_G1})",
                reason="g1 prints m2 for m3 (a5, read as alpha13, likewise; g3 and g2 show the pattern), "
                       "and row 1 needs the opposite sign of row 2's g1: the shoulder torque is "
                       "-sum m_k (s x g) . e11 = -g1 g_e13, the hip's +g1 g_e11")
        elif ij == "22":
            add(f"G_{ij}", text.replace("g1", f"({_G['11']})"), "eq. 24", _ref_G(i, j),
                corrected=f"{_G1}", reason="row 2's g1 is row 1's: m2 printed for m3 in its second term")
        elif text is None:
            add(f"G_{ij}", None, "eq. 24", _ref_G(i, j), unreadable=_G_UNREADABLE[ij], corrected=_G_RECON[ij],
                reason="-(s_i + ... + x_Ck) x m_k g of eqs. 5-8 along the joint axis, with eq. 19's alpha, beta")
        else:
            add(f"G_{ij}", text, "eq. 24", _ref_G(i, j))


def _add_B_link(add):
    """Eq. 22 in the link-rate reading: B on (q1'^2, q1'q2', q1'q3', q1'q4', w2^2, w3^2, w4^2)."""
    for ij, text in _B.items():
        i, j = int(ij[0]), int(ij[1])
        text = _with_K(text)
        if text is None:
            add(f"b{ij}", None, "eq. 22", _ref_B(i, j), unreadable=_B_UNREADABLE[ij], corrected=_B_RECON[ij],
                reason="the centripetal torques of eqs. 5-8 (link rates w_k^2) with eq. 19's lengths")
        elif ij in _B_CORR:
            add(f"b{ij}", text, "eq. 22", _ref_B(i, j), corrected=_with_K(_B_CORR[ij][0] or _B_RECON[ij]),
                reason=_B_CORR[ij][1])
        else:
            add(f"b{ij}", text, "eq. 22", _ref_B(i, j))


def _with_K(text):
    """``text`` with eq. 20's K1..K3 written out (None stays None)."""
    for key, val in _K.items():
        text = None if text is None else text.replace(key, f"({val})")
    return text


def _add_B_joint(add):
    """Eq. 22 in the joint-rate reading: columns 1-4 as in the link-rate reading, 5-7 from _B_JOINT,
    and the omitted q4' columns."""
    for ij, text in _B.items():
        i, j = int(ij[0]), int(ij[1])
        ref = _ref_B_joint(i, j)
        if ij in _B_JOINT:
            text = _B_JOINT[ij]
            if text is None:
                add(f"b{ij}", None, "eq. 22", ref, unreadable=_B_UNREADABLE[ij], corrected=_B_JOINT_RECON[ij],
                    reason="the Christoffel terms of eq. 21's H (joint rates) with the gammas of eqs. 21-23")
            elif ij in _B_JOINT_CORR:
                add(f"b{ij}", text, "eq. 22", ref, corrected=_B_JOINT_CORR[ij][0], reason=_B_JOINT_CORR[ij][1])
            else:
                add(f"b{ij}", text, "eq. 22", ref)
        elif ij in _B_CORR:
            add(f"b{ij}", _with_K(text), "eq. 22", ref, corrected=_with_K(_B_CORR[ij][0]), reason=_B_CORR[ij][1])
        else:
            add(f"b{ij}", _with_K(text), "eq. 22", ref)
    for ij, corr in _B_JOINT_OMITTED.items():
        i, j = int(ij[0]), int(ij[1:].lstrip("_"))
        add(f"b{ij}", None, "eq. 22", _ref_B_joint(i, j), corrected=corr,
            reason=f"not in the printed product vector, which has no q4' products: the coefficient of "
                   f"q{_JOINT_PRODUCTS[j][0]}'q{_JOINT_PRODUCTS[j][1]}' in row {i} (Christoffel term of eq. 21's H)")


# eq. 6 (the knee, joint 3) as printed has no ground-force term; eqs. 5, 7, 8 and eq. 23's row 3 have it
_EQ6_FG = {"1": "beta12 + beta13", "2": "-(beta22 + beta23)"}


def _add_eq6(add):
    """Eq. 6's ground-force part of tau3 per unit force along e11, e12 (tau3 = ... - (x3 + x4) x F_G)."""
    for k, corr in _EQ6_FG.items():
        add(f"eq6_FG{k}", "0", "eq. 6", _ref_A(3, int(k) - 1), corrected=corr,
            reason="eq. 6 drops -(x3 + x4) x F_G, which eq. 5 (-x4 x F_G), eq. 7, eq. 8 and eq. 23's row 3 "
                   "have: the ground force's lever about the knee")


TERM_RANGES = {"theta": (-1.3, 1.3)}   # away from the Euler angles' gimbal lock at theta = +-pi/2
GAMMA_RANGES = {**TERM_RANGES, "I1": (0.0, 1e-4)}   # reading "gammas": h34's undefined I1, any value


def build_printed_terms(b_basis: str = "joint rates", a_frame: str = "foot frame", h_form: str = "unreadable"):
    """A crosscheck.PrintedTerms of the data above (the chosen readings of eqs. 22 and 23, the others
    as ``readings``), or None when the cross-check lacks the "quantity" kind."""
    from ... import crosscheck
    if "reference" not in getattr(crosscheck.Term, "__dataclass_fields__", {}):
        return None
    rows, refs = printed_term_data(b_basis, a_frame, h_form)
    terms = tuple(crosscheck.Term(name, "quantity", printed=printed, equation=eq, reference=ref,
                                  unreadable=unreadable, group=eq)   # one scale per printed matrix
                  for name, printed, eq, ref, unreadable, _, _ in rows)
    corrections = tuple(crosscheck.Correction(name, reason, expr=corr)
                        for name, _, _, _, _, corr, reason in rows if corr is not None)
    chosen = (b_basis, a_frame, h_form) == (READINGS["B"][0], READINGS["A"][0], READINGS["H"][0])
    readings = ()
    if chosen:
        readings = (
            crosscheck.Reading("eq. 22 in link rates", "B multiplies (q1'^2, q1'q2', q1'q3', q1'q4', w2^2, w3^2, "
                               "w4^2), w2 = q2', w3 = q2' + q3', w4 = q2' + q3' + q4' (complete, but b25, b36, b37 "
                               "fail and b26, b27, b35 do not read)",
                               lambda: build_printed_terms(READINGS["B"][1], a_frame)),
            crosscheck.Reading("eq. 23 on (e11, e12, e13)", "F_G on the shoulder frame, tau = ... + A F_G (A_41 "
                               "fails; rows 2-4 do not read with any gammas)",
                               lambda: build_printed_terms(b_basis, READINGS["A"][1])),
            crosscheck.Reading("eq. 21's h23-h34 with the gammas", "the garbled h23, h24, h33, h34 read as printed "
                               "beside them, with the gammas (as many agree, more errata: J1 for J2, gamma11 for "
                               "gamma21, I1 for J1)", lambda: build_printed_terms(b_basis, a_frame, READINGS["H"][1])))
    return crosscheck.PrintedTerms(source="eqs. 6, 9, 11-17, 19-24 of the paper", terms=terms,
                                   corrections=corrections, references=refs, equations=paper_equations,
                                   ranges=GAMMA_RANGES if h_form == "gammas" else TERM_RANGES,
                                   inputs=("tau1", "tau2", "tau3"),
                                   reading=f"eq. 22 in {b_basis}, eq. 23 in the {a_frame}, h23-h34 {h_form}",
                                   readings=readings)
# ================================ end of the printed terms ====================================
