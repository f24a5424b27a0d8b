"""Four-link walking leg on a moving vehicle body (free-flyer root), with a sprung foot.

Paper: "Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle",
Journal of the Arkansas Academy of Science 53 (1999) (Newton-Euler equations with base motion,
eqs. 1-39; inverse kinematics, eqs. 40-43). Parameters: the Solo-12 front leg (F. Grimminger et
al., "An Open Torque-Controlled Modular Robot Architecture for Legged Locomotion Research", IEEE
RA-L 5(2), 2020; URDF of example-robot-data); mapping in robots/walking_leg/README.md.

Files: ``model.py`` parameters, coordinate map, foot spring, ground contact, moving base;
``kinematics.py`` the paper's frames (eqs. 11-17) and inverse kinematics (eq. 43); ``newton_euler.py``
the paper's Newton-Euler equations (eqs. 5-39); ``paper.py`` citation, readings and printed terms
(``paper_terms.py`` their tables, ``references.py`` Pinocchio's values of them); ``control.py``
the stance controller, the swing's IK reference, the minimum-jerk step and the control rate;
``scenarios.py`` passive, stance, swing. Table of concerns: robots/walking_leg/README.md, "Files".
"""
from __future__ import annotations

from ...paths import robots_dir
from ...spec import MechanismSpec
from .kinematics import LegIK
from .model import COORDINATES, PARAMETERS, plant_extras
from .paper import CITATION, build_printed_terms
from .scenarios import passive, stance, swing

__all__ = ["SPEC"]

SPEC = MechanismSpec(
    name="walking_leg",
    title="Four-link walking leg on a moving body (free-flyer base, sprung foot, 10 DOF)",
    paper='"Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle", '
          "Journal of the Arkansas Academy of Science 53 (1999)",
    xacro=robots_dir() / "walking_leg" / "walking_leg.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=("shoulder", "hip", "knee"),
    scenarios={"passive": passive, "stance": stance, "swing": swing},
    default_scenario="stance",
    demo_scenarios=("stance", "swing"),
    root_joint="free_flyer",
    plant_extras=plant_extras,
    ik=LegIK(),
    printed_terms=build_printed_terms(),
    citation=CITATION,
)
