"""Rotary inverted pendulum: parameters (paper Table 1), coordinates, equilibria, variants.

Coordinates (model card robots/rotary_pendulum/README.md):
  q1  arm 1 about the vertical, from the world x axis, counter-clockwise seen from above;
  q2  arm 2 about the vertical, relative to arm 1;
  q3  pendulum about arm 2's axis, 0 upright; q3 > 0 tilts it to arm 2's right (-y of arm 2).
They equal the URDF's joint1..joint3 angles (S = I, no offset).
"""
from __future__ import annotations

import math

from ...coordinates import JointCoordinateMap
from ...paths import robots_dir
from ...spec import Parameter

XACRO = robots_dir() / "rotary_pendulum" / "rotary_pendulum.urdf.xacro"

T1 = "paper Table 1"
PARAMETERS = (
    Parameter("L1", 0.1318, "m", "positive", T1, "arm 1 length (joint 1 to joint 2)"),
    Parameter("L2", 0.09312, "m", "positive", T1, "arm 2 length (joint 2 to pendulum pivot)"),
    Parameter("L3", 0.49, "m", "positive", T1, "pendulum length"),
    Parameter("m1", 0.059, "kg", "positive", T1, "arm 1 mass"),
    Parameter("m2", 0.03946, "kg", "positive", T1, "arm 2 mass"),
    Parameter("m3", 0.041, "kg", "positive", T1, "pendulum mass"),
    Parameter("J1", 1.076e-4, "kg m^2", "positive", T1, "arm 1 inertia about its COM (vertical axis)"),
    Parameter("J2", 3.0381e-5, "kg m^2", "positive", T1, "arm 2 inertia about its COM (vertical axis)"),
    Parameter("J3", 9.9561e-4, "kg m^2", "positive", T1, "pendulum inertia about its COM (pivot axis)"),
    Parameter("b1", 0.0002, "N m s/rad", "nonnegative", T1, "viscous damping, joint 1"),
    Parameter("b2", 0.00017, "N m s/rad", "nonnegative", T1, "viscous damping, joint 2"),
    Parameter("b3", 0.00027, "N m s/rad", "nonnegative", T1, "viscous damping, joint 3"),
    Parameter("r1", 0.006, "m", "positive", "chosen: display radius; axial inertia m1 r1^2/2", "arm 1 radius"),
    Parameter("r2", 0.006, "m", "positive", "chosen: display radius; axial inertia m2 r2^2/2", "arm 2 radius"),
    Parameter("r3", 0.005, "m", "positive", "chosen: display radius; axial inertia m3 r3^2/2", "pendulum radius"),
    Parameter("g", 9.81, "m/s^2", "positive", T1, "gravity", target="model"),
    Parameter("l1", lambda p: p["L1"] / 2, "m", "positive", "paper Table 1: L1/2", "arm 1 COM from joint 1"),
    Parameter("l2", lambda p: p["L2"] / 2, "m", "positive", "paper Table 1: L2/2", "arm 2 COM from joint 2"),
    Parameter("l3", lambda p: p["L3"] / 2, "m", "positive", "paper Table 1: L3/2", "pendulum COM from pivot"),
)

COORDINATES = JointCoordinateMap(names=("q1", "q2", "q3"), joints=("joint1", "joint2", "joint3"))

RELATIONS = tuple((lambda p, i=i: 0 < p[f"l{i}"] <= p[f"L{i}"],
                   f"the centre of mass l{i} must lie on the rod: 0 < l{i} <= L{i}") for i in (1, 2, 3))

# Equilibria at rest (paper coordinates). The arms turn about vertical axes, so any (q1, q2) is an
# equilibrium; these two fix the arms at zero.
EQUILIBRIA = {"upright": [0.0, 0.0, 0.0], "hanging": [0.0, 0.0, math.pi]}

# paper_assumptions: the model of the paper's eq. 13, the pendulum without its rotational energy about
# the vertical (paper.PENDULUM_ROTATION); its link is then allowed to violate the triangle inequality
VARIANTS = {"consistent": {"variant": "consistent"}, "paper_assumptions": {"variant": "paper_assumptions"}}
VARIANT_ALLOW = {"paper_assumptions": frozenset({"pendulum"})}
