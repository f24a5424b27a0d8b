<?xml version="1.0"?>
<!-- Test model for rolling without slipping: a chassis (to be given a planar root at the axle
     height, pin.JointModelPlanar()) with two wheels of radius 0.05 m on one axle, track 0.3 m
     (wheel centres at y = +-0.15 m). Chassis: 2 kg, COM 0.1 m ahead of the axle, izz 0.03 about
     its COM. Wheels: 0.2 kg solid discs, width 0.02 m: iyy = m r^2/2 = 2.5e-4, ixx = izz =
     m (3 r^2 + w^2)/12 = 1.3166666667e-4. -->
<robot name="two_wheel_cart">
  <link name="chassis">
    <inertial>
      <origin xyz="0.1 0 0.02" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_left"/>
    <origin xyz="0 0.15 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="1.3166666667e-4" ixy="0" ixz="0" iyy="2.5e-4" iyz="0" izz="1.3166666667e-4"/>
    </inertial>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_right"/>
    <origin xyz="0 -0.15 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="1.3166666667e-4" ixy="0" ixz="0" iyy="2.5e-4" iyz="0" izz="1.3166666667e-4"/>
    </inertial>
  </link>
</robot>
