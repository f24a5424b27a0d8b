"""A cart-pole registered only by the conformance tests (tests/test_zoo_conformance.py), to show that
a new mechanism gets every conformance check by being registered, and broken copies of it that must
fail the right check.

Cart: prismatic joint "cart" along x (actuated, force F, damping bx), mass mc. Pole: continuous joint
"pole" about +y at the cart, COM at l along the pole's +z (upright at th = 0; a rotation th about y
takes z to (sin th, 0, cos th)), mass m, inertia I about its COM. By hand:
  T = 1/2 (mc + m) x'^2 + m l cos(th) x' th' + 1/2 (I + m l^2) th'^2,  V = m g l cos(th),
  M = [[mc + m, m l cos th], [., I + m l^2]], Christoffel C = [[0, -m l sin(th) th'], [0, 0]],
  G = (0, -m g l sin th), Fv = (bx x', bth th'), Q = (F, 0).
"""
from __future__ import annotations

import shutil
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from lagrangian_zoo.coordinates import JointCoordinateMap
from lagrangian_zoo.crosscheck import PrintedTerms, Term
from lagrangian_zoo.inputs import PiecewiseConstant
from lagrangian_zoo.spec import Citation, MechanismSpec, Parameter, Scenario

TOY = "zoo_toy"
REPO = Path(__file__).resolve().parent.parent

XACRO = """<?xml version="1.0"?>
<robot name="NAME" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="mc" default="1.5"/>
  <xacro:arg name="m" default="0.3"/>
  <xacro:arg name="l" default="0.4"/>
  <xacro:arg name="I" default="0.016"/>
  <xacro:arg name="bx" default="0.2"/>
  <xacro:arg name="bth" default="0.01"/>
  <link name="world"/>
  <joint name="cart" type="prismatic">
    <parent link="world"/><child link="cart_link"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="100" velocity="100"/>
    <dynamics damping="$(arg bx)" friction="0"/>
  </joint>
  <link name="cart_link">
    <inertial><mass value="$(arg mc)"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><geometry><box size="0.2 0.1 0.05"/></geometry></visual>
  </link>
  <joint name="pole" type="continuous">
    <parent link="cart_link"/><child link="pole_link"/><axis xyz="0 1 0"/>
    <dynamics damping="$(arg bth)" friction="0"/>
  </joint>
  <link name="pole_link">
    <inertial><origin xyz="0 0 $(arg l)"/><mass value="$(arg m)"/>
      <inertia ixx="$(arg I)" ixy="0" ixz="0" iyy="$(arg I)" iyz="0" izz="${$(arg I) / 100}"/></inertial>
    <visual><origin xyz="0 0 $(arg l)"/><geometry><cylinder radius="0.01" length="${2 * $(arg l)}"/></geometry></visual>
  </link>
</robot>
"""

CARD = """# NAME: a cart-pole for the conformance tests

<!-- results:begin -->
<!-- results:end -->

## Errata
<!-- errata:begin -->
<!-- errata:end -->
"""

SRC = "test fixture (hand derivation in tests/_zoo_toy.py)"
PARAMETERS = (
    Parameter("mc", 1.5, "kg", "positive", SRC, "cart mass"),
    Parameter("m", 0.3, "kg", "positive", SRC, "pole mass"),
    Parameter("l", 0.4, "m", "positive", SRC, "pole COM from the pivot"),
    Parameter("I", 0.016, "kg m^2", "positive", SRC, "pole inertia about its COM"),
    Parameter("bx", 0.2, "N s/m", "nonnegative", SRC, "cart damping"),
    Parameter("bth", 0.01, "N m s/rad", "nonnegative", SRC, "pole damping"),
    Parameter("g", 9.81, "m/s^2", "positive", SRC, "gravity", target="model"),
)

