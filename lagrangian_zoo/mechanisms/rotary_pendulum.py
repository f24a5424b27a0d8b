"""Rotary inverted pendulum: two horizontal arms (q1, q2) and a pendulum (q3).

Paper: "Design of rotary inverted pendulum swinging-up and stabilizing", shared/seeds/
003_ca2ebd83a38c0c12.txt. Coordinates (model card robots/rotary_pendulum/README.md):
  q1  arm 1 about the vertical, from the world x axis, counter-clockwise seen from above;
  q2  arm 2 about the vertical, relative to arm 1;
  q3  pendulum about arm 2's axis, 0 upright; q3 > 0 tilts it to arm 2's right (-y of arm 2).
They equal the URDF's joint1..joint3 angles (S = I, no offset).
"""
from __future__ import annotations

from ..coordinates import JointCoordinateMap
from ..inputs import PiecewiseConstant
from ..paths import robots_dir
from ..spec import MechanismSpec, Parameter, Scenario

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


def paper_torque_test(mech) -> Scenario:
    """Section 4: tau1 = 0.15 N m on arm 1 for 1 s, then tau2 = 0.13 N m on arm 2 for 1 s,
    pendulum upright at rest, damping of Table 1."""
    schedule = PiecewiseConstant([(0.0, 1.0, [0.15, 0.0]), (1.0, 2.0, [0.0, 0.13])])
    return Scenario("paper_torque_test", paper_torque_test.__doc__, p0=[0, 0, 0], pd0=[0, 0, 0],
                    t_final=2.0, inputs=schedule)


def passive(mech) -> Scenario:
    """No input, no damping, released at rest with the pendulum tilted 0.3 rad: energy is conserved."""
    return Scenario("passive", passive.__doc__, p0=[0.0, 0.4, 0.3], pd0=[0, 0, 0], t_final=5.0,
                    inputs=None, friction=False)


SPEC = MechanismSpec(
    name="rotary_pendulum",
    title="Rotary inverted pendulum (two arms and a pendulum, 3 DOF)",
    paper="shared/seeds/003_ca2ebd83a38c0c12.txt: 'Design of rotary inverted pendulum swinging-up and stabilizing'",
    xacro=robots_dir() / "rotary_pendulum" / "rotary_pendulum.urdf.xacro",
    parameters=PARAMETERS,
    coordinates=COORDINATES,
    actuated=("joint1", "joint2"),
    scenarios={"paper_torque_test": paper_torque_test, "passive": passive},
    default_scenario="paper_torque_test",
    variants={"consistent": {"variant": "consistent"}, "paper_assumptions": {"variant": "paper_assumptions"}},
    variant_allow={"paper_assumptions": frozenset({"pendulum"})},
)
