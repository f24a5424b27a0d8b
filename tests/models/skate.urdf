<?xml version="1.0"?>
<!-- Test model for velocity constraints: a planar skate / Chaplygin sleigh on the horizontal plane,
     parametrised by prismatic x, prismatic y (massless virtual carriages, as a virtual planar base)
     and a revolute yaw joint at the blade. The sleigh body has mass 1 kg, its centre of mass at
     a = 0.15 m ahead of the blade along the body x axis, inertia about its COM 0.01 kg m^2 about z
     (box-like 0.3 x 0.2 x 0.05 m: Izz = m(0.3^2+0.2^2)/12 ~ 0.0108, rounded to 0.01 for the
     hand-derived equations; Ixx, Iyy from the same box). The knife-edge (blade along body x at
     the yaw axis) forbids lateral velocity: -sin(th) xd + cos(th) yd = 0.
     skate_body.urdf is the same body alone, for a planar root joint. -->
<robot name="skate">
  <link name="world"/>
  <joint name="x" type="prismatic">
    <parent link="world"/>
    <child link="carriage_x"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="100" velocity="100"/>
  </joint>
  <link name="carriage_x"/>
  <joint name="y" type="prismatic">
    <parent link="carriage_x"/>
    <child link="carriage_y"/>
    <axis xyz="0 1 0"/>
    <limit lower="-100" upper="100" effort="100" velocity="100"/>
  </joint>
  <link name="carriage_y"/>
  <joint name="yaw" type="revolute">
    <parent link="carriage_y"/>
    <child link="sleigh"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="100" velocity="100"/>
  </joint>
  <link name="sleigh">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00354166666667" ixy="0" ixz="0" iyy="0.00770833333333" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
