<?xml version="1.0"?>
<!-- Test model for the generic core (not a mechanism of the zoo): a free-floating box "base"
     (give it a root joint: pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer()), nq = 7 + 2,
     nv = 6 + 2) carrying an "arm" rod on a revolute joint with an UNALIGNED axis (0, 0.6, 0.8), and
     a "slider" block on a prismatic joint along the arm with position limits [-0.1, 0.15] m.
     Primitive inertias (box: m(b^2+c^2)/12, ..., rod: m r^2/2, m(3r^2+L^2)/12), centres of mass
     off the joint origins and a rotated slider inertia so that no term is trivially zero.
     Joint damping and Coulomb friction are internal forces (they must not change the momentum of
     the free system); tests that need a conservative system switch friction off. -->
<robot name="free_flyer_arm_slider">
  <link name="base">
    <inertial>
      <origin xyz="0.02 -0.01 0.005" rpy="0 0 0"/>
      <mass value="2.0"/>
      <!-- box 0.3 x 0.2 x 0.1 m -->
      <inertia ixx="0.00833333333333" ixy="0" ixz="0" iyy="0.0166666666667" iyz="0" izz="0.0216666666667"/>
    </inertial>
  </link>
  <joint name="arm_joint" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0.15 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="20"/>
    <dynamics damping="0.02" friction="0.0"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <!-- rod along x, length 0.4 m, radius 0.02 m -->
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00671666666667" iyz="0" izz="0.00671666666667"/>
    </inertial>
  </link>
  <joint name="slider_joint" type="prismatic">
    <parent link="arm"/>
    <child link="slider"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.15" effort="50" velocity="2"/>
    <dynamics damping="0.1" friction="0.05"/>
  </joint>
  <link name="slider">
    <inertial>
      <origin xyz="0.01 0.005 0" rpy="0.3 0.2 0.1"/>
      <mass value="0.3"/>
      <!-- box 0.08 x 0.05 x 0.04 m, principal axes rotated by rpy (0.3, 0.2, 0.1) -->
      <inertia ixx="0.0001025" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002225"/>
    </inertial>
  </link>
  <!-- attachment points for force elements (massless, merged into their parents by Pinocchio) -->
  <joint name="base_anchor_joint" type="fixed">
    <parent link="base"/>
    <child link="base_anchor"/>
    <origin xyz="-0.1 0.05 0.05" rpy="0 0 0"/>
  </joint>
  <link name="base_anchor"/>
  <joint name="arm_tip_joint" type="fixed">
    <parent link="arm"/>
    <child link="arm_tip"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_tip"/>
</robot>
