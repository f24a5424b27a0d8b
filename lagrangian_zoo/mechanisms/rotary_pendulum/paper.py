"""Printed terms of the paper (section 3) for the cross-check, its citation and its errata.

Paper: ``CITATION`` ("Design of rotary inverted pendulum swinging-up and stabilizing"; for
maintainers: transcribed in shared/seeds/003_ca2ebd83a38c0c12.txt).
"""
from __future__ import annotations

import math

from ...crosscheck import Assumption, Correction, PrintedTerms, Term
from ...spec import Citation

# The transcription names only the title: no authors, venue, year or DOI, so none is given here.
CITATION = Citation(
    title="Design of rotary inverted pendulum swinging-up and stabilizing", kind="article",
    note="authors, venue and year are not given in the transcription the model was built from; no DOI is known")

# ==============================================================================================
# Printed terms of the paper, for the cross-check (lagrangian_zoo.crosscheck; issue 3)
#
# Transcribed from section 3 of the paper (CITATION) as printed, typos and all,
# in sympy syntax: q1..q3 the coordinates, dq1..dq3 their rates (the paper's q1' ...), tau1, tau2
# the torques, the other names the parameters (model.PARAMETERS). Each correction below is a transcription
# typo shown by the paper's own equations (eq. 15 against eq. 13, dimensions) and checked by
# `lagrangian-zoo check rotary_pendulum`: the corrected term agrees with the Euler-Lagrange
# terms of the corrected energies and with Pinocchio on the URDF.
#
# Not printed: eq. 16 uses C32 and C33 in its third row but the paper never defines them. They
# are transcribed as "not printed" and so count as 0 as printed (what a reader implementing
# eq. 16 gets); C32 is needed (correction below), C33 = 0 is right.
#
# The paper's C is not the Christoffel form (its C11, C22, C23 are entries of dM/dt, twice the
# Christoffel values): entries are judged by their rows' products C(q, q')q' (see crosscheck).
# ==============================================================================================

_EQ16 = "eq. 16"
_M = {  # eq. 16, "Where" block
    "11": "J1 + J2 + m1*l1**2 + m2*L1**2 + m2*l2**2 + m3*L1**2 + m3*L2**2 + 2*m2*L1*L2*cos(q2)"
          " + m3*l3**2*sin(q3)**2 + 2*m3*l3*L1*sin(q2)*sin(q3) + 2*m3*L1*L2*cos(q2)",
    "12": "J2 + m2*l2**2 + m3*L2**2 + m2*L1*l2*cos(q2) + m3*l3*L1*sin(q2)*sin(q3) + m3*L1*L2*cos(q2)"
          " + m3*l3**2*sin(q3)**2",
    "13": "-m3*L2*l3*cos(q3) - m3*l3*L1*cos(q2)*cos(q3)",
    "21": "= M12",
    "22": "J2 + m2*l2**2 + m3*L2**2 + m3*l3**2*sin(q3)**2",
    "23": "-m3*L2*l3*cos(q3)",
    "31": "= M13",
    "32": "= M23",
    "33": "J3 + m3*l3**2",
}
_C = {
    "11": "-2*dq2*m2*L1*l2*sin(q2) + dq3*m3*l3**2*sin(2*q2) + 2*dq2*m3*l3*L1*cos(q2)*sin(q3)"
          " + 2*dq3*m3*l3*L1*sin(q2)*cos(q3) - 2*dq2*m3*L1*L2*sin(q2)",
    "12": "-dq2*m2*L1*l2*sin(q2) + dq3*m3*l3**2*sin(2*q3) - 2*dq3*m3*l3*L1*sin(q2)*cos(q3)"
          " + dq2*m3*l3*L1*cos(q2)*sin(q3) - dq2*m3*L1*L2*sin(q2)",
    "13": "dq3*m3*L2*l3*sin(q3) + dq3*m3*l3*L1*sin(q3)*cos(q2)",
    "21": "-3*dq2*m2*L1*l2*sin(q2) + dq3*m3*l3**2*sin(2*q3) - 2*dq1*m2*L1*l2*sin(q2)"
          " - dq1*m3*l3*L1*sin(q3)*cos(q2) + dq1*m3*L1*L2*sin(q2)",
    "22": "dq3*m3*l3**2*sin(2*q3)",
    "23": "dq3*m3*l3*L2*sin(q3)",
    "31": "dq3*m3*l3*L1*cos(q2)*cos(q3) + 1/2*dq1*m3*l3**2*sin(2*q3) + dq2*m3*l3**2*sin(2*q2)"
          " - dq1*m3*l3*L1*sin(q3)*cos(q2) - dq1*m3*l3*L1*sin(q3)*sin(q2)",
    "32": None,   # not printed
    "33": None,   # not printed
}
_NOT_PRINTED = "not printed (eq. 16 uses it, the paper never defines it); taken as 0"


