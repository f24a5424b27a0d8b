<?xml version="1.0" ?>
<robot name="rail_vehicle">
  <!-- chosen: secondary suspension above rail -->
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
  <link name="track"/>
  <joint name="car_body_y" type="prismatic">
    <parent link="track"/>
    <child link="car_body_y_link"/>
    <origin rpy="0 0 0" xyz="0 0 1.8"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="car_body_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="car_body_z" type="prismatic">
    <parent link="car_body_y_link"/>
    <child link="car_body_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="car_body_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="car_body_yaw" type="revolute">
    <parent link="car_body_z_link"/>
    <child link="car_body_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="car_body_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="car_body_pitch" type="revolute">
    <parent link="car_body_yaw_link"/>
    <child link="car_body_pitch_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="car_body_pitch_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="car_body_roll" type="revolute">
    <parent link="car_body_pitch_link"/>
    <child link="car_body"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="car_body">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="32000.0"/>
      <inertia ixx="56800.0" ixy="0" ixz="0" iyy="1970000.0" iyz="0" izz="1970000.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.5999999999999999"/>
      <geometry>
        <box size="24.0 2.8 2.6"/>
      </geometry>
      <material name="red"/>
    </visual>
  </link>
  <joint name="bolster2_y" type="prismatic">
    <parent link="track"/>
    <child link="bolster2_y_link"/>
    <origin rpy="0 0 0" xyz="9.5 0 0.9"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bolster2_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bolster2_z" type="prismatic">
    <parent link="bolster2_y_link"/>
    <child link="bolster2_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bolster2_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bolster2_roll" type="revolute">
    <parent link="bolster2_z_link"/>
    <child link="bolster2"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bolster2">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="600.0"/>
      <inertia ixx="292.5" ixy="0" ixz="0" iyy="12.5" iyz="0" izz="296.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.4 2.3 0.3"/>
      </geometry>
      <material name="orange"/>
    </visual>
  </link>
  <link name="cb2_L_a"/>
  <joint name="cb2_L_a_fixed" type="fixed">
    <parent link="car_body"/>
    <child link="cb2_L_a"/>
    <origin rpy="0 0 0" xyz="9.5 0.8 -0.8"/>
  </joint>
  <link name="cb2_L_b"/>
  <joint name="cb2_L_b_fixed" type="fixed">
    <parent link="bolster2"/>
    <child link="cb2_L_b"/>
    <origin rpy="0 0 0" xyz="0 0.8 0.09999999999999998"/>
  </joint>
  <link name="cb2_R_a"/>
  <joint name="cb2_R_a_fixed" type="fixed">
    <parent link="car_body"/>
    <child link="cb2_R_a"/>
    <origin rpy="0 0 0" xyz="9.5 -0.8 -0.8"/>
  </joint>
  <link name="cb2_R_b"/>
  <joint name="cb2_R_b_fixed" type="fixed">
    <parent link="bolster2"/>
    <child link="cb2_R_b"/>
    <origin rpy="0 0 0" xyz="0 -0.8 0.09999999999999998"/>
  </joint>
  <link name="sec2_L_a"/>
  <joint name="sec2_L_a_fixed" type="fixed">
    <parent link="bolster2"/>
    <child link="sec2_L_a"/>
    <origin rpy="0 0 0" xyz="0 1.0 -0.15000000000000002"/>
  </joint>
  <link name="sec2_L_b"/>
  <joint name="sec2_L_b_fixed" type="fixed">
    <parent link="bogie4"/>
    <child link="sec2_L_b"/>
    <origin rpy="0 0 0" xyz="0 1.0 0.15000000000000002"/>
  </joint>
  <link name="sec2_R_a"/>
  <joint name="sec2_R_a_fixed" type="fixed">
    <parent link="bolster2"/>
    <child link="sec2_R_a"/>
    <origin rpy="0 0 0" xyz="0 -1.0 -0.15000000000000002"/>
  </joint>
  <link name="sec2_R_b"/>
  <joint name="sec2_R_b_fixed" type="fixed">
    <parent link="bogie4"/>
    <child link="sec2_R_b"/>
    <origin rpy="0 0 0" xyz="0 -1.0 0.15000000000000002"/>
  </joint>
  <joint name="bolster3_y" type="prismatic">
    <parent link="track"/>
    <child link="bolster3_y_link"/>
    <origin rpy="0 0 0" xyz="-9.5 0 0.9"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bolster3_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bolster3_z" type="prismatic">
    <parent link="bolster3_y_link"/>
    <child link="bolster3_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bolster3_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bolster3_roll" type="revolute">
    <parent link="bolster3_z_link"/>
    <child link="bolster3"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bolster3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="600.0"/>
      <inertia ixx="292.5" ixy="0" ixz="0" iyy="12.5" iyz="0" izz="296.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.4 2.3 0.3"/>
      </geometry>
      <material name="orange"/>
    </visual>
  </link>
  <link name="cb3_L_a"/>
  <joint name="cb3_L_a_fixed" type="fixed">
    <parent link="car_body"/>
    <child link="cb3_L_a"/>
    <origin rpy="0 0 0" xyz="-9.5 0.8 -0.8"/>
  </joint>
  <link name="cb3_L_b"/>
  <joint name="cb3_L_b_fixed" type="fixed">
    <parent link="bolster3"/>
    <child link="cb3_L_b"/>
    <origin rpy="0 0 0" xyz="0 0.8 0.09999999999999998"/>
  </joint>
  <link name="cb3_R_a"/>
  <joint name="cb3_R_a_fixed" type="fixed">
    <parent link="car_body"/>
    <child link="cb3_R_a"/>
    <origin rpy="0 0 0" xyz="-9.5 -0.8 -0.8"/>
  </joint>
  <link name="cb3_R_b"/>
  <joint name="cb3_R_b_fixed" type="fixed">
    <parent link="bolster3"/>
    <child link="cb3_R_b"/>
    <origin rpy="0 0 0" xyz="0 -0.8 0.09999999999999998"/>
  </joint>
  <link name="sec3_L_a"/>
  <joint name="sec3_L_a_fixed" type="fixed">
    <parent link="bolster3"/>
    <child link="sec3_L_a"/>
    <origin rpy="0 0 0" xyz="0 1.0 -0.15000000000000002"/>
  </joint>
  <link name="sec3_L_b"/>
  <joint name="sec3_L_b_fixed" type="fixed">
    <parent link="bogie5"/>
    <child link="sec3_L_b"/>
    <origin rpy="0 0 0" xyz="0 1.0 0.15000000000000002"/>
  </joint>
  <link name="sec3_R_a"/>
  <joint name="sec3_R_a_fixed" type="fixed">
    <parent link="bolster3"/>
    <child link="sec3_R_a"/>
    <origin rpy="0 0 0" xyz="0 -1.0 -0.15000000000000002"/>
  </joint>
  <link name="sec3_R_b"/>
  <joint name="sec3_R_b_fixed" type="fixed">
    <parent link="bogie5"/>
    <child link="sec3_R_b"/>
    <origin rpy="0 0 0" xyz="0 -1.0 0.15000000000000002"/>
  </joint>
  <joint name="bogie4_y" type="prismatic">
    <parent link="track"/>
    <child link="bogie4_y_link"/>
    <origin rpy="0 0 0" xyz="9.5 0 0.6"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie4_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie4_z" type="prismatic">
    <parent link="bogie4_y_link"/>
    <child link="bogie4_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie4_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie4_yaw" type="revolute">
    <parent link="bogie4_z_link"/>
    <child link="bogie4_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie4_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie4_pitch" type="revolute">
    <parent link="bogie4_yaw_link"/>
    <child link="bogie4_pitch_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie4_pitch_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie4_roll" type="revolute">
    <parent link="bogie4_pitch_link"/>
    <child link="bogie4"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie4">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="2615.0"/>
      <inertia ixx="1722.0" ixy="0" ixz="0" iyy="1476.0" iyz="0" izz="3067.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 1.0 0"/>
      <geometry>
        <box size="3.16 0.15 0.3"/>
      </geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 -1.0 0"/>
      <geometry>
        <box size="3.16 0.15 0.3"/>
      </geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.3 2.0 0.25"/>
      </geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="wheelset6_y" type="prismatic">
    <parent link="track"/>
    <child link="wheelset6_y_link"/>
    <origin rpy="0 0 0" xyz="10.78 0 0.46"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset6_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset6_z" type="prismatic">
    <parent link="wheelset6_y_link"/>
    <child link="wheelset6_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset6_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset6_yaw" type="revolute">
    <parent link="wheelset6_z_link"/>
    <child link="wheelset6_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset6_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset6_roll" type="revolute">
    <parent link="wheelset6_yaw_link"/>
    <child link="wheelset6"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset6">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="1813.0"/>
      <inertia ixx="1120.0" ixy="0" ixz="0" iyy="112.0" iyz="0" izz="1120.0"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="1.7" radius="0.06"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 -0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="wheelset6_contact_L"/>
  <joint name="wheelset6_contact_L_fixed" type="fixed">
    <parent link="wheelset6"/>
    <child link="wheelset6_contact_L"/>
    <origin rpy="0 0 0" xyz="0 0.75 -0.46"/>
  </joint>
  <link name="wheelset6_contact_R"/>
  <joint name="wheelset6_contact_R_fixed" type="fixed">
    <parent link="wheelset6"/>
    <child link="wheelset6_contact_R"/>
    <origin rpy="0 0 0" xyz="0 -0.75 -0.46"/>
  </joint>
  <joint name="wheelset7_y" type="prismatic">
    <parent link="track"/>
    <child link="wheelset7_y_link"/>
    <origin rpy="0 0 0" xyz="8.22 0 0.46"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset7_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset7_z" type="prismatic">
    <parent link="wheelset7_y_link"/>
    <child link="wheelset7_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset7_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset7_yaw" type="revolute">
    <parent link="wheelset7_z_link"/>
    <child link="wheelset7_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset7_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset7_roll" type="revolute">
    <parent link="wheelset7_yaw_link"/>
    <child link="wheelset7"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset7">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="1813.0"/>
      <inertia ixx="1120.0" ixy="0" ixz="0" iyy="112.0" iyz="0" izz="1120.0"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="1.7" radius="0.06"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 -0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="wheelset7_contact_L"/>
  <joint name="wheelset7_contact_L_fixed" type="fixed">
    <parent link="wheelset7"/>
    <child link="wheelset7_contact_L"/>
    <origin rpy="0 0 0" xyz="0 0.75 -0.46"/>
  </joint>
  <link name="wheelset7_contact_R"/>
  <joint name="wheelset7_contact_R_fixed" type="fixed">
    <parent link="wheelset7"/>
    <child link="wheelset7_contact_R"/>
    <origin rpy="0 0 0" xyz="0 -0.75 -0.46"/>
  </joint>
  <link name="primary6_L_a"/>
  <joint name="primary6_L_a_fixed" type="fixed">
    <parent link="bogie4"/>
    <child link="primary6_L_a"/>
    <origin rpy="0 0 0" xyz="1.28 1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary6_L_b"/>
  <joint name="primary6_L_b_fixed" type="fixed">
    <parent link="wheelset6"/>
    <child link="primary6_L_b"/>
    <origin rpy="0 0 0" xyz="0 1.0 0"/>
  </joint>
  <link name="primary6_R_a"/>
  <joint name="primary6_R_a_fixed" type="fixed">
    <parent link="bogie4"/>
    <child link="primary6_R_a"/>
    <origin rpy="0 0 0" xyz="1.28 -1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary6_R_b"/>
  <joint name="primary6_R_b_fixed" type="fixed">
    <parent link="wheelset6"/>
    <child link="primary6_R_b"/>
    <origin rpy="0 0 0" xyz="0 -1.0 0"/>
  </joint>
  <link name="primary7_L_a"/>
  <joint name="primary7_L_a_fixed" type="fixed">
    <parent link="bogie4"/>
    <child link="primary7_L_a"/>
    <origin rpy="0 0 0" xyz="-1.28 1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary7_L_b"/>
  <joint name="primary7_L_b_fixed" type="fixed">
    <parent link="wheelset7"/>
    <child link="primary7_L_b"/>
    <origin rpy="0 0 0" xyz="0 1.0 0"/>
  </joint>
  <link name="primary7_R_a"/>
  <joint name="primary7_R_a_fixed" type="fixed">
    <parent link="bogie4"/>
    <child link="primary7_R_a"/>
    <origin rpy="0 0 0" xyz="-1.28 -1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary7_R_b"/>
  <joint name="primary7_R_b_fixed" type="fixed">
    <parent link="wheelset7"/>
    <child link="primary7_R_b"/>
    <origin rpy="0 0 0" xyz="0 -1.0 0"/>
  </joint>
  <joint name="bogie5_y" type="prismatic">
    <parent link="track"/>
    <child link="bogie5_y_link"/>
    <origin rpy="0 0 0" xyz="-9.5 0 0.6"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie5_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie5_z" type="prismatic">
    <parent link="bogie5_y_link"/>
    <child link="bogie5_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie5_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie5_yaw" type="revolute">
    <parent link="bogie5_z_link"/>
    <child link="bogie5_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie5_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie5_pitch" type="revolute">
    <parent link="bogie5_yaw_link"/>
    <child link="bogie5_pitch_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie5_pitch_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="bogie5_roll" type="revolute">
    <parent link="bogie5_pitch_link"/>
    <child link="bogie5"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="bogie5">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="2615.0"/>
      <inertia ixx="1722.0" ixy="0" ixz="0" iyy="1476.0" iyz="0" izz="3067.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 1.0 0"/>
      <geometry>
        <box size="3.16 0.15 0.3"/>
      </geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 -1.0 0"/>
      <geometry>
        <box size="3.16 0.15 0.3"/>
      </geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <box size="0.3 2.0 0.25"/>
      </geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="wheelset8_y" type="prismatic">
    <parent link="track"/>
    <child link="wheelset8_y_link"/>
    <origin rpy="0 0 0" xyz="-8.22 0 0.46"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset8_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset8_z" type="prismatic">
    <parent link="wheelset8_y_link"/>
    <child link="wheelset8_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset8_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset8_yaw" type="revolute">
    <parent link="wheelset8_z_link"/>
    <child link="wheelset8_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset8_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset8_roll" type="revolute">
    <parent link="wheelset8_yaw_link"/>
    <child link="wheelset8"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset8">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="1813.0"/>
      <inertia ixx="1120.0" ixy="0" ixz="0" iyy="112.0" iyz="0" izz="1120.0"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="1.7" radius="0.06"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 -0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="wheelset8_contact_L"/>
  <joint name="wheelset8_contact_L_fixed" type="fixed">
    <parent link="wheelset8"/>
    <child link="wheelset8_contact_L"/>
    <origin rpy="0 0 0" xyz="0 0.75 -0.46"/>
  </joint>
  <link name="wheelset8_contact_R"/>
  <joint name="wheelset8_contact_R_fixed" type="fixed">
    <parent link="wheelset8"/>
    <child link="wheelset8_contact_R"/>
    <origin rpy="0 0 0" xyz="0 -0.75 -0.46"/>
  </joint>
  <joint name="wheelset9_y" type="prismatic">
    <parent link="track"/>
    <child link="wheelset9_y_link"/>
    <origin rpy="0 0 0" xyz="-10.78 0 0.46"/>
    <axis xyz="0 1 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset9_y_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset9_z" type="prismatic">
    <parent link="wheelset9_y_link"/>
    <child link="wheelset9_z_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset9_z_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset9_yaw" type="revolute">
    <parent link="wheelset9_z_link"/>
    <child link="wheelset9_yaw_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset9_yaw_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="wheelset9_roll" type="revolute">
    <parent link="wheelset9_yaw_link"/>
    <child link="wheelset9"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1e9" lower="-1" upper="1" velocity="100"/>
  </joint>
  <link name="wheelset9">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="1813.0"/>
      <inertia ixx="1120.0" ixy="0" ixz="0" iyy="112.0" iyz="0" izz="1120.0"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="1.7" radius="0.06"/>
      </geometry>
      <material name="grey"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 -0.75 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.46"/>
      </geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="wheelset9_contact_L"/>
  <joint name="wheelset9_contact_L_fixed" type="fixed">
    <parent link="wheelset9"/>
    <child link="wheelset9_contact_L"/>
    <origin rpy="0 0 0" xyz="0 0.75 -0.46"/>
  </joint>
  <link name="wheelset9_contact_R"/>
  <joint name="wheelset9_contact_R_fixed" type="fixed">
    <parent link="wheelset9"/>
    <child link="wheelset9_contact_R"/>
    <origin rpy="0 0 0" xyz="0 -0.75 -0.46"/>
  </joint>
  <link name="primary8_L_a"/>
  <joint name="primary8_L_a_fixed" type="fixed">
    <parent link="bogie5"/>
    <child link="primary8_L_a"/>
    <origin rpy="0 0 0" xyz="1.28 1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary8_L_b"/>
  <joint name="primary8_L_b_fixed" type="fixed">
    <parent link="wheelset8"/>
    <child link="primary8_L_b"/>
    <origin rpy="0 0 0" xyz="0 1.0 0"/>
  </joint>
  <link name="primary8_R_a"/>
  <joint name="primary8_R_a_fixed" type="fixed">
    <parent link="bogie5"/>
    <child link="primary8_R_a"/>
    <origin rpy="0 0 0" xyz="1.28 -1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary8_R_b"/>
  <joint name="primary8_R_b_fixed" type="fixed">
    <parent link="wheelset8"/>
    <child link="primary8_R_b"/>
    <origin rpy="0 0 0" xyz="0 -1.0 0"/>
  </joint>
  <link name="primary9_L_a"/>
  <joint name="primary9_L_a_fixed" type="fixed">
    <parent link="bogie5"/>
    <child link="primary9_L_a"/>
    <origin rpy="0 0 0" xyz="-1.28 1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary9_L_b"/>
  <joint name="primary9_L_b_fixed" type="fixed">
    <parent link="wheelset9"/>
    <child link="primary9_L_b"/>
    <origin rpy="0 0 0" xyz="0 1.0 0"/>
  </joint>
  <link name="primary9_R_a"/>
  <joint name="primary9_R_a_fixed" type="fixed">
    <parent link="bogie5"/>
    <child link="primary9_R_a"/>
    <origin rpy="0 0 0" xyz="-1.28 -1.0 -0.13999999999999996"/>
  </joint>
  <link name="primary9_R_b"/>
  <joint name="primary9_R_b_fixed" type="fixed">
    <parent link="wheelset9"/>
    <child link="primary9_R_b"/>
    <origin rpy="0 0 0" xyz="0 -1.0 0"/>
  </joint>
</robot>
