<?xml version="1.0" ?>
<robot name="twip">
  <material name="grey">
    <color rgba="0.6 0.6 0.65 1"/>
  </material>
  <material name="dark">
    <color rgba="0.15 0.15 0.18 1"/>
  </material>
  <material name="blue">
    <color rgba="0.2 0.4 0.8 1"/>
  </material>
  <material name="orange">
    <color rgba="0.95 0.55 0.1 1"/>
  </material>
  <material name="red">
    <color rgba="0.85 0.2 0.2 1"/>
  </material>
  <material name="green">
    <color rgba="0.2 0.7 0.3 1"/>
  </material>
  <!-- the planar root moves this frame on the floor (z = 0); the axle is r above it -->
  <link name="base_footprint"/>
  <joint name="axle_height" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin rpy="0 0 0" xyz="0 0 0.04"/>
  </joint>
  <!-- platform: the axle carrier, COM on the axle midpoint; yaw inertia Ip, a thin rod along y (axial M (r/4)^2/2) -->
  <link name="base_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="8.166666666666668e-05" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="8.166666666666668e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.14" radius="0.01"/>
      </geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left"/>
    <origin rpy="0 0 0" xyz="0 0.07 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_left">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.3e-05" ixy="0" ixz="0" iyy="2.4e-05" iyz="0" izz="1.3e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.02" radius="0.04"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0.011 0"/>
      <geometry>
        <box size="0.064 0.002 0.008"/>
      </geometry>
      <material name="red"/>
    </visual>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right"/>
    <origin rpy="0 0 0" xyz="0 -0.07 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_right">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="1.3e-05" ixy="0" ixz="0" iyy="2.4e-05" iyz="0" izz="1.3e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.02" radius="0.04"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 -0.011 0"/>
      <geometry>
        <box size="0.064 0.002 0.008"/>
      </geometry>
      <material name="red"/>
    </visual>
  </link>
  <!-- body: pitches about the axle; COM l above it when upright -->
  <joint name="pitch" type="continuous">
    <parent link="base_link"/>
    <child link="body"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="body">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.072"/>
      <mass value="0.6"/>
      <inertia ixx="0.0020167999999999996" ixy="0" ixz="0" iyy="0.0010367999999999998" iyz="0" izz="0.0010600000000000002"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.072"/>
      <geometry>
        <box size="0.04 0.116 0.144"/>
      </geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
