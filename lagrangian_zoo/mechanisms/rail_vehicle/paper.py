"""The paper: citation, its printed quantities (eqs. 4-48) as the cross-check reads them, corrections, assumptions.

The paper prints no equations of motion: ``PRINTED_TERMS.equations`` raises a ZooError saying so.
Reference values are Pinocchio's (references.py), on this model or on the paper's tree (paper_tree.py).
"""
from __future__ import annotations

import re

from ...crosscheck import Assumption, Correction, PrintedTerms, Term
from ...errors import ZooError
from ...spec import Citation
from .references import car_body_translational_ke, quantity_reference, suspension_reference

CITATION = Citation(
    title="Rail Vehicle Modelling and Simulation using Lagrangian Method", kind="journal article",
    note="authors, venue and year are not given in the transcription the model was built from; no DOI is known; "
         "parameters: S. Iwnicki, Manchester benchmarks for rail vehicle simulation, Vehicle System Dynamics "
         "30(3-4):295-313, 1998")

# ================================================================================================
# The paper's printed quantities, for the cross-check (kind "quantity": rotation-matrix entries,
# sweeping matrix, angular velocities, potentials, suspension energies, generalised forces).
#
# Transcribed from sections 3-7 of the paper as printed, in sympy syntax: psi1, phi1, theta1 ...
# the paper's coordinates, d<name> their rates; x12 = x_bogie, z12 = z_c - z_b, tC, tB as the
# parameters; F_Y1..F_Y4, F_Z1..F_Z4 contact forces. Reference values come from Pinocchio on this
# model (T1, S1, [psi], [phi], [theta]) or on the paper's own relative tree (``paper_tree``: the
# bolster's roll relative to the car body for eqs. 17-22, the chain of eqs. 37-40 for eqs. 41-48).
# Corrections are the typos the paper's own equations reveal; tests/test_rail_vehicle_crosscheck.py
# checks every entry (until the generic "quantity" kind of the cross-check is on main).
# ================================================================================================
_T1_PRINTED = {  # eq. 8
    "T1_11": "cos(psi1)*cos(phi1)", "T1_12": "sin(psi1)*cos(phi1)", "T1_13": "-sin(phi1)",
    "T1_21": "-sin(psi1)*cos(theta1) + cos(psi1)*sin(phi1)*sin(theta1)",
    "T1_22": "cos(psi1)*cos(theta1)",
    "T1_23": "cos(phi1)*sin(theta1)",
    "T1_31": "sin(psi1)*sin(theta1) + cos(psi1)*sin(phi1)*cos(theta1)",
    "T1_32": "-cos(psi1)*sin(theta1)",
    "T1_33": "cos(phi1)*cos(theta1) + sin(psi1)*sin(phi1)*cos(theta1)",
}
_EULER_PRINTED = {  # eqs. 4, 5, 6: [psi1], [phi1], [theta1]
    "psi": ("cos(psi1)", "sin(psi1)", "0", "-sin(psi1)", "cos(psi1)", "0", "0", "0", "1"),
    "phi": ("cos(phi1)", "0", "-sin(phi1)", "0", "1", "0", "sin(phi1)", "0", "cos(phi1)"),
    "theta": ("1", "0", "0", "0", "cos(theta1)", "sin(theta1)", "0", "-sin(theta1)", "cos(theta1)"),
}
_S1_PRINTED = ("1", "0", "-sin(phi1)", "0", "cos(theta1)", "cos(phi1)*sin(theta1)",
               "0", "-sin(theta1)", "cos(phi1)*cos(theta1)")            # eq. 16, Omega1 = (theta1', phi1', psi1')
_OMEGA2_PRINTED = {  # eq. 20 multiplied out, its vector printed (theta1' + theta2', phi1', phi1')
    "omega2_1": "(dtheta1 + dtheta2) - sin(phi1)*dphi1",
    "omega2_2": "cos(theta1 + theta2)*dphi1 + cos(phi1)*sin(theta1 + theta2)*dphi1",
    "omega2_3": "-sin(theta1 + theta2)*dphi1 + cos(phi1)*cos(theta1 + theta2)*dphi1",
}
_PSI_FOR_PHI = "the third entry of eq. 20's vector is psi1', not phi1' (eq. 17: (theta1', phi1', psi1'))."

