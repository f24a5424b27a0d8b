"""twip paper: E. Lew's slides (citation, printed terms, their readings and corrections, the
modelling assumptions, the slides' own equations of motion for crosscheck.paper_equations).
The reference quantities are formed in references.py."""
from __future__ import annotations

import math

import numpy as np

from ...crosscheck import Assumption, Correction, PrintedTerms, Term
from ...spec import Citation
from .model import PARAMETERS
from .references import reference

CITATION = Citation(
    title="Modeling the Two-Wheeled Self-Balancing Robot", authors=("Lew, E.",), kind="lecture slides", year=2019,
    note="slides dated 1/25/19; no venue, DOI or URL is known")


# ==============================================================================================
# Printed terms of the slides, for the cross-check (lagrangian_zoo.crosscheck, kind "quantity")
#
# Transcribed from E. Lew's slides as printed (ASCII names as in the issue), in sympy syntax over the
# paper coordinates (x, y, theta, theta_r, theta_l, alpha), their rates d<name> and accelerations
# dd<name>, the inputs tau_r, tau_l and these extra symbols (declared in ``ranges``):
#   v, dv       forward speed of the axle midpoint and its rate (the slides' v, v'; their "x" is the
#               distance rolled, whose rate is v: it is not the world x of the paper coordinates)
#   d_l, d_r    the slides' "external forces on the wheels": taken as forces along the heading on the
#               wheel axles [N] (a force at the contact point does no work on a rolling wheel)
#   y1 .. y6    the slides' first-order state (alpha, alpha', theta, omega, x, v)
# The slides' omega is theta' (dtheta here) and omega' is ddtheta. Symbols: I_M -> IM (pitch inertia),
# I_p -> Ip (yaw inertia), M_w -> Mw, I_w -> Iw (the slides' labels "about y" / "about z" of I_p and
# I_M are swapped relative to where the equations use them; the equations are followed).
# Every reference comes from Pinocchio on the model (``references.reference``), through the null-space
# dynamics of the rolling constraints: M_r nu' + b_r = S^T (B u + J^T F) with nu = (v, omega, alpha').
# ==============================================================================================

_SL = "slides 'Approach'"
_EN = "slides 'Energy Expressions'"
_LM = "slides 'Lagrangian Method'"
_DE = "slides 'DE System Conversion for TWIP'"

