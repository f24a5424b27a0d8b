"""The printed terms of Goher and Tokhi as sympy text, their readings and corrections (one table
of transcriptions; the logic that uses them is in paper.py, term_check.py and terms_file.py).

Printed terms of the paper (Goher and Tokhi), for the cross-check, in the shape of the generic
"quantity" kind (see lagrangian_zoo.crosscheck): Term(name, "quantity", printed=..., equation=...),
a reference function fn(mech, values) -> float per term computed from Pinocchio, and ranges of
every free symbol. Transcribed as printed in sympy syntax, with these readings (not errata):
  the paper's L_21 (eq. 10) is L_2l; "cos_2" (eqs. 15-18) is cos(theta2); J_2L is J_2l;
  L_2u(t), L_M(t) are written out by eqs. 19-20; the yaw rate phi' "follows from the wheels":
  dphi = RW (ddeltaR - ddeltaL) / H; J_IB (eq. 6), which the paper never defines, is JIB, taken
  as the intermediate body's inertia about the vertical through the axle at upright.
Symbols: coordinates deltaL deltaR theta1 theta2 Q, rates d+name, accelerations dd+name, inputs
TL TR Tm Fa Fd, parameters by their names (PARAMETERS), JIB, and the constants C3 ... C22.
"""
from __future__ import annotations

from .model import NAMES, PARAMETERS

L2UT = "(2*L2l + L2u + Q)"      # eq. 19
LMT = "(2*L2l + 2*L2u + Q)"     # eq. 20
S_CART = "RW/2*(ddeltaL + ddeltaR)"
DPHI = "(RW*(ddeltaR - ddeltaL)/H)"


def _planar_ke(m, a1, b2, J, rate, q_dot=False):
    """The paper's planar kinetic energy of a point mass m at a1 along link 1 and b2 along link 2."""
    x = f"{S_CART} + {a1}*dtheta1*cos(theta1)" + (f" + {b2}*dtheta2*cos(theta2)" if b2 else "")
    z = f"{a1}*dtheta1*sin(theta1)" + (f" + {b2}*dtheta2*sin(theta2)" if b2 else "")
    qd = "dQ**2 + " if q_dot else ""
    return f"1/2*{m}*({qd}({x})**2 + ({z})**2) + 1/2*{J}*{rate}**2"


ENERGY_PRINTED = {
    "T_c": ("eq. 5", "(MW*RW**2 + JW)*(ddeltaL**2 + ddeltaR**2)"),
    "T_vphi": ("eq. 6", "1/2*(2*JW + JIB)*dphi**2"),
    "T_1": ("eq. 7", _planar_ke("M1", "L1", None, "J1", "dtheta1")),
    "T_m": ("eq. 8", _planar_ke("Mm", "2*L1", None, "Jm", "dtheta1")),
    # eq. 9's transcription opens a bracket before M_2l's velocity terms and never closes it; read
    # with 1/2 J_2L theta2'^2 outside it, as eqs. 10-12 print their J terms (the other reading, J
    # inside, is T_2L_INSIDE below and in the model card)
    "T_2l": ("eq. 9", _planar_ke("M2l", "2*L1", "L2l", "J2l", "dtheta2")),
    "T_a": ("eq. 10", _planar_ke("Ma", "2*L1", "2*L2l", "Ja", "dtheta2")),
    "T_2u": ("eq. 11", _planar_ke("M2u", "2*L1", L2UT, "J2u", "dtheta2", q_dot=True)),
    "T_M": ("eq. 12", _planar_ke("M", "2*L1", LMT, "JM", "dtheta2", q_dot=True)),
    "V_1": ("eq. 13", "M1*g*L1*cos(theta1)"),
    "V_m": ("eq. 14", "Mm*g*(2*L1)*cos(theta1)"),
    "V_2l": ("eq. 15", "M2l*g*(2*L1*cos(theta1) + L2l*cos(theta2))"),
    "V_a": ("eq. 16", "Ma*g*(2*L1*cos(theta1) + 2*L2l*cos(theta2))"),
    "V_2u": ("eq. 17", f"M2u*g*(2*L1*cos(theta1) + 2*{L2UT}*cos(theta2))"),
    "V_M": ("eq. 18", f"M*g*(2*L1*cos(theta1) + 2*{LMT}*cos(theta2))"),
}
# The other reading of eq. 9's unclosed bracket: 1/2 J_2L theta2'^2 inside M_2l's bracket (then
# multiplied by M_2l: not an energy). It makes T_2l a typo and C20 demand M_2l J_2l / 2 (see
# ``reading_counts``).
T_2L_INSIDE = (f"1/2*M2l*(({S_CART} + 2*L1*dtheta1*cos(theta1) + L2l*dtheta2*cos(theta2))**2"
               f" + (2*L1*dtheta1*sin(theta1) + L2l*dtheta2*sin(theta2))**2 + 1/2*J2l*dtheta2**2)")
