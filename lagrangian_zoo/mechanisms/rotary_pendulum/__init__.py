"""Rotary inverted pendulum (two arms and a pendulum, 3 DOF): ``SPEC`` built from its files.

  model.py      parameters (paper Table 1) and their sources, coordinates, equilibria, variants
  paper.py      citation, the printed terms of section 3, their corrections and assumption
  scenarios.py  the paper's torque test, the passive release, swing-up and balance
  control.py    actuator limits (the paper's torques) and the swing-up / LQR gains
"""
from ...spec import MechanismSpec
from .control import CONTROL
from .model import COORDINATES, EQUILIBRIA, PARAMETERS, RELATIONS, VARIANT_ALLOW, VARIANTS, XACRO
from .paper import CITATION, PRINTED_TERMS
from .scenarios import SCENARIOS

__all__ = ["SPEC"]

SPEC = MechanismSpec(
    name="rotary_pendulum",
    title="Rotary inverted pendulum (two arms and a pendulum, 3 DOF)",
    paper=CITATION.text(),
    xacro=XACRO,
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=("joint1", "joint2"),
    scenarios=SCENARIOS,
    default_scenario="paper_torque_test",
    demo_scenarios=("paper_torque_test", "swing_up_and_balance"),
    equilibria=EQUILIBRIA,
    extras={"control": CONTROL},
    variants=VARIANTS,
    variant_allow=VARIANT_ALLOW,
    printed_terms=PRINTED_TERMS,
    relations=RELATIONS,
    citation=CITATION,
    status="model, simulation, replay, cross-check, swing-up and LQR",
)
