<?xml version="1.0"?>
<!--
  Four-link walking leg on a free-floating vehicle body, after "Derivation of Equations of Motion for
  a Four Link Robotic Leg for a Walking Vehicle" (J. Arkansas Acad. Sci. 53, 1999). Masses, lengths
  and inertias mapped from the Solo-12 front leg (example-robot-data; see README.md for the mapping).
  The loader adds the free-flyer root joint (the vehicle body's 6 DOF).

  Frames (README.md): the URDF body frame has x forward, y left, z up; the paper's body frame e0 is
  (e01, e02, e03) = (x, -y, -z) (forward, right, down; link "body_e0"). Link i's frame is the paper's
  frame (e_i1, e_i2, e_i3): e_i1 along link i from its joint through its centre of mass.
    shoulder (q1): about e11 = e03 (the vertical of the body); link 1 runs along its own axis.
    hip, knee, foot (q2, q3, q4): about e_i3 = e13, the axes of eq. 15 (rotations about the third axis).
  Generated URDF: walking_leg.urdf (lagrangian-zoo urdf walking_leg -o ...).
-->
<robot name="walking_leg" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../common/macros.xacro"/>

  <!-- vehicle body: Solo-12 base_link -->
  <xacro:arg name="m0" default="1.63315091"/>
  <xacro:arg name="I0xx" default="0.00578574"/>
  <xacro:arg name="I0yy" default="0.01938108"/>
  <xacro:arg name="I0zz" default="0.02476124"/>
  <!-- shoulder position X0 from the body COM, paper body axes e0 (forward, right, down) [m]:
       Solo-12 FR_HAA (0.19, -0.1046, 0) in Solo's base axes -->
  <xacro:arg name="X01" default="0.19"/>
  <xacro:arg name="X02" default="0.1046"/>
  <xacro:arg name="X03" default="0.0"/>
  <!-- link lengths L1..L4 [m], COM offsets xC1..xC4 along each link from its joint [m] -->
  <xacro:arg name="L1" default="0.03"/>
  <xacro:arg name="L2" default="0.16"/>
  <xacro:arg name="L3" default="0.16"/>
  <xacro:arg name="L4" default="0.04"/>
  <xacro:arg name="xC1" default="0.015"/>
  <xacro:arg name="xC2" default="0.078707"/>
  <xacro:arg name="xC3" default="0.08928215"/>
  <xacro:arg name="xC4" default="0.02"/>
  <!-- masses [kg] and principal inertias about the COM in the link frame (11 along the link,
       33 about the joint axis) [kg m^2] -->
  <xacro:arg name="m1" default="0.15"/>
  <xacro:arg name="m2" default="0.14853845"/>
  <xacro:arg name="m3" default="0.03070001"/>
  <xacro:arg name="m4" default="0.00693606"/>
  <xacro:arg name="I1_11" default="1e-08"/>
  <xacro:arg name="I1_22" default="1e-08"/>
  <xacro:arg name="I1_33" default="1e-08"/>
  <xacro:arg name="I2_11" default="3.024e-05"/>
  <xacro:arg name="I2_22" default="0.00041107"/>
  <xacro:arg name="I2_33" default="0.00041193"/>
  <xacro:arg name="I3_11" default="2.16e-06"/>
  <xacro:arg name="I3_22" default="0.00012024"/>
  <xacro:arg name="I3_33" default="0.00012029"/>
  <xacro:arg name="I4_11" default="5.3e-07"/>
  <xacro:arg name="I4_22" default="5.7e-07"/>
  <xacro:arg name="I4_33" default="8.4e-07"/>
  <!-- foot joint viscous damping [N m s/rad] (the foot spring's damper; its stiffness and rest
       angle are a JointSpring of the mechanism module) -->
  <xacro:arg name="c4" default="0.002"/>

  <xacro:property name="L1" value="$(arg L1)"/>
  <xacro:property name="L2" value="$(arg L2)"/>
  <xacro:property name="L3" value="$(arg L3)"/>
  <xacro:property name="L4" value="$(arg L4)"/>
  <!-- revolute joints need limits in URDF; the simulator does not enforce them -->
  <xacro:property name="lim" value="${2*pi}"/>

  <xacro:zoo_materials/>

  <link name="body">
    <xacro:inertial_diag m="$(arg m0)" ixx="$(arg I0xx)" iyy="$(arg I0yy)" izz="$(arg I0zz)"/>
    <xacro:visual_box a="0.42" b="0.2" c="0.05" material="dark"/>
  </link>

  <!-- the paper's body frame e0: forward, right, down -->
  <joint name="body_e0_joint" type="fixed">
    <parent link="body"/>
    <child link="body_e0"/>
    <origin xyz="0 0 0" rpy="${pi} 0 0"/>
  </joint>
  <link name="body_e0"/>

  <!-- shoulder at X0 (e0 axes); frame 1 at q1 = 0: e11 = e03, e12 = e02, e13 = -e01 (eq. 13) -->
  <joint name="shoulder" type="revolute">
    <parent link="body_e0"/>
    <child link="link1"/>
    <origin xyz="$(arg X01) $(arg X02) $(arg X03)" rpy="0 ${-pi/2} 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="${-lim}" upper="${lim}" effort="1000" velocity="1000"/>
  </joint>

  <link name="link1">
    <xacro:inertial_diag m="$(arg m1)" ixx="$(arg I1_11)" iyy="$(arg I1_22)" izz="$(arg I1_33)" x="$(arg xC1)"/>
    <xacro:visual_cylinder r="0.012" h="${L1}" axis="x" x="${L1/2}" material="grey"/>
  </link>

  <joint name="hip" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="${L1} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${-lim}" upper="${lim}" effort="1000" velocity="1000"/>
  </joint>

  <link name="link2">
    <xacro:inertial_diag m="$(arg m2)" ixx="$(arg I2_11)" iyy="$(arg I2_22)" izz="$(arg I2_33)" x="$(arg xC2)"/>
    <xacro:visual_cylinder r="0.01" h="${L2}" axis="x" x="${L2/2}" material="blue"/>
  </link>

  <joint name="knee" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="${L2} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${-lim}" upper="${lim}" effort="1000" velocity="1000"/>
  </joint>

  <link name="link3">
    <xacro:inertial_diag m="$(arg m3)" ixx="$(arg I3_11)" iyy="$(arg I3_22)" izz="$(arg I3_33)" x="$(arg xC3)"/>
    <xacro:visual_cylinder r="0.008" h="${L3}" axis="x" x="${L3/2}" material="green"/>
  </link>

  <joint name="foot" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="${L3} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${-lim}" upper="${lim}" effort="1000" velocity="1000"/>
    <dynamics damping="$(arg c4)" friction="0"/>
  </joint>

  <link name="link4">
    <xacro:inertial_diag m="$(arg m4)" ixx="$(arg I4_11)" iyy="$(arg I4_22)" izz="$(arg I4_33)" x="$(arg xC4)"/>
    <xacro:visual_cylinder r="0.006" h="${L4}" axis="x" x="${L4/2}" material="orange"/>
  </link>

  <!-- the foot's tip: the ground contact point (x4 = L4 e41) -->
  <joint name="foot_tip_joint" type="fixed">
    <parent link="link4"/>
    <child link="foot_tip"/>
    <origin xyz="${L4} 0 0" rpy="0 0 0"/>
  </joint>
  <link name="foot_tip">
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