KINETIC_PARTS = ("T_c", "T_vphi", "T_1", "T_m", "T_2l", "T_a", "T_2u", "T_M")   # eq. 3
POTENTIAL_PARTS = ("V_1", "V_m", "V_2l", "V_a", "V_2u", "V_M")                  # eq. 4

# eqs. 21-22 (and 39 = 21 - 22) with the constants as symbols; the printed "1/2 C16 phi'_2" is read
# as 1/2 C16 phi'^2 (the only reading with the units of an energy)
T_PRINTED = ("C21*(ddeltaL**2 + ddeltaR**2) + C22*ddeltaL*ddeltaR + 1/2*C8*dQ**2 + 1/2*C16*dphi**2"
             " + C18*dtheta1**2 + 1/2*(C20 + C12*Q + C8*Q**2)*dtheta2**2"
             " + C9*RW/2*L1*dtheta1*(ddeltaL + ddeltaR)*cos(theta1)"
             " + RW/2*(C10 + C8*Q)*dtheta2*(ddeltaL + ddeltaR)*cos(theta2)"
             " + 2*L1*(C10 + C8*Q)*dtheta1*dtheta2*cos(theta1 - theta2)")
V_PRINTED = "C3*g*cos(theta1) + (C15 + C8*Q)*g*cos(theta2)"
CONSTANTS = ("C3", "C8", "C9", "C10", "C12", "C13", "C14", "C15", "C16", "C18", "C20", "C21", "C22")
UNUSED_CONSTANTS = ("C11", "C17", "C19")   # in the paper's range C8 ... C22 but used by no equation

ENERGY_CORRECTIONS = {
    "T_c": ("1/2*(MW*RW**2 + JW)*(ddeltaL**2 + ddeltaR**2)",
            "Missing 1/2: each wheel's energy is 1/2 M_W (R_W delta')^2 + 1/2 J_W delta'^2."),
    "T_2u": (f"1/2*M2u*(({S_CART} + 2*L1*dtheta1*cos(theta1) + {L2UT}*dtheta2*cos(theta2) + dQ*sin(theta2))**2"
             f" + (2*L1*dtheta1*sin(theta1) + {L2UT}*dtheta2*sin(theta2) - dQ*cos(theta2))**2)"
             " + 1/2*J2u*dtheta2**2",
             "Q' is along link 2, not orthogonal to the other velocities: the upper part's velocity is "
             "(x', z') + Q' (sin theta2, cos theta2); eq. 11 adds Q'^2 and drops the cross terms "
             "2 Q' (s sin theta2 + 2 L1 theta1' sin(theta2 - theta1))."),
    "T_M": (f"1/2*M*(({S_CART} + 2*L1*dtheta1*cos(theta1) + {LMT}*dtheta2*cos(theta2) + dQ*sin(theta2))**2"
            f" + (2*L1*dtheta1*sin(theta1) + {LMT}*dtheta2*sin(theta2) - dQ*cos(theta2))**2)"
            " + 1/2*JM*dtheta2**2",
            "As eq. 11: the payload's Q' is along link 2 (cross terms dropped in eq. 12)."),
    "V_2u": (f"M2u*g*(2*L1*cos(theta1) + {L2UT}*cos(theta2))",
             "Factor 2 on L_2u(t): eq. 19 already gives the COM's distance from O2 (and eq. 45 uses "
             "M_2u L_2u(t) without it)."),
    "V_M": (f"M*g*(2*L1*cos(theta1) + {LMT}*cos(theta2))",
            "Factor 2 on L_M(t), as in eq. 17 (eq. 20 is the payload's distance from O2)."),
}


# the names of the transcriptions' symbols besides the parameters and the state
INPUTS_AND_CONSTANTS = ("TL", "TR", "Tm", "Fa", "Fd", "JIB", "dphi") + CONSTANTS + UNUSED_CONSTANTS


def sympy_namespace() -> dict:
    """Real sympy symbols of every name the transcriptions use (``symbolic.state_namespace``)."""
    from ...symbolic import state_namespace   # here: sympy is imported only when a term is parsed
    return state_namespace(PARAMETERS, NAMES, INPUTS_AND_CONSTANTS)


