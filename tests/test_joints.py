"""joints.joint_slot: the one lookup of a named joint's place in (q, v), used by the coordinate maps,
force elements, controllers and the input matrix."""
import numpy as np
import pinocchio as pin
import pytest

import _generic_models as G
import lagrangian_zoo as lz
from lagrangian_zoo.control import JointTorquePulse
from lagrangian_zoo.control.pid import JointError
from lagrangian_zoo.control.recipes import bryson_weights
from lagrangian_zoo.errors import ModelError, UnknownNameError
from lagrangian_zoo.forces import JointSpring
from lagrangian_zoo.joints import ANGLE_JOINTS, SCALAR_JOINTS, joint_slot, one_dof_joints
from lagrangian_zoo.plant import Plant


def test_unknown_joint_names_the_joint_and_lists_the_models_joints():
    model = G.free_flyer()
    with pytest.raises(UnknownNameError,
                       match=r"^unknown joint 'elbow'; allowed: arm_joint, root_joint, slider_joint$"):
        joint_slot(model, "elbow")


def test_multi_dof_joint_is_refused_where_one_dof_is_needed():
    model = G.free_flyer()  # root_joint: JointModelFreeFlyer, nq 7, nv 6
    with pytest.raises(ModelError, match=r"'root_joint' \(JointModelFreeFlyer, 6 velocities\) is not a 1-dof joint; "
                                         r"a PID loop needs .* one of: arm_joint, slider_joint$"):
        joint_slot(model, "root_joint", purpose="a PID loop")
    # without the 1-dof requirement the slot is the free-flyer's: q[0:7] (position, quaternion), v[0:6]
    slot = joint_slot(model, "root_joint", one_dof=False)
    assert (slot.idx_q, slot.idx_v, slot.nq, slot.nv, slot.is_angle) == (0, 0, 7, 6, False)


@pytest.mark.parametrize("make", [lambda m: JointSpring("root_joint", k=1.0).bind(m),
                                  lambda m: JointTorquePulse("root_joint", 1.0, 0.0, 0.1).bind(m),
                                  lambda m: JointError(m, "root_joint"),
                                  lambda m: bryson_weights(m, {"root_joint": (0.1, 1.0)}, [1.0]),
                                  lambda m: Plant(m, elements=[JointSpring("root_joint", k=1.0)])])
def test_every_user_of_the_lookup_refuses_the_free_flyer(make):
    """Before joint_slot, LQR scales silently took the first of the free-flyer's six velocities."""
    with pytest.raises(ModelError, match="root_joint.*not a 1-dof joint"):
        make(G.free_flyer())


def test_input_matrix_refuses_a_multi_dof_actuator():
    """input_matrix used to put the input on the first velocity of a multi-dof joint, silently."""
    mech = lz.load("rotary_pendulum")
    from dataclasses import replace
    free = replace(mech, model=G.free_flyer(), spec=replace(mech.spec, actuated=("arm_joint", "root_joint")))
    with pytest.raises(ModelError, match="'root_joint'.*an actuator of input_matrix"):
        free.input_matrix()
    ok = replace(free, spec=replace(mech.spec, actuated=("slider_joint", "arm_joint")))
    B = ok.input_matrix()
    # v = (base twist 0..5, arm 6, slider 7): URDF order arm then slider after the free-flyer's 6
    assert B.shape == (8, 2) and B[7, 0] == 1.0 and B[6, 1] == 1.0 and B.sum() == 2.0


def test_continuous_vs_revolute_vs_prismatic():
    rotary = lz.load("rotary_pendulum").model  # URDF "continuous" joints: (cos, sin) in q
    for k, name in enumerate(("joint1", "joint2", "joint3")):
        s = joint_slot(rotary, name)
        assert s.is_angle and s.kind in ANGLE_JOINTS and (s.nq, s.nv) == (2, 1)
        assert (s.idx_q, s.idx_v) == (2 * k, k)
    ff = G.free_flyer()  # arm axis (0, 0.6, 0.8): unaligned; after the free-flyer's q[0:7], v[0:6]
    arm, slider = joint_slot(ff, "arm_joint"), joint_slot(ff, "slider_joint")
    assert (arm.kind, arm.is_angle, arm.idx_q, arm.idx_v) == ("JointModelRevoluteUnaligned", False, 7, 6)
    assert (slider.kind, slider.is_angle, slider.idx_q, slider.idx_v) == ("JointModelPX", False, 8, 7)  # axis 1 0 0
    assert one_dof_joints(ff) == ["arm_joint", "slider_joint"]


@pytest.mark.parametrize("joint, angle", [(pin.JointModelRZ(), False), (pin.JointModelRUBZ(), True),
                                          (pin.JointModelPX(), False)])
def test_kind_sets_agree_with_pinocchios_configuration_sizes(joint, angle):
    """is_angle <=> q holds (cos, sin): nq 2 with nv 1, and pin.neutral is (1, 0) for it."""
    model = pin.Model()
    model.addJoint(0, joint, pin.SE3.Identity(), "j")
    s = joint_slot(model, "j")
    assert s.is_angle == angle and (s.kind in ANGLE_JOINTS) == angle and (s.kind in SCALAR_JOINTS) != angle
    assert (model.nq, model.nv) == ((2, 1) if angle else (1, 1))
    np.testing.assert_array_equal(pin.neutral(model), [1.0, 0.0] if angle else [0.0])