_DEN = "((l**2*m + IM)*(M + 2*Mw + m + 2*Iw/r**2) - cos(y1)**2*l**2*m**2)"
_TERMS = (
    # the constraint equations A(q) q' = 0, each row's left-hand side (printed = 0)
    Term("C_lateral", "quantity", printed="dy*cos(theta) - dx*sin(theta)", equation=_SL, reference="C_lateral",
         note="no lateral velocity of the axle midpoint (body-frame y velocity)"),
    Term("C_right", "quantity", printed="dx*cos(theta) + dy*sin(theta) + d/2*dtheta - r*dtheta_r", equation=_SL,
         reference="C_right", note="forward slip velocity of the right wheel's contact point"),
    Term("C_left", "quantity", printed="dx*cos(theta) + dy*sin(theta) - d/2*dtheta - r*dtheta_l", equation=_SL,
         reference="C_left", note="forward slip velocity of the left wheel's contact point"),
    # the null-space basis S (q' = S (theta_r', theta_l')), entry by entry
    Term("S11", "quantity", printed="r/2*cos(theta)", equation=_SL, reference="S11"),
    Term("S12", "quantity", printed="r/2*cos(theta)", equation=_SL, reference="S12"),
    Term("S21", "quantity", printed="r/2*sin(theta)", equation=_SL, reference="S21"),
    Term("S22", "quantity", printed="r/2*sin(theta)", equation=_SL, reference="S22"),
    Term("S31", "quantity", printed="r/d", equation=_SL, reference="S31"),
    Term("S32", "quantity", printed="-r/d", equation=_SL, reference="S32"),
    Term("S41", "quantity", printed=None, equation=_SL, reference="S41",
         unreadable="row 4 reads '\\frac{1}{0} & 0': a fraction 1/0 where the entry should be"),
    Term("S42", "quantity", printed="0", equation=_SL, reference="S42"),
    Term("S51", "quantity", printed=None, equation=_SL, reference="S51",
         unreadable="row 5 reads '1' alone: one entry is missing"),
    Term("S52", "quantity", printed="1", equation=_SL, reference="S52"),
    # energies
    Term("K_w", "quantity", printed="Mw*v**2 + Iw*(v/r)**2 + 2*(Mw + Iw/r**2)*d**2*dtheta**2", equation=_EN,
         reference="K_w", note="both wheels"),
    Term("K_p", "quantity", printed="1/2*M*v**2 + 1/2*IM*dalpha**2 + 1/2*Ip*dtheta**2", equation=_EN,
         reference="K_p", note="platform; the slides book the pitching body's rotation 1/2 IM alpha'^2 here"),
    Term("K_l", "quantity", printed="1/2*m*(v + l*cos(alpha)*dalpha)**2 + 1/2*m*(-sin(alpha)*dalpha)**2",
         equation=_EN, reference="K_l", note="pendulum (body) translation"),
    Term("U", "quantity", printed="m*g*l*(1 - cos(alpha))", equation=_EN, reference="U",
         note="compared with V(alpha) - V(0)"),
    # generalised forces (right-hand sides of the Lagrange equations)
    Term("Q_v", "quantity", printed="tau_l/r + tau_r/r + d_l + d_r", equation=_LM, reference="Q_v"),
    Term("Q_omega", "quantity", printed="2*d*(tau_l/r - tau_r/r + d_l - d_r)", equation=_LM, reference="Q_omega"),
    Term("Q_alpha", "quantity", printed="0", equation=_LM, reference="Q_alpha"),
    # the reduced equations of motion, as residuals left-hand side - right-hand side
    Term("EOM_v", "quantity", printed="(M + 2*Mw + m + 2*Iw/r**2)*dv + m*l*ddalpha*cos(alpha)"
         " - m*l*dalpha**2*sin(alpha) - (tau_l/r + tau_r/r + d_l + d_r)", equation=_LM, reference="EOM_v"),
    Term("EOM_omega", "quantity", printed="(Ip + 2*(Mw + Iw/r**2)*d**2)*ddtheta - 2*d*(tau_l/r - tau_r/r + d_l - d_r)",
         equation=_LM, reference="EOM_omega"),
    Term("EOM_alpha", "quantity", printed="m*l*dv*cos(alpha) + (m*l**2 + IM)*ddalpha - m*g*l*sin(alpha)",
         equation=_LM, reference="EOM_alpha"),
    # first-order form
    Term("y1dot", "quantity", printed="y2", equation=_DE, reference="y1dot"),
    Term("y2dot", "quantity", printed="(cos(y1)*IM*(-m*l*y2**2*sin(y1) - tau_l/r - tau_l/r - d_l - d_r)"
         " + m*g*l*sin(y1)*(M + 2*Mw + m + 2*Iw/r))/" + _DEN, equation=_DE, reference="y2dot",
         note="printed I_m: taken as IM"),
    Term("y3dot", "quantity", printed="y4", equation=_DE, reference="y3dot"),
    Term("y4dot", "quantity", printed="2*d*(tau_l/r - tau_r/r + d_l - d_r)/(Ip + 2*(Mw + Iw/r**2)*d**2)",
         equation=_DE, reference="y4dot"),
    Term("y6", "quantity", printed="dv", equation=_DE, reference="y6",
         note="the slides' state vector y = (alpha, alpha', theta, omega, x, v'): its sixth entry"),
    Term("y5dot", "quantity", printed="y6", equation=_DE, reference="y5dot",
         note="the slides define y6 = v' but use it as v (y5' = y6 = x' = v): read as v"),
    Term("y6dot", "quantity", printed="((l**2*m + IM)*(-m*l*y2**2*sin(y1) - tau_l/r - tau_l/r - d_l - d_r)"
         " + m**2*g*l**2*sin(y1)*cos(y1))/" + _DEN, equation=_DE, reference="y6dot"),
)

_FULL_TRACK = ("The slides' own constraint rows put the wheels at +-d/2 from the axle midpoint "
               "(C_right, C_left agree with d the full track)")
