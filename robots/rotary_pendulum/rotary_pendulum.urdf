<?xml version="1.0" ?>
<robot name="rotary_pendulum">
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
  <link name="base">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.05"/>
      <geometry>
        <cylinder length="0.1" radius="0.03"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="arm1"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.0002" friction="0"/>
  </joint>
  <link name="arm1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0659 0 0"/>
      <mass value="0.059"/>
      <inertia ixx="1.062e-06" ixy="0" ixz="0" iyy="0.0001076" iyz="0" izz="0.0001076"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.0659 0 0"/>
      <geometry>
        <cylinder length="0.1318" radius="0.006"/>
      </geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="arm1"/>
    <child link="arm2"/>
    <origin rpy="0 0 0" xyz="0.1318 0 0.02"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.00017" friction="0"/>
  </joint>
  <link name="arm2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.04656 0 0"/>
      <mass value="0.03946"/>
      <inertia ixx="7.102800000000001e-07" ixy="0" ixz="0" iyy="3.0381e-05" iyz="0" izz="3.0381e-05"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.04656 0 0"/>
      <geometry>
        <cylinder length="0.09312" radius="0.006"/>
      </geometry>
      <material name="green"/>
    </visual>
  </link>
  <!-- pendulum pivot axis along arm 2 (its x axis); q3 = 0 upright, q3 > 0 tilts towards -y -->
  <joint name="joint3" type="continuous">
    <parent link="arm2"/>
    <child link="pendulum"/>
    <origin rpy="0 0 0" xyz="0.09312 0 0"/>
    <axis xyz="1 0 0"/>
    <dynamics damping="0.00027" friction="0"/>
  </joint>
  <link name="pendulum">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.245"/>
      <mass value="0.041"/>
      <inertia ixx="0.00099561" ixy="0" ixz="0" iyy="0.00099561" iyz="0" izz="5.125000000000001e-07"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.245"/>
      <geometry>
        <cylinder length="0.49" radius="0.005"/>
      </geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