PRINTED_QUANTITIES = (
    [{"name": k, "printed": v, "equation": "eq. 8", "reference": "T1"} for k, v in _T1_PRINTED.items()]
    + [{"name": f"{m}_{i // 3 + 1}{i % 3 + 1}", "printed": e, "equation": f"eq. {4 + j}", "reference": m}
       for j, (m, entries) in enumerate(_EULER_PRINTED.items()) for i, e in enumerate(entries)]
    + [{"name": f"S1_{i // 3 + 1}{i % 3 + 1}", "printed": e, "equation": "eq. 16", "reference": "S1"}
       for i, e in enumerate(_S1_PRINTED)]
    + [{"name": k, "printed": v, "equation": "eqs. 17-20", "reference": "omega2"} for k, v in _OMEGA2_PRINTED.items()]
    + [{"name": "V1", "printed": "m_c*g*(z1 - zST1)", "equation": "eq. 29", "reference": "V1"},
       {"name": "V1_eq28", "printed": "m_c*(g*z1 + g*zST1)", "equation": "eq. 28", "reference": "V1"},
       {"name": "V2", "printed": "m_b*g*(z1 - sin(phi1)*x12 + cos(phi1)*sin(theta1)*y2"
                                 " + cos(phi1)*cos(theta1)*(z2 - z12) - zST2)", "equation": "eq. 34",
        "reference": "V2"},
       {"name": "Qy1", "printed": "F_Y1 + F_Y2 + F_Y3 + F_Y4", "equation": "eq. 47 (front bogie's four points)",
        "reference": "Q_y1"},
       {"name": "Qy2", "printed": "(F_Y1 + F_Y2 + F_Y3 + F_Y4) + (F_Z1 + F_Z2 + F_Z3 + F_Z4)*(theta1 + theta2)",
        "equation": "eq. 48", "reference": "Q_y2"}]
)

# eq. 35 (car body - bolster 2) and eq. 36 (bolster 2 - bogie 4), as printed
E12_PRINTED = ("1/2*kz_CB*(z1 - tC*theta1 + tC*theta2 - z2 - x12*phi1)**2"
               " + 1/2*k*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2"
               " + 1/2*(2*ky_CB)*(y1 - y2 + x12*psi1)**2")
D12_PRINTED = ("1/2*cz_CB*(z1 - tC*dtheta1 + tC*dtheta2 - z2 - x12*dphi1)**2"
               " + 1/2*cz_CB*(z1 + tC*dtheta1 - tC*dtheta2 - z2 - x12*dphi1)**2"
               " + 1/2*(2*cy_CB)*(y1 - y2 + x12*psi1)**2")
E24_PRINTED = ("1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2 + 1/2*ky_BBF*(y2 - y4)**2"
               " + 1/2*kpsi_BBF*psi4**2")
D24_PRINTED = ("1/2*cz_BBF*(dz2 + tB*dtheta2 - z4 - tB*dtheta4)**2"
               " + 1/2*cz_BBF*(z2 - tB*dtheta2 - z4 + tB*dtheta4)**2 + 1/2*cy_BBF*(dy2 - dy4)**2")