def _matrix_terms(symbol, kind, entries):
    out = []
    for ij, text in entries.items():
        same = text[2:] if text and text.startswith("= ") else None
        out.append(Term(f"{symbol}{ij}", kind, (int(ij[0]), int(ij[1])), None if same else text, _EQ16,
                        same_as=same, note="" if text else _NOT_PRINTED))
    return out


_TERMS = tuple(
    _matrix_terms("M", "M", _M) + _matrix_terms("C", "C", _C)
    + [Term(f"G{i}", "G", (i,), e, _EQ16) for i, e in ((1, "0"), (2, "0"), (3, "-m3*g*l3*sin(q3)"))]
    + [Term(f"Fv{i}", "Fv", (i,), f"b{i}*dq{i}", _EQ16) for i in (1, 2, 3)]
    + [Term(f"Q{i}", "Q", (i,), e, _EQ16, note="right-hand side of eq. 16")
       for i, e in ((1, "tau1"), (2, "tau2"), (3, "0"))]
    + [Term("Ek1", "energy", (), "1/2*m1*l1**2*dq1**2 + 1/2*J1*dq1**2", "eq. 11", energy="kinetic",
            bodies=("joint1",)),
       Term("Ek2", "energy", (), "1/2*m2*(L1**2*dq1**2 + l2**2*(dq1 + dq2)**2"
            " + 2*L1*l2*dq1*(dq1 + dq2)*cos(dq2)) + 1/2*J2*(dq1 + dq2)**2", "eq. 12", energy="kinetic",
            bodies=("joint2",)),
       Term("Ek3", "energy", (), "1/2*J3*dq3**2 + 1/2*m3*(L1**2*dq1**2 + l3**2*dq3**2"
            " + (dq1 + dq2)**2*l3**2*sin(q3)**2 + (dq1 + dq2)**2*L2**2 - 2*dq3*(dq1 + dq2)*l3*L2*cos(q2)"
            " - 2*dq1*dq3*cos(q3) + 2*dq1*(dq1 + dq2)*l3*L1*sin(q2)*sin(q3)"
            " + 2*dq1*(dq1 + dq2)*L1*L2*cos(q2))", "eq. 13", energy="kinetic", bodies=("joint3",)),
       Term("Ep", "energy", (), "m3*g*l3*(cos(q3) - 1)", "eqs. 5-7", energy="potential",
            note="Ep1 = Ep2 = 0 (eq. 5), Ep3 of eq. 6; compared up to a constant"),
       Term("L", "energy", (), "1/2*dq1**2*(J1 + m1*l1**2) + 1/2*J2*(dq1 + dq2)**2"
            " + 1/2*m2*(L1**2*dq1**2 + l2**2*(dq1 + dq2)**2 + 2*L1*l2*dq1*(dq1 + dq2)*cos(dq2))"
            " + 1/2*J3*dq3**2 + 1/2*m3*(L1**2*dq1**2 + l3*dq3**2*1 + (dq1 + dq2)**2*l3**2*sin(q3)"
            " + (dq1 + dq2)**2*L2**2 - 2*dq3*(dq1 + dq2)*l3*L2*cos(q3) - 2*dq1*dq3*cos(q2)*cos(q3)"
            " + 2*dq1*(dq1 + dq2)*l3*L1*sin(q2)*sin(q3) + 2*dq1*(dq1 + dq2)*L1*L2*cos(q2))"
            " - m3*g*l3*(cos(q3) - 1)", "eq. 15", energy="lagrangian",
            note="compared up to a constant")])