_CORRECTIONS = (
    Correction("S41", "Rolling of the right wheel: theta_r' is the first reduced velocity itself.", expr="1"),
    Correction("S51", "theta_l' does not depend on theta_r'.", expr="0"),
    Correction("K_w", _FULL_TRACK + "; each wheel moves at v +- d/2 omega and spins at (v +- d/2 omega)/r, so the "
               "yaw terms sum to (Mw + Iw/r^2) d^2/4 omega^2 (2 (...) d^2 is 8 times that; with d the half "
               "track it would still be 2 times too big).",
               replace=(("2*(Mw + Iw/r**2)*d**2*dtheta**2", "(Mw + Iw/r**2)*d**2/4*dtheta**2"),)),
    Correction("K_l", "The vertical velocity of the pendulum mass is -l sin(alpha) alpha' (a length is missing: "
               "as printed the term is not an energy).", replace=(("(-sin(alpha)*dalpha)", "(-l*sin(alpha)*dalpha)"),)),
    Correction("U", "Sign: alpha = 0 is upright (K_l's l cos(alpha) alpha' puts the mass at height l cos(alpha)), so "
               "U = m g l cos(alpha) + const; EOM_alpha's -m g l sin(alpha) needs it.",
               expr="m*g*l*(cos(alpha) - 1)"),
    Correction("Q_omega", _FULL_TRACK + "; the power of the wheel torques is tau_r (v + d/2 omega)/r + tau_l "
               "(v - d/2 omega)/r, so Q_omega = d/2 (tau_r - tau_l)/r (sign: the slides' S3* = r/d "
               "(theta_r' - theta_l') turns left for a faster right wheel; factor 1/4).",
               expr="d/2*(tau_r/r - tau_l/r + d_r - d_l)"),
    Correction("EOM_omega", "As Q_omega and K_w: d/dt dK/domega = (Ip + (Mw + Iw/r^2) d^2/2) omega'.",
               expr="(Ip + (Mw + Iw/r**2)*d**2/2)*ddtheta - d/2*(tau_r/r - tau_l/r + d_r - d_l)"),
    Correction("y2dot", "Solving EOM_v, EOM_alpha for alpha'': the coupling is m l (printed I_m), the torques "
               "tau_r/r + tau_l/r (printed tau_l twice) and the wheel term 2 Iw/r^2 (printed 2 Iw/r).",
               replace=(("cos(y1)*IM*", "cos(y1)*m*l*"), ("- tau_l/r - tau_l/r", "- tau_r/r - tau_l/r"),
                        ("2*Iw/r))/", "2*Iw/r**2))/"))),
    Correction("y4dot", "As EOM_omega.", expr="d/2*(tau_r/r - tau_l/r + d_r - d_l)/(Ip + (Mw + Iw/r**2)*d**2/2)"),
    Correction("y6", "The sixth state is the speed v, not its rate: the slides' own first-order equations use it "
               "so (y5' = y6 = x' = v, and y6' is v').", expr="v"),
    Correction("y6dot", "Solving EOM_v, EOM_alpha for v': the numerator's sign is reversed and tau_l is printed "
               "twice.", expr="((l**2*m + IM)*(m*l*y2**2*sin(y1) + tau_r/r + tau_l/r + d_l + d_r)"
                              " - m**2*g*l**2*sin(y1)*cos(y1))/" + _DEN),
)

YAW_INERTIA = Assumption(
    name="the yaw inertia of the body and the diametral inertia of the wheels",
    variant="slides_yaw",
    neglected="Mw*(3*r**2 + w**2)/12*dtheta**2 + 1/2*(Jyaw*cos(alpha)**2 + Jroll*sin(alpha)**2)*dtheta**2",
    description="The slides' energies give the robot's yaw inertia as Ip plus the wheels' translation and "
                "spin (K_w, K_p); the body's own rotational inertia about the vertical (Jyaw cos^2 alpha + "
                "Jroll sin^2 alpha) and each wheel's inertia about its diameter Mw (3 r^2 + w^2)/12 are "
                "absent. Variant slides_yaw: those inertias are zero.")
MOTORS_ON_PLATFORM = Assumption(
    name=("the motors react on the non-pitching platform (Q_alpha = 0: the root joint must supply the moment "
          "tau_r + tau_l about the axle)"),
    variant="slides",
    description="The slides' generalised forces put no input on the pitch (Q_alpha = 0): each motor torque acts "
                "between its wheel and the platform, which the planar root keeps level. The reaction "
                "-(tau_r + tau_l) on the platform then has to be supplied from outside: the root joint applies "
                "the moment tau_r + tau_l about the axle (0.2 N m at tau_r = tau_l = 0.1 N m; "
                "lagrangian_zoo.supports), which no wheel bearing or floor contact can (a sky-hook). The "
                "default model puts the motors' stators in the pitching body (NXTway-GS): Q_alpha = "
                "-(tau_r + tau_l). Variant slides.")
ROTOR_INERTIA = Assumption(
    name="the motor rotors' inertia",
    variant="no_rotor",
    neglected="Jm/2*(dtheta_r**2 + dtheta_l**2)",
    description="The slides' energies have no motor rotor. The default model has NXTway-GS's rotor on each wheel "
                "motor (Jm = 1e-5 kg m^2, gear ratio n = 1): it turns relative to its stator in the body at "
                "theta_w' - alpha', so its absolute rate is theta_w' and its energy 1/2 Jm theta_w'^2, an armature "
                "Jm on each wheel joint (whose parent, the platform, does not pitch). Variant no_rotor: Jm = 0 "
                "(the variants slides_yaw and slides_planar, which reproduce the slides' energies, have none "
                "either). NXTway-GS's own energy 1/2 n^2 Jm (theta_w' - alpha')^2 uses the rotor's rate relative "
                "to the body, which for n = 1 misses the stator's rotation (model card).")