CORRECTIONS = {
    "T1_22": ("cos(psi1)*cos(theta1) + sin(psi1)*sin(phi1)*sin(theta1)",
              "eq. 8 drops sin(psi1) sin(phi1) sin(theta1): [theta][phi][psi] (eq. 7) multiplied out."),
    "T1_32": ("-cos(psi1)*sin(theta1) + sin(psi1)*sin(phi1)*cos(theta1)",
              "eq. 8 moves sin(psi1) sin(phi1) cos(theta1) from T1_32 to T1_33."),
    "T1_33": ("cos(phi1)*cos(theta1)", "as T1_32; eq. 34 itself uses cos(phi1) cos(theta1)."),
    "omega2_1": ("(dtheta1 + dtheta2) - sin(phi1)*dpsi1", _PSI_FOR_PHI),
    "omega2_2": ("cos(theta1 + theta2)*dphi1 + cos(phi1)*sin(theta1 + theta2)*dpsi1", _PSI_FOR_PHI),
    "omega2_3": ("-sin(theta1 + theta2)*dphi1 + cos(phi1)*cos(theta1 + theta2)*dpsi1", _PSI_FOR_PHI),
    "V1_eq28": ("m_c*(g*z1 - g*zST1)", "eq. 28 adds d^T h_ST1 where eq. 27 subtracts it (eq. 29 subtracts)."),
    # energies: stray factor, rates for displacements, the missing side, and (assumption) roll terms
    "E12": ("1/2*kz_CB*(z1 - tC*theta1 + tC*theta2 - z2 - x12*phi1)**2"
            " + 1/2*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2"
            " + 1/2*(2*ky_CB)*(y1 - y2 + x12*psi1 - hC*theta1 + hB*theta2)**2",
            "'k k_CB^z' for k_CB^z; assumption made explicit: the side bearings are hC = z_sb - z_c "
            "below the car body's and hB = z_sb - z_b above the bolster's centre of mass, so roll moves "
            "them sideways (the paper's lateral term holds for attachments at the centres of mass)"),
    "D12": ("1/2*cz_CB*(dz1 - tC*dtheta1 + tC*dtheta2 - dz2 - x12*dphi1)**2"
            " + 1/2*cz_CB*(dz1 + tC*dtheta1 - tC*dtheta2 - dz2 - x12*dphi1)**2"
            " + 1/2*(2*cy_CB)*(dy1 - dy2 + x12*dpsi1 - hC*dtheta1 + hB*dtheta2)**2",
            "Rayleigh's function is quadratic in rates: z1, z2, y1, y2, psi1 printed for their rates"),
    "E24": ("1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2"
            " + 1/2*(2*kz_BBF)*(z2 - tB*theta2 - z4 + tB*theta4)**2"
            " + 1/2*ky_BBF*(y2 - y4 - h2*theta2 + h4*theta4)**2 + 1/2*kpsi_BBF*psi4**2"
            " + 1/2*(2*kx_BBF)*(h4*phi4)**2",
            "the second side's vertical springs are missing (the damper term has both sides); roll terms "
            "of the lateral deflection as in E12 (h2 = z_sec - z_b, h4 = z_sec - z_bf); the longitudinal "
            "springs that give k_psi = 2 kx tB^2 also resist the bogie's pitch, their attachment being h4 "
            "above its centre of mass (assumption made explicit)"),
    "D24": ("1/2*cz_BBF*(dz2 + tB*dtheta2 - dz4 - tB*dtheta4)**2"
            " + 1/2*cz_BBF*(dz2 - tB*dtheta2 - dz4 + tB*dtheta4)**2"
            " + 1/2*cy_BBF*(dy2 - dy4 - h2*dtheta2 + h4*dtheta4)**2",
            "z4 and z2 printed for their rates; roll terms as in E24"),
}


def _paper_text(text):
    """The paper's geometric symbols in this model's parameter names (see ``paper_symbols``)."""
    return text.replace("x12", "x_bogie").replace("z12", "(z_c - z_b)")


SMALL_ANGLES = Assumption(
    name="small angles in the generalised forces", variant="small_angles",
    description="Eqs. 41-48 keep the virtual displacements of the contact points to first order in the "
                "angles: Q_y2 = sum F_Y + (theta1 + theta2) sum F_Z (cos ~ 1, sin ~ angle; the -psi1 sum F_X "
                "term of eq. 43 vanishes for Fig. 8's forces); the variant's reference is the first-order "
                "Taylor polynomial of J^T F in the angles.")


def _no_paper_equations(mech):
    """crosscheck.paper_equations: the paper prints no equations of motion (its Lagrangian method
    stops at the position vectors, energies and suspension and contact forces, eqs. 4-48), so there
    is none to integrate: a ZooError saying so."""
    raise ZooError(f"{mech.name}: the paper prints no equations of motion (only rotations, velocities, energies "
                   "and suspension and contact forces, eqs. 4-48); its printed terms are checked one by one "
                   "(crosscheck.run_check), the model's equations are Pinocchio's")


