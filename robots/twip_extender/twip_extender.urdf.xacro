<?xml version="1.0"?>
<!--
  Two-wheeled vehicle with a two-link intermediate body and a prismatic extender carrying a payload:
  K. M. Goher and M. O. Tokhi, "A New Configuration of Two-Wheeled Inverted Pendulum: A
  Lagrangian-Based Mathematical Approach" (conference paper). Every symbol of its Table I (and of
  its energies, eqs. 5-20) is an argument; defaults are from K. M. Goher, "A two-wheeled machine
  with a handling mechanism in two different directions", Robotics and Biomimetics 3:17 (2016),
  Table 2, where they transfer, else stated choices (model card README.md, parameter table).

  Frames: x forward, y to the left, z up. The root is a planar joint (x, y, yaw phi) added by the
  loader on link "chassis" (the axle with the drive motors, kept level: it has no pitch freedom);
  its frame is on the ground under the axle centre. Every pitch angle is about +y, positive
  tilting forward (+x), as the paper's theta1, theta2 (x = ... + L sin theta, z = L cos theta).
  URDF joints: wheel_left_joint, wheel_right_joint (delta_L, delta_R, relative to the chassis),
  link1_joint (theta1: the chassis is level, so this is the absolute angle), link2_joint
  (theta2 - theta1, relative), payload_joint (Q, prismatic along link 2, stroke [Qmin, Qmax]).