PLANAR_SPLIT = Assumption(
    name="the planar split: Lagrange's equations in the quasi-velocities v, omega",
    variant="slides_planar",
    description="The slides write K(alpha, v, omega, alpha') without any product of the yaw with the pitch "
                "(K_l has no m l^2 sin^2(alpha) omega^2/2: the pendulum mass is l sin(alpha) ahead of the "
                "yaw axis) and apply Lagrange's equations as if x and theta were coordinates with rates v, "
                "omega. That is valid only when the momentum conjugate to the constrained lateral velocity, "
                "m l sin(alpha) omega, vanishes (omega = 0 or alpha = 0). It drops the Hamel terms "
                "-m l sin(alpha) omega^2 (EOM_v) and +m l sin(alpha) v omega (EOM_omega), and with them the "
                "centrifugal pitch term -m l^2 sin(alpha) cos(alpha) omega^2 (EOM_alpha) and the "
                "alpha-dependence of the yaw inertia. Variant slides_planar: the slides_yaw model, with every "
                "reference formed on that split (sagittal quantities at omega = 0, yaw quantities at alpha = 0).")


def paper_equations(mech):
    """The slides' own equations of motion (crosscheck.paper_equations): their first-order system
    y2dot, y4dot, y6dot, corrected, with no external forces (d_l = d_r = 0), as p'' = f(p, p', u) in
    the paper coordinates (x, y, theta, theta_r, theta_l, alpha): v = x' cos(theta) + y' sin(theta),
    omega = theta', and the accelerations of x, y and the wheels follow from rolling. It is the
    slides' planar split (the sagittal equations hold at omega = 0, the yaw one at alpha = 0) with
    the motors of `slides` (Q_alpha = 0)."""
    import sympy as sp

    from ...symbolic import parse
    names = [p.name for p in PARAMETERS] + ["y1", "y2", "y3", "y4", "y5", "y6", "tau_r", "tau_l", "d_l", "d_r"]
    ns = {n: sp.Symbol(n, real=True) for n in names}
    fixes = {c.term: c for c in _CORRECTIONS}
    exprs = []
    for name in ("y2dot", "y4dot", "y6dot"):
        term = next(t for t in _TERMS if t.name == name)
        text = fixes[name].apply(term.printed) if name in fixes else term.printed
        exprs.append(parse(text, ns, name).subs({ns["d_l"]: 0, ns["d_r"]: 0}))
    args = [ns["y1"], ns["y2"], ns["y4"], ns["y6"], ns["tau_r"], ns["tau_l"]] + [ns[p.name] for p in PARAMETERS]
    f = sp.lambdify(args, exprs, "numpy")
    values = [mech.params[p.name] for p in PARAMETERS]
    r, d = mech.params["r"], mech.params["d"]

    def acceleration(p, pd, u):
        th, al = p[2], p[5]
        c, s_ = math.cos(th), math.sin(th)
        v, w, ad = pd[0] * c + pd[1] * s_, pd[2], pd[5]
        add, wd, vd = (float(x) for x in f(al, ad, w, v, u[0], u[1], *values))
        return np.array([vd * c - v * w * s_, vd * s_ + v * w * c, wd, (vd + d / 2 * wd) / r, (vd - d / 2 * wd) / r,
                         add])
    return acceleration


PRINTED_TERMS = PrintedTerms(
    source="E. Lew, 'Modeling the Two-Wheeled Self-Balancing Robot' (slides, 2019): 'Approach' (constraints, S), "
           "'Energy Expressions', 'Lagrangian Method', 'DE System Conversion for TWIP'",
    terms=_TERMS,
    inputs=("tau_r", "tau_l"),
    corrections=_CORRECTIONS,
    assumptions=(MOTORS_ON_PLATFORM, ROTOR_INERTIA, YAW_INERTIA, PLANAR_SPLIT),
    references={t.reference: reference(t.reference) for t in _TERMS},
    equations=paper_equations,
    ranges={"alpha": (-1.0, 1.0), "v": (-1.0, 1.0), "dv": (-3.0, 3.0), "d_l": (-1.0, 1.0), "d_r": (-1.0, 1.0),
            "tau_r": (-0.4, 0.4), "tau_l": (-0.4, 0.4), "y1": (-1.0, 1.0), "y2": (-3.0, 3.0),
            "y3": (-3.0, 3.0), "y4": (-3.0, 3.0), "y5": (-1.0, 1.0), "y6": (-1.0, 1.0)},
)
# ================================ end of the printed terms ====================================