def jib_definition() -> str:
    """J_IB (eq. 6), undefined in the paper: the intermediate body's inertia about the vertical
    through the axle with both links upright (the parts' axial inertias; the payload's JM)."""
    return "(r_link**2/2*(M1 + Mm + M2l + Ma + M2u) + JM)"


def _yaw_inertia_text() -> str:
    """The exact yaw inertia of the wheels' rotation and of the tilted body about the vertical
    through the axle: sum of m x^2 + (J sin^2 + I_axial cos^2) of the parts' pitch."""
    parts = [("M1", "J1", "M1*r_link**2/2", "L1*sin(theta1)", "theta1"),
             ("Mm", "Jm", "Mm*r_link**2/2", "2*L1*sin(theta1)", "theta1"),
             ("M2l", "J2l", "M2l*r_link**2/2", "2*L1*sin(theta1) + L2l*sin(theta2)", "theta2"),
             ("Ma", "Ja", "Ma*r_link**2/2", "2*L1*sin(theta1) + La*sin(theta2)", "theta2"),
             ("M2u", "J2u", "M2u*r_link**2/2", f"2*L1*sin(theta1) + {L2UT}*sin(theta2)", "theta2"),
             ("M", "JM", "JM", f"2*L1*sin(theta1) + {LMT}*sin(theta2)", "theta2")]
    body = " + ".join(f"{m}*({x})**2 + {J}*sin({th})**2 + {ia}*cos({th})**2" for m, J, ia, x, th in parts)
    return f"(2*MW*(3*RW**2 + wW**2)/12 + {body})"


YAW_CORRECTION = (f"1/2*{_yaw_inertia_text()}*dphi**2",
                  "Modelling assumption: eq. 6 lumps all yaw energy into a constant (2 J_W + J_IB); the tilted "
                  "body's yaw inertia depends on theta1, theta2 and Q (sum of m x^2 + J sin^2 + I_axial cos^2 of "
                  "its parts) and a wheel turns about its diameter with M_W (3 R_W^2 + w_W^2)/12, not J_W. "
                  "Equal at upright only with the wheels' diametral inertia.")

# Eqs. 40-44 (left-hand sides). Eqs. 40 and 44 are readable and transcribed as printed; eqs. 42-43
# are garbled beyond a faithful transcription ("(sin theta1 + sin theta2 + cos theta1 + cos theta2)",
# "(cos - sin theta1)", products of accelerations): unreadable, reconstructed below from eq. 39.
EOM_PRINTED = {
    "EOM1": ("eq. 40", "2*C21*dddeltaL + C22*dddeltaR - C9*RW/2*L1*dtheta1**2*sin(theta1)"
                       " + C9*RW/2*ddtheta1*cos(theta1) - RW/2*C10*dtheta2**2*sin(theta2)"
                       " + RW/2*C10*ddtheta2*cos(theta2) + RW/2*C8*dQ*dtheta2 + Q*ddtheta2 + dQ*cos(theta2)"
                       " - Q*dtheta2**2*sin(theta2) + ddtheta2*cos(theta2) - dtheta2**2*sin(theta2)"),
    "EOM2": ("eq. 41", "2*C21*dddeltaR + C22*dddeltaL - C9*RW/2*L1*dtheta1**2*sin(theta1)"
                       " + C9*RW/2*ddtheta1*cos(theta1) - RW/2*C10*dtheta2**2*sin(theta2)"
                       " + RW/2*C10*ddtheta2*cos(theta2) + RW/2*C8*dQ*dtheta2 + Q*ddtheta2 + dQ*cos(theta2)"
                       " - Q*dtheta2**2*sin(theta2) + ddtheta2*cos(theta2) - dtheta2**2*sin(theta2)"),
    "EOM3": ("eq. 42", None),
    "EOM4": ("eq. 43", None),
    "EOM5": ("eq. 44", "C8*ddQ - 1/2*(C12 + 2*C8*Q)*dtheta2**2 - RW/2*C8*dtheta2*(ddeltaL + ddeltaR)*cos(theta2)"
                       " - 2*L1*C8*dtheta1*dtheta2*cos(theta1 - theta2) + C8*g*cos(theta2)"),
}
EOM_UNREADABLE = {
    "EOM3": "2 C18 theta1'' + C22 delta_L'' + C9 (R_W/2) L1 (delta_L'' + delta_R'') cos theta1 - ... - C3 g sin theta1 "
            "= 0; the middle terms multiply accelerations and rates by (sin theta1 + sin theta2 + cos theta1 + "
            "cos theta2)",
    "EOM4": "((C20 + C12 Q + C8 Q^2) + 2 L1 (C8 + C10)(sin theta1 + sin theta2 + cos theta1 + cos theta2)) "
            "theta2'' + ... = T_m - T_fm - L_d F_d",
}
# The paper's generalised forces, eqs. 25-29 (T_L, T_R, 0, T_M, F_a; friction eqs. 30-33 apart)
Q_PRINTED = {"Q1": "TL", "Q2": "TR", "Q3": "0", "Q4": "Tm", "Q5": "Fa"}

