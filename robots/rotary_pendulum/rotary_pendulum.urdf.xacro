<?xml version="1.0"?>
<!--
  Rotary (two-arm) inverted pendulum of "Design of rotary inverted pendulum swinging-up and
  stabilizing" (see the model card for the reference). Defaults are the paper's Table 1 (SI units).
  Coordinates (see README.md): q1 arm 1 about the vertical, q2 arm 2 relative to arm 1 about the
  vertical, q3 pendulum about arm 2's axis, 0 = upright.
  Generated URDF: rotary_pendulum.urdf (lagrangian-zoo urdf rotary_pendulum -o ...).
-->
<robot name="rotary_pendulum" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../common/macros.xacro"/>

  <!-- Table 1 of the paper -->
  <xacro:arg name="L1" default="0.1318"/>   <!-- arm 1 length, joint 1 to joint 2 [m] -->
  <xacro:arg name="L2" default="0.09312"/>  <!-- arm 2 length, joint 2 to pendulum pivot [m] -->
  <xacro:arg name="L3" default="0.49"/>     <!-- pendulum length [m] -->
  <xacro:arg name="l1" default="0.0659"/>   <!-- arm 1 COM from joint 1, Table 1: L1/2 [m] -->
  <xacro:arg name="l2" default="0.04656"/>  <!-- arm 2 COM from joint 2, Table 1: L2/2 [m] -->
  <xacro:arg name="l3" default="0.245"/>    <!-- pendulum COM from pivot, Table 1: L3/2 [m] -->
  <xacro:arg name="m1" default="0.059"/>    <!-- [kg] -->
  <xacro:arg name="m2" default="0.03946"/>  <!-- [kg] -->
  <xacro:arg name="m3" default="0.041"/>    <!-- [kg] -->
  <xacro:arg name="J1" default="1.076e-4"/>  <!-- arm 1 inertia about its COM, vertical axis [kg m^2] -->
  <xacro:arg name="J2" default="3.0381e-5"/> <!-- arm 2 inertia about its COM, vertical axis [kg m^2] -->
  <xacro:arg name="J3" default="9.9561e-4"/> <!-- pendulum inertia about its COM, pivot axis [kg m^2] -->
  <xacro:arg name="b1" default="0.0002"/>   <!-- viscous damping of joint 1 [N m s/rad] -->
  <xacro:arg name="b2" default="0.00017"/>  <!-- viscous damping of joint 2 [N m s/rad] -->
  <xacro:arg name="b3" default="0.00027"/>  <!-- viscous damping of joint 3 [N m s/rad] -->
  <!-- Not in the paper: rod radii, for display and for the rods' axial inertia m r^2/2 -->
  <xacro:arg name="r1" default="0.006"/>
  <xacro:arg name="r2" default="0.006"/>
  <xacro:arg name="r3" default="0.005"/>
  <!--
    variant: "consistent" (a physical rigid pendulum: transverse inertia J3 about both axes normal
    to the rod, axial inertia m3 r3^2/2) or "paper_assumptions" (the paper's energy: the pendulum's
    only rotational inertia is J3 about the pivot axis; this violates the triangle inequality on
    purpose and is named so the loader accepts it).
  -->
  <xacro:arg name="variant" default="consistent"/>

  <xacro:property name="L1" value="$(arg L1)"/>
  <xacro:property name="L2" value="$(arg L2)"/>
  <xacro:property name="L3" value="$(arg L3)"/>
  <xacro:property name="r1" value="$(arg r1)"/>
  <xacro:property name="r2" value="$(arg r2)"/>
  <xacro:property name="r3" value="$(arg r3)"/>
  <xacro:property name="m1" value="$(arg m1)"/>
  <xacro:property name="m2" value="$(arg m2)"/>
  <xacro:property name="m3" value="$(arg m3)"/>
  <xacro:property name="J3" value="$(arg J3)"/>
  <xacro:property name="variant" value="$(arg variant)"/>
  <!-- display only: vertical offset between the arms so they do not overlap on screen -->
  <xacro:property name="dz" value="0.02"/>

  <xacro:zoo_materials/>

  <link name="base">
    <xacro:visual_cylinder r="0.03" h="0.10" z="-0.05" material="dark"/>
  </link>

  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="arm1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="$(arg b1)" friction="0"/>
  </joint>

  <link name="arm1">
    <xacro:inertial_rod m="${m1}" J="$(arg J1)" ia="${m1*r1*r1/2}" axis="x" x="$(arg l1)"/>
    <xacro:visual_cylinder r="${r1}" h="${L1}" axis="x" x="${L1/2}" material="blue"/>
  </link>

  <joint name="joint2" type="continuous">
    <parent link="arm1"/>
    <child link="arm2"/>
    <origin xyz="${L1} 0 ${dz}" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="$(arg b2)" friction="0"/>
  </joint>

  <link name="arm2">
    <xacro:inertial_rod m="${m2}" J="$(arg J2)" ia="${m2*r2*r2/2}" axis="x" x="$(arg l2)"/>
    <xacro:visual_cylinder r="${r2}" h="${L2}" axis="x" x="${L2/2}" material="green"/>
  </link>

  <!-- pendulum pivot axis along arm 2 (its x axis); q3 = 0 upright, q3 > 0 tilts towards -y -->
  <joint name="joint3" type="continuous">
    <parent link="arm2"/>
    <child link="pendulum"/>
    <origin xyz="${L2} 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="$(arg b3)" friction="0"/>
  </joint>

  <link name="pendulum">
    <xacro:if value="${variant == 'consistent'}">
      <xacro:inertial_diag m="${m3}" ixx="${J3}" iyy="${J3}" izz="${m3*r3*r3/2}" z="$(arg l3)"/>
    </xacro:if>
    <xacro:if value="${variant == 'paper_assumptions'}">
      <xacro:inertial_diag m="${m3}" ixx="${J3}" iyy="0" izz="0" z="$(arg l3)"/>
    </xacro:if>
    <xacro:visual_cylinder r="${r3}" h="${L3}" axis="z" z="${L3/2}" material="orange"/>
  </link>
</robot>