# ---- eq. 26 and eqs. 35-36 as terms of the cross-check (issue 19) --------------------------------
# The paper's suspension symbols in this model's parameter names (``paper_symbols``)
_SUSP_SYMBOLS = {"kz_CB": "kz_cb", "ky_CB": "ky_cb", "cz_CB": "cz_cb", "cy_CB": "cy_cb", "kz_BBF": "(kz_s/2)",
                 "ky_BBF": "(2*ky_s)", "kpsi_BBF": "(2*kx_s*tB**2)", "kx_BBF": "kx_s", "cz_BBF": "cz_s",
                 "cy_BBF": "(2*cy_s)", "hC": "(z_sb - z_c)", "hB": "(z_sb - z_b)", "h2": "(z_sec - z_b)",
                 "h4": "(z_sec - z_bf)"}


def suspension_text(text):
    """A printed suspension term in this model's parameter names (``_SUSP_SYMBOLS``, ``_paper_text``)."""
    for k, v in _SUSP_SYMBOLS.items():
        text = re.sub(rf"\b{k}\b", v, text)
    return _paper_text(text)


# (name, printed, equation, reference: (elements, component, "V" or "D" or "D/c"), correction, reason).
# Eq. 35's dampers are compared per unit damping coefficient ("D/c": the default vehicle has no
# side-bearing dampers, cz_cb = cy_cb = 0, so the Rayleigh function itself would be 0 on both sides).
_DOTS = "Rayleigh's function is quadratic in rates: the displacements printed here stand where their rates belong"
SUSPENSION_TERMS = (
    ("E12_z1", "1/2*kz_CB*(z1 - tC*theta1 + tC*theta2 - z2 - x12*phi1)**2", "eq. 35", (("cb2_R",), 2, "V"), None, ""),
    ("E12_z2", "1/2*k*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2", "eq. 35", (("cb2_L",), 2, "V"),
     "1/2*kz_CB*(z1 + tC*theta1 - tC*theta2 - z2 - x12*phi1)**2",
     "'k k_CB^z': a stray k (defined nowhere; the other side bearing's spring is k_CB^z)"),
    ("E12_y", "1/2*(2*ky_CB)*(y1 - y2 + x12*psi1)**2", "eq. 35", (("cb2_L", "cb2_R"), 1, "V"), None, ""),
    ("D12_z1", "1/2*(z1 - tC*dtheta1 + tC*dtheta2 - z2 - x12*dphi1)**2", "eq. 35 (per unit c_CB^z)",
     (("cb2_R",), 2, "D/c"), "1/2*(dz1 - tC*dtheta1 + tC*dtheta2 - dz2 - x12*dphi1)**2", _DOTS + " (z1, z2)"),
    ("D12_z2", "1/2*(z1 + tC*dtheta1 - tC*dtheta2 - z2 - x12*dphi1)**2", "eq. 35 (per unit c_CB^z)",
     (("cb2_L",), 2, "D/c"), "1/2*(dz1 + tC*dtheta1 - tC*dtheta2 - dz2 - x12*dphi1)**2", _DOTS + " (z1, z2)"),
    ("D12_y", "1/2*2*(y1 - y2 + x12*psi1)**2", "eq. 35 (per unit c_CB^y)", (("cb2_L", "cb2_R"), 1, "D/c"),
     "1/2*2*(dy1 - dy2 + x12*dpsi1)**2", _DOTS + " (y1, y2, psi1)"),
    ("E24_z", "1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2", "eq. 36", (("sec2_L", "sec2_R"), 2, "V"),
     "1/2*(2*kz_BBF)*(z2 + tB*theta2 - z4 - tB*theta4)**2 + 1/2*(2*kz_BBF)*(z2 - tB*theta2 - z4 + tB*theta4)**2",
     "the -t_B side's vertical springs are missing (the damper terms have both sides; with one side the "
     "energy has a spurious z-theta cross term)"),
    ("E24_y", "1/2*ky_BBF*(y2 - y4)**2", "eq. 36", (("sec2_L", "sec2_R"), 1, "V"), None, ""),
    ("E24_psi", "1/2*kpsi_BBF*psi4**2", "eq. 36", (("sec2_L", "sec2_R"), 0, "V"), None, ""),
    ("E24_roll", None, "eq. 36", (("sec2_L", "sec2_R"), 3, "V"), None, ""),
    ("D24_z1", "1/2*cz_BBF*(dz2 + tB*dtheta2 - z4 - tB*dtheta4)**2", "eq. 36", (("sec2_L",), 2, "D"),
     "1/2*cz_BBF*(dz2 + tB*dtheta2 - dz4 - tB*dtheta4)**2", _DOTS + " (z4)"),
    ("D24_z2", "1/2*cz_BBF*(z2 - tB*dtheta2 - z4 + tB*dtheta4)**2", "eq. 36", (("sec2_R",), 2, "D"),
     "1/2*cz_BBF*(dz2 - tB*dtheta2 - dz4 + tB*dtheta4)**2", _DOTS + " (z2, z4)"),
    ("D24_y", "1/2*cy_BBF*(dy2 - dy4)**2", "eq. 36", (("sec2_L", "sec2_R"), 1, "D"), None, ""),
)

