"""Passenger rail vehicle: car body, 2 bolsters, 2 bogie frames, 4 wheelsets (37 DOF): ``SPEC`` built from its files.

  model.py       parameters and their sources, bodies and coordinates (z-y-x Euler angles), suspension
                 and contact elements, static equilibrium
  contact.py     wheel-rail contact: Hertz normal contact, Kalker's linear creep, the force element
                 (virtual work: Q = J^T F), the raised-cosine rail irregularity
  paper.py       citation, the printed quantities (eqs. 4-48) and their corrections and assumptions;
                 the paper prints no equations of motion (a clear error says so)
  paper_tree.py  the paper's own relative kinematic chain as a Pinocchio model
  references.py  the printed quantities' reference values, from Pinocchio
  scenarios.py   static, passive, vertical_bump, lateral_kick (below / above the critical speed), replay scene
  studies.py     the linear critical speed and the hunting frequency
"""
from ...spec import MechanismSpec
from .model import COORDINATES, DIRECTIONS, PARAMETERS, RELATIONS, TRACK_PARAMETERS, VALID_STATES, VARIANTS, \
    XACRO, plant_extras
from .paper import CITATION, PRINTED_TERMS
from .scenarios import SCENARIOS, scene
from .studies import CRITICAL_SPEED

__all__ = ["SPEC"]

SPEC = MechanismSpec(
    name="rail_vehicle",
    title="Rail vehicle: car body, 2 bolsters, 2 bogie frames, 4 wheelsets (37 DOF)",
    paper="'Rail Vehicle Modelling and Simulation using Lagrangian Method' (journal article); parameters: "
          "S. Iwnicki, 'Manchester benchmarks for rail vehicle simulation', Vehicle System Dynamics "
          "30(3-4):295-313, 1998",
    xacro=XACRO,
    parameters=PARAMETERS + TRACK_PARAMETERS,
    coordinates=COORDINATES,
    actuated=(),
    scenarios=SCENARIOS,
    default_scenario="vertical_bump",
    demo_scenarios=("vertical_bump", "lateral_kick_above"),
    variants=VARIANTS,
    printed_terms=PRINTED_TERMS,
    plant_extras=plant_extras,
    scene=scene,
    relations=RELATIONS,
    citation=CITATION,
    status="model, simulation, replay, modes, critical speed, cross-check (tests)",
    extras={"valid_states": VALID_STATES, "directions": DIRECTIONS, "critical_speed": CRITICAL_SPEED},
)