-->
<robot name="twip_extender" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../common/macros.xacro"/>

  <!-- Table I lengths [m] -->
  <xacro:arg name="L1" default="0.14"/>    <!-- half length of link 1 (Goher 2016: chassis COM l) -->
  <xacro:arg name="L2l" default="0.1"/>    <!-- half length of the lower part of link 2 (chosen) -->
  <xacro:arg name="L2u" default="0.2"/>    <!-- half length of the upper part of link 2 (chosen) -->
  <xacro:arg name="La" default="0.2"/>     <!-- position of the linear actuator on link 2 (= 2 L2l) -->
  <xacro:arg name="H" default="0.4"/>      <!-- distance between the wheels (track, chosen) -->
  <!-- Table I masses [kg] -->
  <xacro:arg name="M1" default="3.1"/>     <!-- link 1 (Goher 2016: chassis m1) -->
  <xacro:arg name="Mm" default="0.3"/>     <!-- motor driving link 2 (chosen) -->
  <xacro:arg name="M2l" default="0.5"/>    <!-- lower part of link 2 (chosen) -->
  <xacro:arg name="Ma" default="0.4"/>     <!-- linear actuator body (chosen) -->
  <xacro:arg name="M2u" default="0.6"/>    <!-- upper part of link 2 (Goher 2016: moving mass m2) -->
  <xacro:arg name="M" default="0.5"/>      <!-- payload (chosen) -->
  <!-- wheels (eqs. 5-6) -->
  <xacro:arg name="MW" default="0.14"/>    <!-- each wheel [kg] (Goher 2016) -->
  <xacro:arg name="RW" default="0.05"/>    <!-- wheel radius [m] (Goher 2016) -->
  <xacro:arg name="JW" default="0.000175"/> <!-- wheel inertia about its axle [kg m^2] (Goher 2016) -->
  <xacro:arg name="wW" default="0.02"/>    <!-- wheel width [m] (chosen): its diametral inertia -->
  <!-- inertias about each part's own COM, pitch axis [kg m^2] (eqs. 7-12) -->
  <xacro:arg name="J1" default="0.068"/>   <!-- link 1 (Goher 2016: chassis J1) -->
  <xacro:arg name="Jm" default="0.0001"/>  <!-- motor (chosen) -->
  <xacro:arg name="J2l" default="0.001666666666666667"/> <!-- lower part of link 2: M2l (2 L2l)^2 / 12 -->
  <xacro:arg name="Ja" default="0.0001"/>  <!-- actuator body (chosen) -->
  <xacro:arg name="J2u" default="0.0093"/> <!-- upper part of link 2 (Goher 2016: moving mass J2) -->
  <xacro:arg name="JM" default="0.0005"/>  <!-- payload: solid sphere of 5 cm radius, 2/5 M r^2 -->
  <!-- chassis (the paper's M_c minus the wheels; it never enters the paper's energy) -->
  <xacro:arg name="Maxle" default="0.5"/>
  <!-- joint friction (eqs. 30-33): viscous cv [N m s/rad or N s/m], Coulomb cc [N m or N] -->
  <xacro:arg name="cv" default="0.1"/>
  <xacro:arg name="cc" default="0.02"/>
  <!-- where the wheel bearings' friction acts: "link1" (the default: on the wheel's rate relative to
       link 1, which carries the bearing and the motor; a force element, lagrangian_zoo.forces.
       RelativeJointFriction, so the URDF joints carry none) or "chassis" (eqs. 30-33 as printed: on the
       rate relative to the level chassis, which only the planar root holds) -->
  <xacro:arg name="bearings" default="link1"/>
  <!-- actuator stroke: Q in [Qmin, Qmax] [m] -->
  <xacro:arg name="Qmin" default="0.0"/>
  <xacro:arg name="Qmax" default="0.2"/>
  <!-- display radius of the links [m]; axial inertia of each part m r^2 / 2 -->
  <xacro:arg name="r_link" default="0.02"/>
  <!-- height of the disturbance point F_d on link 2 above its joint [m] -->
  <xacro:arg name="Ld" default="0.3"/>

  <xacro:property name="L1" value="$(arg L1)"/>
  <xacro:property name="L2l" value="$(arg L2l)"/>
  <xacro:property name="L2u" value="$(arg L2u)"/>
  <xacro:property name="RW" value="$(arg RW)"/>
  <xacro:property name="H" value="$(arg H)"/>
  <xacro:property name="r" value="$(arg r_link)"/>
  <xacro:property name="cv" value="$(arg cv)"/>
  <xacro:property name="cc" value="$(arg cc)"/>
  <xacro:property name="cw" value="${cv if '$(arg bearings)' == 'chassis' else 0}"/>
  <xacro:property name="ccw" value="${cc if '$(arg bearings)' == 'chassis' else 0}"/>

  <xacro:zoo_materials/>

  <link name="chassis">
    <xacro:inertial_cylinder m="$(arg Maxle)" r="0.01" h="${H}" axis="y" z="${RW}"/>
    <xacro:visual_cylinder r="0.01" h="${H}" axis="y" z="${RW}" material="grey"/>
  </link>

  <xacro:wheel_link name="wheel_left" m="$(arg MW)" r="${RW}" w="$(arg wW)" J="$(arg JW)"/>
  <xacro:wheel_link name="wheel_right" m="$(arg MW)" r="${RW}" w="$(arg wW)" J="$(arg JW)"/>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_left"/>
    <origin xyz="0 ${H/2} ${RW}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="${cw}" friction="${ccw}"/>
  </joint>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="chassis"/>
    <child link="wheel_right"/>
    <origin xyz="0 ${-H/2} ${RW}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="${cw}" friction="${ccw}"/>
  </joint>

  <!-- link 1 on the axle: theta1, no friction in the paper -->
  <joint name="link1_joint" type="revolute">
    <parent link="chassis"/>
    <child link="link1"/>
    <origin xyz="0 0 ${RW}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="${-pi}" upper="${pi}" effort="100" velocity="50"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link1">
    <xacro:inertial_rod m="$(arg M1)" J="$(arg J1)" ia="${$(arg M1)*r*r/2}" axis="z" z="${L1}"/>
    <xacro:visual_cylinder r="${r}" h="${2*L1}" axis="z" z="${L1}" material="blue"/>
  </link>

  <!-- the motor driving link 2, at the top of link 1 -->
  <joint name="motor_mount" type="fixed">
    <parent link="link1"/>
    <child link="motor"/>
    <origin xyz="0 0 ${2*L1}" rpy="0 0 0"/>
  </joint>
  <link name="motor">
    <xacro:inertial_rod m="$(arg Mm)" J="$(arg Jm)" ia="${$(arg Mm)*r*r/2}" axis="z"/>
    <xacro:visual_cylinder r="${1.5*r}" h="${3*r}" axis="y" material="dark"/>
  </link>

  <!-- link 2, lower part: theta2 - theta1 (relative), driven by the motor T_m -->
  <joint name="link2_joint" type="revolute">
    <parent link="link1"/>
    <child link="link2_lower"/>
    <origin xyz="0 0 ${2*L1}" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="${-pi}" upper="${pi}" effort="100" velocity="50"/>
    <dynamics damping="${cv}" friction="${cc}"/>
  </joint>
  <link name="link2_lower">
    <xacro:inertial_rod m="$(arg M2l)" J="$(arg J2l)" ia="${$(arg M2l)*r*r/2}" axis="z" z="${L2l}"/>
    <xacro:visual_cylinder r="${r}" h="${2*L2l}" axis="z" z="${L2l}" material="green"/>
  </link>

  <!-- the linear actuator's body, at La on link 2 -->
  <joint name="actuator_mount" type="fixed">
    <parent link="link2_lower"/>
    <child link="actuator"/>
    <origin xyz="0 0 $(arg La)" rpy="0 0 0"/>
  </joint>
  <link name="actuator">
    <xacro:inertial_rod m="$(arg Ma)" J="$(arg Ja)" ia="${$(arg Ma)*r*r/2}" axis="z"/>
    <xacro:visual_box a="${3*r}" b="${3*r}" c="${3*r}" material="dark"/>
  </link>

  <!-- where the disturbance force F_d acts: Ld along link 2 from its joint -->
  <joint name="disturbance_mount" type="fixed">
    <parent link="link2_lower"/>
    <child link="disturbance_point"/>
    <origin xyz="0 0 $(arg Ld)" rpy="0 0 0"/>
  </joint>
  <link name="disturbance_point"/>

  <!-- the upper part of link 2 slides along link 2: Q = 0 with its lower end at 2 L2l -->
  <joint name="payload_joint" type="prismatic">
    <parent link="link2_lower"/>
    <child link="link2_upper"/>
    <origin xyz="0 0 ${2*L2l}" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="$(arg Qmin)" upper="$(arg Qmax)" effort="200" velocity="2"/>
    <dynamics damping="${cv}" friction="${cc}"/>
  </joint>
  <link name="link2_upper">
    <xacro:inertial_rod m="$(arg M2u)" J="$(arg J2u)" ia="${$(arg M2u)*r*r/2}" axis="z" z="${L2u}"/>
    <xacro:visual_cylinder r="${0.7*r}" h="${2*L2u}" axis="z" z="${L2u}" material="orange"/>
  </link>

  <!-- payload at the top of the upper part: L_M(t) = 2 L2l + 2 L2u + Q from O2 -->
  <joint name="payload_mount" type="fixed">
    <parent link="link2_upper"/>
    <child link="payload"/>
    <origin xyz="0 0 ${2*L2u}" rpy="0 0 0"/>
  </joint>
  <link name="payload">
    <xacro:inertial_rod m="$(arg M)" J="$(arg JM)" ia="${$(arg JM)}" axis="z"/>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="red"/>
    </visual>
  </link>
</robot>