COM_ATTACHMENTS = Assumption(
    name="suspension attached at the centres of mass", variant="com_attachments",
    description="Eqs. 35-36 write the lateral and longitudinal spring deflections as if the springs were "
                "attached at the bodies' centres of mass: the roll terms -hC theta1 + hB theta2 (eq. 35), "
                "-h2 theta2 + h4 theta4 (eq. 36) and the bogie pitch h4 phi4 of the longitudinal springs are "
                "left out (hC = z_sb - z_c, hB = z_sb - z_b, h2 = z_sec - z_b, h4 = z_sec - z_bf). The variant's "
                "reference moves each attachment point to its body's centre-of-mass height.")
NO_ANTI_ROLL_BAR = Assumption(
    name="no anti-roll bar", variant="no_anti_roll_bar",
    description="Eq. 36 has no anti-roll bar; the Manchester benchmark's (k_arb, a torsional spring on the "
                "bolster-bogie roll) is in the model. The variant's reference leaves it out.")


EQ26 = ("K1_trans", "1/2*m_c*(y1*dy1 + z1*dz1)", "eq. 26", "1/2*m_c*(dy1**2 + dz1**2)",
        "eq. 26 prints rho^T M rho' (a position times a velocity: not an energy); the kinetic energy of "
        "the translation is 1/2 rho'^T M rho' with rho' of eq. 25")


def _paper_terms() -> tuple:
    """The printed quantities, eq. 26 and the suspension terms, as terms of the cross-check."""
    quantities = [Term(d["name"], "quantity", (), _paper_text(d["printed"]), d["equation"], reference=d["name"])
                  for d in PRINTED_QUANTITIES]
    eq26 = [Term(EQ26[0], "quantity", (), EQ26[1], EQ26[2], reference=EQ26[0])]
    suspension = [Term(n, "quantity", (), None if pr is None else suspension_text(pr), eq, reference=n, group=n[:3])
                  for n, pr, eq, _, _, _ in SUSPENSION_TERMS]
    return tuple(quantities + eq26 + suspension)


def _paper_corrections() -> tuple:
    names = {d["name"] for d in PRINTED_QUANTITIES}
    return (tuple(Correction(name, reason, expr=_paper_text(expr)) for name, (expr, reason) in CORRECTIONS.items()
                  if name in names)
            + (Correction(EQ26[0], EQ26[4], expr=EQ26[3]),)
            + tuple(Correction(n, reason, expr=suspension_text(corr)) for n, _, _, _, corr, reason in SUSPENSION_TERMS
                    if corr))


REFERENCES = {d["name"]: quantity_reference(d) for d in PRINTED_QUANTITIES}
REFERENCES[EQ26[0]] = car_body_translational_ke
REFERENCES.update({n: suspension_reference(*r) for n, _, _, r, _, _ in SUSPENSION_TERMS})

PRINTED_TERMS = PrintedTerms(
    source=f"{CITATION.short()}, sections 3-7, eqs. 4-8, 16-20, 26-36, 47-48",
    terms=_paper_terms(),
    corrections=_paper_corrections(),
    assumptions=(SMALL_ANGLES, COM_ATTACHMENTS, NO_ANTI_ROLL_BAR),
    ranges={"zST1": (-0.3, 0.0), "zST2": (-0.3, 0.0),
            **{f"F_Y{j}": (-2e4, 2e4) for j in range(1, 5)}, **{f"F_Z{j}": (4e4, 7e4) for j in range(1, 5)},
            "k": (0.0, 2.0)},
    references=REFERENCES,
    equations=lambda mech: _no_paper_equations(mech),
)
