<?xml version="1.0" ?>
<robot name="twip_extender">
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
  <link name="chassis">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.05"/>
      <mass value="0.5"/>
      <inertia ixx="0.0066791666666666675" ixy="0" ixz="0" iyy="2.5e-05" iyz="0" izz="0.0066791666666666675"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0.05"/>
      <geometry>
        <cylinder length="0.4" radius="0.01"/>
      </geometry>
      <material name="grey"/>
    </visual>
  </link>
  <link name="wheel_left">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="9.216666666666668e-05" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="9.216666666666668e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.02" radius="0.05"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="wheel_right">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="9.216666666666668e-05" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="9.216666666666668e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.02" radius="0.05"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_left"/>
    <origin rpy="0 0 0" xyz="0 0.2 0.05"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_right"/>
    <origin rpy="0 0 0" xyz="0 -0.2 0.05"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <!-- link 1 on the axle: theta1, no friction in the paper -->
  <joint name="link1_joint" type="revolute">
    <parent link="chassis"/>
    <child link="link1"/>
    <origin rpy="0 0 0" xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="50"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.14"/>
      <mass value="3.1"/>
      <inertia ixx="0.068" ixy="0" ixz="0" iyy="0.068" iyz="0" izz="0.0006200000000000001"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.14"/>
      <geometry>
        <cylinder length="0.28" radius="0.02"/>
      </geometry>
      <material name="blue"/>
    </visual>
  </link>
  <!-- the motor driving link 2, at the top of link 1 -->
  <joint name="motor_mount" type="fixed">
    <parent link="link1"/>
    <child link="motor"/>
    <origin rpy="0 0 0" xyz="0 0 0.28"/>
  </joint>
  <link name="motor">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="6e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.06" radius="0.03"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- link 2, lower part: theta2 - theta1 (relative), driven by the motor T_m -->
  <joint name="link2_joint" type="revolute">
    <parent link="link1"/>
    <child link="link2_lower"/>
    <origin rpy="0 0 0" xyz="0 0 0.28"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="50"/>
    <dynamics damping="0.1" friction="0.02"/>
  </joint>
  <link name="link2_lower">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.1"/>
      <mass value="0.5"/>
      <inertia ixx="0.001666666666666667" ixy="0" ixz="0" iyy="0.001666666666666667" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.1"/>
      <geometry>
        <cylinder length="0.2" radius="0.02"/>
      </geometry>
      <material name="green"/>
    </visual>
  </link>
  <!-- the linear actuator's body, at La on link 2 -->
  <joint name="actuator_mount" type="fixed">
    <parent link="link2_lower"/>
    <child link="actuator"/>
    <origin rpy="0 0 0" xyz="0 0 0.2"/>
  </joint>
  <link name="actuator">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="8e-05"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.06 0.06 0.06"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- where the disturbance force F_d acts: Ld along link 2 from its joint -->
  <joint name="disturbance_mount" type="fixed">
    <parent link="link2_lower"/>
    <child link="disturbance_point"/>
    <origin rpy="0 0 0" xyz="0 0 0.3"/>
  </joint>
  <link name="disturbance_point"/>
  <!-- the upper part of link 2 slides along link 2: Q = 0 with its lower end at 2 L2l -->
  <joint name="payload_joint" type="prismatic">
    <parent link="link2_lower"/>
    <child link="link2_upper"/>
    <origin rpy="0 0 0" xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit effort="200" lower="0.0" upper="0.2" velocity="2"/>
    <dynamics damping="0.1" friction="0.02"/>
  </joint>
  <link name="link2_upper">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.2"/>
      <mass value="0.6"/>
      <inertia ixx="0.0093" ixy="0" ixz="0" iyy="0.0093" iyz="0" izz="0.00012"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.2"/>
      <geometry>
        <cylinder length="0.4" radius="0.013999999999999999"/>
      </geometry>
      <material name="orange"/>
    </visual>
  </link>
  <!-- payload at the top of the upper part: L_M(t) = 2 L2l + 2 L2u + Q from O2 -->
  <joint name="payload_mount" type="fixed">
    <parent link="link2_upper"/>
    <child link="payload"/>
    <origin rpy="0 0 0" xyz="0 0 0.4"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <geometry>
        <sphere radius="0.05"/>
      </geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