_COS_Q2 = ("cos(dq2)", "cos(q2)")
_CORRECTIONS = (
    # the paper's energies (eqs. 12, 13): the Euler-Lagrange terms are derived from these corrected forms
    Correction("Ek2", "The cosine of a rate is not an angle: the arm-2 cross term is cos(q2), as the "
               "geometry (angle between the arms) and M12 of eq. 16 show.", replace=(_COS_Q2,)),
    Correction("Ek3", "Eq. 13 prints cos(q2) in the q3'(q1'+q2') l3 L2 term where eq. 15 has cos(q3), and "
               "its q1' q3' term lacks l3 L1 cos(q2) (eq. 15 has cos q2 cos q3; an energy needs a "
               "length squared, here l3 L1).",
               replace=(("l3*L2*cos(q2)", "l3*L2*cos(q3)"),
                        ("- 2*dq1*dq3*cos(q3)", "- 2*dq1*dq3*l3*L1*cos(q2)*cos(q3)"))),
    Correction("L", "Eq. 15 repeats the cos(q2') of eq. 12, prints l3 q3'^2 1 for l3^2 q3'^2 (eq. 13) and "
               "sin(q3) for sin^2(q3) (eq. 13), and its q1' q3' term lacks l3 L1 as in eq. 13.",
               replace=(_COS_Q2, ("l3*dq3**2*1", "l3**2*dq3**2"),
                        ("l3**2*sin(q3) +", "l3**2*sin(q3)**2 +"),
                        ("- 2*dq1*dq3*cos(q2)*cos(q3)", "- 2*dq1*dq3*l3*L1*cos(q2)*cos(q3)"))),
    # eq. 16
    Correction("M11", "L2 for l2: arm 2's own cross term is 2 m2 L1 l2 cos(q2), as in eq. 12 and in M12 "
               "(m2 L1 l2 cos q2).", replace=(("2*m2*L1*L2*cos(q2)", "2*m2*L1*l2*cos(q2)"),)),
    Correction("C11", "sin(2 q2) for sin(2 q3): the term is d(m3 l3^2 sin^2 q3)/dt, as in C12.",
               replace=(("sin(2*q2)", "sin(2*q3)"),)),
    Correction("C12", "Sign: row 1 of C q' is d/dt of dT/dq1' (T does not depend on q1), whose q2' q3' "
               "coefficient is +2 m3 l3 L1 sin q2 cos q3.",
               replace=(("- 2*dq3*m3*l3*L1*sin(q2)*cos(q3)", "+ 2*dq3*m3*l3*L1*sin(q2)*cos(q3)"),)),
    Correction("C21", "Garbled m2 terms: row 2's m2 part is m2 L1 l2 sin(q2) q1'^2 (from -dT/dq2), so "
               "C21 carries +q1' m2 L1 l2 sin q2 and no q2' term (C22, C23 have no m2 part).",
               replace=(("-3*dq2*m2*L1*l2*sin(q2) + ", ""),
                        ("- 2*dq1*m2*L1*l2*sin(q2)", "+ dq1*m2*L1*l2*sin(q2)"))),
    Correction("C31", "Garbled (signs of the sin(2 q3) terms, sin(2 q2) for sin(2 q3), three L1 terms): "
               "row 3 of C q' is -dT/dq3 + d/dt(dT/dq3') - M33' q3' = -(1/2) m3 l3^2 sin(2 q3)(q1'+q2')^2 "
               "- m3 l3 L1 sin q2 cos q3 q1'^2; corrected C31 is the entry of the split used in rows 1-2 "
               "(dM/dt minus the dT/dq part).",
               expr="-1/2*dq1*m3*l3**2*sin(2*q3) - dq2*m3*l3**2*sin(2*q3) - dq1*m3*l3*L1*sin(q2)*cos(q3)"),
    Correction("C32", "Omitted: row 3 has a q2'^2 term, -(1/2) m3 l3^2 sin(2 q3) q2'^2, that only C32 "
               "can carry.", expr="-1/2*dq2*m3*l3**2*sin(2*q3)"),
)

PENDULUM_ROTATION = Assumption(
    name="the pendulum's rotational energy about the vertical",
    variant="paper_assumptions",
    neglected="1/2*(J3*sin(q3)**2 + m3*r3**2/2*cos(q3)**2)*(dq1 + dq2)**2",
    description="Eq. 13 keeps only 1/2 J3 q3'^2 of the rod's rotational energy; a rigid rod turning "
                "with arm 2 at (q1'+q2') also has 1/2 J3 sin^2(q3) (q1'+q2')^2 (transverse inertia) and "
                "1/2 (m3 r3^2/2) cos^2(q3) (q1'+q2')^2 (axial inertia).")

PRINTED_TERMS = PrintedTerms(
    source=f"{CITATION.short()}, section 3, eqs. 5-7, 11-13, 15, 16",
    terms=_TERMS,
    kinetic=("Ek1", "Ek2", "Ek3"),
    potential=("Ep",),
    dissipation="1/2*(b1*dq1**2 + b2*dq2**2 + b3*dq3**2)",    # eqs. 1-3: -b_i q_i' on the right
    input_power="tau1*dq1 + tau2*dq2",                        # eqs. 1-3: tau1, tau2 on the right
    inputs=("tau1", "tau2"),
    corrections=_CORRECTIONS,
    assumptions=(PENDULUM_ROTATION,),
    special_states={
        "upright": [1.2, -0.8, 0.0],
        "hanging": [0.0, 0.0, math.pi],
        "pendulum horizontal (M13 = M23 = 0: no coupling to the arms)": [0.0, 0.0, math.pi / 2],
        "pendulum horizontal, other side": [0.7, -1.1, -math.pi / 2],
        "arm 2 folded back over arm 1 (q2 = pi)": [0.0, math.pi, 0.4],
        "arms perpendicular": [0.3, math.pi / 2, -0.5],
    },
    # section 4 applies 0.15 and 0.13 N m; velocities of a few rad/s are typical of its swing
    ranges={"tau1": (-0.2, 0.2), "tau2": (-0.2, 0.2)},
)
# ================================ end of the printed terms ====================================