# The centre of mass of the intermediate body (links, motor, actuator, upper part, payload) about
# the axle, eqs. 45-48; Meq = M1 + Mm + M2l + Ma + M2u + M
MEQ = "(M1 + Mm + M2l + Ma + M2u + M)"
COM_PRINTED = {
    "LgMeq_sin": ("eq. 45", f"(M1*L1 + Mm*(2*L1) + 2*L1*(M2l + Ma + M2u + M))*sin(theta1)"
                            f" + (L2l*M2l + 2*L2l*Ma + M2u*{L2UT} + M*{LMT})*sin(theta2)"),
    "LgMeq_cos": ("eq. 46", f"(M1*L1 + Mm*(2*L1) + 2*L1*(M2l + Ma + M2u + M))*cos(theta1)"
                            f" + (L2l*M2l + 2*L2l*Ma + M2u*{L2UT} + M*{LMT})*cos(theta2)"),
    "Lg": ("eq. 47", f"(C13*sin(theta1) + (C14 + C8*Q)*sin(theta2))/({MEQ}*sin({{alpha}}))"),
    "alpha": ("eq. 48", "atan((C13*sin(theta1) + (C14 + C8*Q)*sin(theta2))"
                        "/(C13*cos(theta1) + (C14 + C8*Q)*cos(theta2)))"),
}
COM_PRINTED["Lg"] = (COM_PRINTED["Lg"][0], COM_PRINTED["Lg"][1].replace("{alpha}", COM_PRINTED["alpha"][1]))

# Corrections of the totals: eq. 21 with the constants of the corrected energies lacks the Q' cross
# terms of eqs. 11-12 (corrected) and has the constant yaw inertia of eq. 6
T_CROSS = "C8*dQ*(RW/2*(ddeltaL + ddeltaR)*sin(theta2) + 2*L1*dtheta1*sin(theta2 - theta1))"
T_CORRECTED = (T_PRINTED.replace(" + 1/2*C16*dphi**2", "") + " + " + T_CROSS + " + " + YAW_CORRECTION[0])
L_PRINTED = T_PRINTED + " - (" + V_PRINTED + ")"
L_CORRECTED = T_CORRECTED + " - (" + V_PRINTED + ")"


# Eqs. 11-12 give the upper part and the payload the velocity Q' as if it were orthogonal to the
# rest (Q'^2 added, cross terms dropped), and eqs. 21 and 44 carry that through: one consistent
# omission of the paper's model, so every term that shows only it is labelled the same way.
Q_CROSS_OMITTED = ("T_2u", "T_M", "EOM5")
Q_CROSS_NOTE = ("Modelling assumption (an omission of the paper's model, consistent over eqs. 11, 12, 21 and 44, "
                "not a slip): Q' is treated as orthogonal to the other velocities of the upper part and the payload.")
PAPER_MOTORS = ("every motor stator reacts on the level chassis (eq. 25: Q3 = 0: the root joint must supply the "
                "moment TL + TR + Tm about the axle)")
Q3_NOTE = ("Modelling assumption: eq. 25's Q3 = 0 puts no motor reaction on link 1, i.e. every motor stator reacts "
           "on the level chassis, which only the planar root holds: the root must then supply the moment "
           "TL + TR + Tm about the axle from outside (a sky-hook; lagrangian_zoo.supports; variant `paper`). "
           "In the default model the wheel motors and the motor driving link 2 sit on link 1 (Table I, "
           "section II): each wheel torque reacts on theta1 (power T (delta' - theta1')) and T_m acts on "
           "theta2 - theta1, so Q3 = -(TL + TR + Tm).")
NONHOLONOMIC_NOTE = ("Eqs. 40-41 apply Euler-Lagrange to the wheel angles, which are not coordinates of a "
                     "yawing vehicle (its position is not a function of delta_L, delta_R: the rolling "
                     "constraint is nonholonomic): even corrected, eq. 39's Euler-Lagrange equations of the "
                     "wheels miss terms proportional to the yaw rate (about 1 % of the row's scale at the "
                     "random states), which Lagrange-d'Alembert supplies.")
