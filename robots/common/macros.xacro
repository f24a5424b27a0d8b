<?xml version="1.0"?>
<!--
  Shared xacro macros of lagrangian-zoo: inertias of primitive bodies and display helpers.
  Every macro takes SI units (kg, m, kg m^2). Inertias are about the body's centre of mass,
  expressed in the link frame.
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- Inertial block with an explicit diagonal inertia about the COM at (x y z). -->
  <xacro:macro name="inertial_diag" params="m ixx iyy izz x:=0 y:=0 z:=0">
    <inertial>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <mass value="${m}"/>
      <inertia ixx="${ixx}" ixy="0" ixz="0" iyy="${iyy}" iyz="0" izz="${izz}"/>
    </inertial>
  </xacro:macro>

  <!-- Solid box of sides (a b c) along (x y z), COM at its centre (x y z). -->
  <xacro:macro name="inertial_box" params="m a b c x:=0 y:=0 z:=0">
    <xacro:inertial_diag m="${m}" x="${x}" y="${y}" z="${z}"
      ixx="${m*(b*b+c*c)/12}" iyy="${m*(a*a+c*c)/12}" izz="${m*(a*a+b*b)/12}"/>
  </xacro:macro>

  <!-- Solid cylinder of radius r and length h, its axis along the link's axis `axis` (x, y or z). -->
  <xacro:macro name="inertial_cylinder" params="m r h axis:=z x:=0 y:=0 z:=0">
    <xacro:property name="ia" value="${m*r*r/2}"/>
    <xacro:property name="it" value="${m*(3*r*r+h*h)/12}"/>
    <xacro:if value="${axis == 'x'}"><xacro:inertial_diag m="${m}" ixx="${ia}" iyy="${it}" izz="${it}" x="${x}" y="${y}" z="${z}"/></xacro:if>
    <xacro:if value="${axis == 'y'}"><xacro:inertial_diag m="${m}" ixx="${it}" iyy="${ia}" izz="${it}" x="${x}" y="${y}" z="${z}"/></xacro:if>
    <xacro:if value="${axis == 'z'}"><xacro:inertial_diag m="${m}" ixx="${it}" iyy="${it}" izz="${ia}" x="${x}" y="${y}" z="${z}"/></xacro:if>
  </xacro:macro>

  <!--
    Rod whose transverse inertia J about its COM is given (the papers' tables give J directly, not a
    geometry), with axial inertia ia. Axis along x, y or z of the link frame.
  -->
  <xacro:macro name="inertial_rod" params="m J ia axis:=x x:=0 y:=0 z:=0">
    <xacro:if value="${axis == 'x'}"><xacro:inertial_diag m="${m}" ixx="${ia}" iyy="${J}" izz="${J}" x="${x}" y="${y}" z="${z}"/></xacro:if>
    <xacro:if value="${axis == 'y'}"><xacro:inertial_diag m="${m}" ixx="${J}" iyy="${ia}" izz="${J}" x="${x}" y="${y}" z="${z}"/></xacro:if>
    <xacro:if value="${axis == 'z'}"><xacro:inertial_diag m="${m}" ixx="${J}" iyy="${J}" izz="${ia}" x="${x}" y="${y}" z="${z}"/></xacro:if>
  </xacro:macro>

  <!-- Display cylinder of radius r and length h along the link's x, y or z axis, centred at (x y z). -->
  <xacro:macro name="visual_cylinder" params="r h axis:=z x:=0 y:=0 z:=0 material:=grey">
    <visual>
      <xacro:if value="${axis == 'x'}"><origin xyz="${x} ${y} ${z}" rpy="0 ${pi/2} 0"/></xacro:if>
      <xacro:if value="${axis == 'y'}"><origin xyz="${x} ${y} ${z}" rpy="${pi/2} 0 0"/></xacro:if>
      <xacro:if value="${axis == 'z'}"><origin xyz="${x} ${y} ${z}" rpy="0 0 0"/></xacro:if>
      <geometry><cylinder radius="${r}" length="${h}"/></geometry>
      <material name="${material}"/>
    </visual>
  </xacro:macro>

  <xacro:macro name="visual_box" params="a b c x:=0 y:=0 z:=0 material:=grey">
    <visual>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><box size="${a} ${b} ${c}"/></geometry>
      <material name="${material}"/>
    </visual>
  </xacro:macro>

  <!--
    Wheel: a solid disc of mass m, radius r and width w turning about the link's y axis
    (the axle), with inertia m r^2/2 about the axle unless J is given.
  -->
  <xacro:macro name="wheel_link" params="name m r w J:=None material:=dark">
    <link name="${name}">
      <xacro:if value="${J == None}"><xacro:inertial_cylinder m="${m}" r="${r}" h="${w}" axis="y"/></xacro:if>
      <xacro:unless value="${J == None}"><xacro:inertial_diag m="${m}" ixx="${m*(3*r*r+w*w)/12}" iyy="${J}" izz="${m*(3*r*r+w*w)/12}"/></xacro:unless>
      <xacro:visual_cylinder r="${r}" h="${w}" axis="y" material="${material}"/>
    </link>
  </xacro:macro>

  <!-- Colours used by every model. -->
  <xacro:macro name="zoo_materials">
    <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    <material name="dark"><color rgba="0.15 0.15 0.18 1"/></material>
    <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
    <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>
    <material name="red"><color rgba="0.85 0.2 0.2 1"/></material>
    <material name="green"><color rgba="0.2 0.7 0.3 1"/></material>
  </xacro:macro>
</robot>