TERMS = PrintedTerms(
    source="the hand derivation of tests/_zoo_toy.py",
    terms=(Term("M11", "M", (1, 1), "mc + m"), Term("M12", "M", (1, 2), "m*l*cos(th)"),
           Term("M21", "M", (2, 1), same_as="M12"), Term("M22", "M", (2, 2), "I + m*l**2"),
           Term("C11", "C", (1, 1), "0"), Term("C12", "C", (1, 2), "-m*l*sin(th)*dth"),
           Term("C21", "C", (2, 1), "0"), Term("C22", "C", (2, 2), "0"),
           Term("G1", "G", (1,), "0"), Term("G2", "G", (2,), "-m*g*l*sin(th)"),
           Term("Fv1", "Fv", (1,), "bx*dx"), Term("Fv2", "Fv", (2,), "bth*dth"),
           Term("Q1", "Q", (1,), "F"), Term("Q2", "Q", (2,), "0"),
           Term("T", "energy", (), "1/2*(mc + m)*dx**2 + m*l*cos(th)*dx*dth + 1/2*(I + m*l**2)*dth**2",
                energy="kinetic"),
           Term("V", "energy", (), "m*g*l*(cos(th) - 1)", energy="potential")),
    kinetic=("T",), potential=("V",), dissipation="1/2*(bx*dx**2 + bth*dth**2)", input_power="F*dx",
    inputs=("F",))


def push(mech) -> Scenario:
    """A 2 N push on the cart for 0.1 s, then -1 N, pole tilted 0.2 rad."""
    return Scenario("push", push.__doc__, p0=[0.0, 0.2], pd0=[0.0, 0.0], t_final=0.3,
                    inputs=PiecewiseConstant([(0.0, 0.1, [2.0]), (0.1, 0.3, [-1.0])]))


def passive(mech) -> Scenario:
    """No input, no damping, pole released at 0.5 rad."""
    return Scenario("passive", passive.__doc__, p0=[0.0, 0.5], pd0=[0.3, 0.0], t_final=0.3, friction=False)


def spec(name: str, root: Path) -> MechanismSpec:
    return MechanismSpec(
        name=name, title="Cart-pole (conformance test toy)", paper="test fixture", xacro=root / "robots" / name /
        f"{name}.urdf.xacro", parameters=PARAMETERS,
        coordinates=JointCoordinateMap(("x", "th"), ("cart", "pole"), units=("m", "rad")), actuated=("cart",),
        scenarios={"push": push, "passive": passive}, default_scenario="push", printed_terms=TERMS,
        citation=Citation(title="A cart-pole for a conformance suite", authors=("Test, T.",), kind="test fixture",
                          year=2026))


def notebook(name: str):
    """A short notebook of the toy's own: builds its URDF from the xacro and steps Pinocchio."""
    return new_notebook(cells=[
        new_markdown_cell(f"# {name}\nThe conformance suite's toy: its URDF from its xacro, one ABA step."),
        new_code_cell("import os\nfrom pathlib import Path\n\nimport numpy as np\nimport pinocchio as pin\n\n"
                      "from lagrangian_zoo.urdf_build import build_urdf\n\n"
                      f"urdf = build_urdf(Path(os.environ['LAGRANGIAN_ZOO_REPO']) / 'robots' / {name!r} / "
                      f"'{name}.urdf.xacro')\nmodel = pin.buildModelFromXML(urdf)\n"
                      "zero = np.zeros(model.nv)\n"
                      "a = pin.aba(model, model.createData(), pin.neutral(model), zero, zero)\n"
                      "assert model.nv == 2 and np.all(np.isfinite(a))")],
        metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})


def make_repo(root: Path, names) -> None:
    """A source tree at ``root``: the real robots/ folders (symlinked), a copy of the README, and for
    each toy name its xacro, card skeleton and notebook (the generated files come later)."""
    (root / "robots").mkdir(parents=True)
    for d in (REPO / "robots").iterdir():
        (root / "robots" / d.name).symlink_to(d)
    (root / "notebooks").mkdir()
    shutil.copy(REPO / "README.md", root / "README.md")
    for name in names:
        folder = root / "robots" / name
        folder.mkdir()
        (folder / f"{name}.urdf.xacro").write_text(XACRO.replace("NAME", name))
        (folder / "README.md").write_text(CARD.replace("NAME", name))
        nbformat.write(notebook(name), root / "notebooks" / f"{name}.ipynb")

