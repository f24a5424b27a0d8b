"""Two-wheeled self-balancing robot (twip): the mechanism's SPEC, built from its files.

  model.py            parameters and sources, variants, coordinate map, motor arrangements (input
                      map), rolling constraints, supports, torque limit
  paper.py            E. Lew's slides: citation, printed terms, corrections, modelling assumptions,
                      the slides' own equations of motion
  references.py       the printed terms' reference quantities, from Pinocchio
  derivation.py       the hand-derived reduced dynamics (sympy)
  controllability.py  the fast flow of ``lagrangian-zoo controllability twip``
  control.py          LQR balance, its gains and tested tilt range, the figure-eight reference
  scenarios.py        passive, balance, drive
Model card: robots/twip/README.md.
"""
from __future__ import annotations

from ...paths import robots_dir
from ...spec import MechanismSpec
from .control import CONTROL
from .model import (ACTUATED, COORDINATES, PARAMETERS, REDUCED_VELOCITIES, VARIANT_ALLOW, VARIANTS, armature,
                    input_map, plant_extras, supports)
from .paper import CITATION, PRINTED_TERMS
from .scenarios import balance, drive, passive

__all__ = ["SPEC"]

SPEC = MechanismSpec(
    name="twip",
    title="Two-wheeled self-balancing robot (planar base, two rolling wheels, pitching body; nonholonomic)",
    paper='E. Lew, "Modeling the Two-Wheeled Self-Balancing Robot", lecture slides, 2019',
    citation=CITATION,
    xacro=robots_dir() / "twip" / "twip.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=ACTUATED,
    scenarios={"passive": passive, "balance": balance, "drive": drive},
    default_scenario="balance",
    demo_scenarios=("balance",),
    extras={"control": CONTROL},
    variants=VARIANTS,
    variant_allow=VARIANT_ALLOW,
    root_joint="planar",
    plant_extras=plant_extras,
    equilibria={"upright": [0.0] * 6},
    relations=((lambda p: p["w"] < p["d"], "the wheels (width w) must not overlap: w < d"),),
    input_map=input_map,
    supports=supports,
    armature=armature,
    reduced_velocities=REDUCED_VELOCITIES,
    printed_terms=PRINTED_TERMS,
    replay_traces=("base_footprint",),
)
