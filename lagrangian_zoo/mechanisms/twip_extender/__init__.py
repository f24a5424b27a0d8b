"""Two-wheeled inverted pendulum with a two-link body and a prismatic extender (5 DOF): the SPEC.

Goher and Tokhi, "A New Configuration of Two-Wheeled Inverted Pendulum: A Lagrangian-Based
Mathematical Approach" (model card robots/twip_extender/README.md). One file per concern:

    model.py          parameters and sources, coordinate map, input map, force elements, constraints,
                      supports, equilibria
    derivation.py     the sympy derivation (energies, mass matrix, exact reduced equations of motion)
    paper.py          citation, inferred constants C3 ... C22, the list of printed terms
    paper_terms.py    the printed terms as transcribed, their readings and corrections (one table)
    reference.py      the printed quantities computed from Pinocchio (the cross-check's references)
    term_check.py     every printed term against Pinocchio (the mechanism's own check)
    terms_file.py     the generated robots/twip_extender/printed_terms.json and its registration
    linearization.py  linearisation in paper coordinates about upright
    control.py        lift_and_hold references, LQR, the five PID loops and their gains
    scenarios.py      passive, lift_and_hold, lift_and_hold_lqr, balance_recovery
    studies.py        the damping study
"""
from __future__ import annotations

from ...paths import robots_dir
from ...spec import MechanismSpec
from .control import CONTROL_EXTRAS
from .model import (ACTUATED, COORDINATES, EQUILIBRIA, PARAMETERS, SCENARIO_V_EPS, VARIANTS, input_map,
                    plant_extras, relations, supports)
from .paper import CITATION
from .scenarios import SCENARIOS
from .terms_file import build_printed_terms

__all__ = ["SPEC"]

SPEC = MechanismSpec(
    name="twip_extender",
    title="Two-wheeled inverted pendulum with a two-link body and a prismatic extender",
    paper="K. M. Goher and M. O. Tokhi, 'A New Configuration of Two-Wheeled Inverted Pendulum: A "
          "Lagrangian-Based Mathematical Approach' (conference paper)",
    xacro=robots_dir() / "twip_extender" / "twip_extender.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=ACTUATED,
    input_map=input_map,
    supports=supports,
    variants=VARIANTS,
    scenarios=dict(SCENARIOS),
    default_scenario="passive",
    demo_scenarios=("passive", "lift_and_hold"),
    root_joint="planar",
    plant_extras=plant_extras,
    # the joints' velocities are independent under rolling (the root's follow from the wheels'); the
    # link-2 one is relative: theta2' - theta1'
    reduced_velocities=(("wheel_left_joint", 0, "ddeltaL"), ("wheel_right_joint", 0, "ddeltaR"),
                        ("link1_joint", 0, "dtheta1"), ("link2_joint", 0, "dtheta21"), ("payload_joint", 0, "dQ")),
    equilibria=EQUILIBRIA,
    relations=relations(),
    citation=CITATION,
    plant_options={"v_eps": SCENARIO_V_EPS},
    status="model, simulation, replay, cross-check (31 terms), exact stick-slip, end stops, five-loop PID and LQR, "
           "damping study",
    printed_terms=build_printed_terms(),
    extras={"control": CONTROL_EXTRAS},
)
