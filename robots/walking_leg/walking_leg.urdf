<?xml version="1.0" ?>
<robot name="walking_leg">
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
  <link name="body">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="1.63315091"/>
      <inertia ixx="0.00578574" ixy="0" ixz="0" iyy="0.01938108" iyz="0" izz="0.02476124"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.42 0.2 0.05"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- the paper's body frame e0: forward, right, down -->
  <joint name="body_e0_joint" type="fixed">
    <parent link="body"/>
    <child link="body_e0"/>
    <origin rpy="3.141592653589793 0 0" xyz="0 0 0"/>
  </joint>
  <link name="body_e0"/>
  <!-- shoulder at X0 (e0 axes); frame 1 at q1 = 0: e11 = e03, e12 = e02, e13 = -e01 (eq. 13) -->
  <joint name="shoulder" type="revolute">
    <parent link="body_e0"/>
    <child link="link1"/>
    <origin rpy="0 -1.5707963267948966 0" xyz="0.19 0.1046 0.0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" lower="-6.283185307179586" upper="6.283185307179586" velocity="1000"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.015 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.015 0 0"/>
      <geometry>
        <cylinder length="0.03" radius="0.012"/>
      </geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="hip" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin rpy="0 0 0" xyz="0.03 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000" lower="-6.283185307179586" upper="6.283185307179586" velocity="1000"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.078707 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="3.024e-05" ixy="0" ixz="0" iyy="0.00041107" iyz="0" izz="0.00041193"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.08 0 0"/>
      <geometry>
        <cylinder length="0.16" radius="0.01"/>
      </geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="knee" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin rpy="0 0 0" xyz="0.16 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000" lower="-6.283185307179586" upper="6.283185307179586" velocity="1000"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin rpy="0 0 0" xyz="0.08928215 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="2.16e-06" ixy="0" ixz="0" iyy="0.00012024" iyz="0" izz="0.00012029"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.08 0 0"/>
      <geometry>
        <cylinder length="0.16" radius="0.008"/>
      </geometry>
      <material name="green"/>
    </visual>
  </link>
  <joint name="foot" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin rpy="0 0 0" xyz="0.16 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000" lower="-6.283185307179586" upper="6.283185307179586" velocity="1000"/>
    <dynamics damping="0.002" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin rpy="0 0 0" xyz="0.02 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="5.3e-07" ixy="0" ixz="0" iyy="5.7e-07" iyz="0" izz="8.4e-07"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.02 0 0"/>
      <geometry>
        <cylinder length="0.04" radius="0.006"/>
      </geometry>
      <material name="orange"/>
    </visual>
  </link>
  <!-- the foot's tip: the ground contact point (x4 = L4 e41) -->
  <joint name="foot_tip_joint" type="fixed">
    <parent link="link4"/>
    <child link="foot_tip"/>
    <origin rpy="0 0 0" xyz="0.04 0 0"/>
  </joint>
  <link name="foot_tip">
    <visual>
      <geometry>
        <sphere radius="0.01"/>
      </geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
