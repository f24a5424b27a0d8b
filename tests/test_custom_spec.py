"""A mechanism defined outside the zoo (a MechanismSpec in user code) loads, with a free-flyer root
joint, and runs through the same loader, plant and simulator as the zoo's own."""
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.coordinates import JointCoordinateMap
from lagrangian_zoo.errors import UnknownNameError
from lagrangian_zoo.spec import MechanismSpec, Scenario

MODEL = Path(__file__).parent / "models" / "free_flyer_arm_slider.urdf"


def make_spec(root_joint="free_flyer"):
    return MechanismSpec(
        name="toy_free_flyer", title="toy", paper="none", xacro=MODEL, parameters=(),
        coordinates=JointCoordinateMap(("theta", "s"), ("arm_joint", "slider_joint"), units=("rad", "m")),
        actuated=("arm_joint",), root_joint=root_joint,
        scenarios={"drop": lambda m: Scenario("drop", "free fall", p0=[0.3, 0.05], pd0=[1.0, 0.0], t_final=0.5,
                                              friction=False)},
        default_scenario="drop")


def test_free_flyer_root_joint_and_custom_spec():
    mech = lz.load(make_spec())
    assert (mech.model.nq, mech.model.nv) == (9, 8)
    assert mech.model.joints[1].shortname() == "JointModelFreeFlyer"
    q, v = mech.to_model([0.3, 0.05], [1.0, 0.0])
    assert np.linalg.norm(q[3:7]) == pytest.approx(1.0, abs=1e-15)  # neutral base quaternion
    traj = lz.run_scenario(mech)
    # free fall of the whole system: the centre of mass falls g t^2 / 2 (gravity is the only
    # external force); checks the root joint, the manifold integration and the map together
    data = mech.model.createData()
    c0 = pin.centerOfMass(mech.model, data, traj.q[0])
    c1 = pin.centerOfMass(mech.model, data, traj.q[-1])
    pin.centerOfMass(mech.model, data, traj.q[0], traj.v[0])
    vc0 = data.vcom[0].copy()
    t = traj.t[-1]
    expected = c0 + vc0 * t + 0.5 * mech.model.gravity.linear * t**2
    np.testing.assert_allclose(c1, expected, atol=1e-9)  # RK4 1 ms on a polynomial COM path


def test_unknown_root_joint():
    with pytest.raises(UnknownNameError, match="unknown root joint 'floating'; allowed: free_flyer, planar"):
        lz.load(make_spec("floating"))


def test_plant_extras_reach_every_plant():
    """Forces the URDF cannot express come from spec.plant_extras into every Plant, and a
    scenario's elements add to them: a joint spring k on the arm stores 1/2 k theta^2 (hand)."""
    from dataclasses import replace

    from lagrangian_zoo.control import JointTorquePulse
    from lagrangian_zoo.forces import JointSpring

    spec = replace(make_spec(), plant_extras=lambda mech: {"elements": [JointSpring("arm_joint", k=2.0)]})
    mech = lz.load(spec)
    plant = mech.plant(elements=[JointTorquePulse("arm_joint", 0.1, 0.0, 0.1)])
    assert [type(e).__name__ for e in plant.elements] == ["JointSpring", "JointTorquePulse"]
    q, v = mech.to_model([0.3, 0.0])
    bare = lz.load(make_spec()).plant()
    assert plant.energy(q, v) - bare.energy(q, v) == pytest.approx(0.5 * 2.0 * 0.3**2, rel=1e-12)
