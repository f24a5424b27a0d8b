<?xml version="1.0"?>
<!--
  Passenger rail vehicle of "Rail Vehicle Modelling and Simulation using Lagrangian Method": a car
  body (1), front and rear bolsters (2, 3), front and rear bogie frames (4, 5) and four wheelsets
  (6, 7 under bogie 4; 8, 9 under bogie 5). Parameters: Manchester benchmark vehicle 1 (S. Iwnicki,
  "Manchester benchmarks for rail vehicle simulation", Vehicle System Dynamics 30(3-4), 1998); the
  bolsters, which the benchmark does not have, are chosen (model card). SI units.
  Track frame: x forward (direction of travel), y to the left, z up, origin on the track centre line
  at rail-head height, midway between the bogie centres. It moves with the vehicle at constant speed
  on straight track, so it is inertial. Every body has its own chain of joints from the track frame
  (absolute coordinates); the suspension is force elements between the frames <name>_a, <name>_b
  (lagrangian_zoo/mechanisms/rail_vehicle/model.py), not joints.
  Generated URDF: rail_vehicle.urdf (lagrangian-zoo urdf rail_vehicle -o ...).
-->
<robot name="rail_vehicle" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="rail_macros.xacro"/>

  <!-- Manchester benchmark vehicle 1 (see the model card for each source) -->
  <xacro:arg name="m_c" default="32000.0"/>        <!-- car body mass [kg] -->
  <xacro:arg name="Ixx_c" default="56800.0"/>      <!-- car body roll inertia [kg m^2] -->
  <xacro:arg name="Iyy_c" default="1970000.0"/>    <!-- car body pitch inertia [kg m^2] -->
  <xacro:arg name="Izz_c" default="1970000.0"/>    <!-- car body yaw inertia [kg m^2] -->
  <xacro:arg name="m_bf" default="2615.0"/>        <!-- bogie frame mass [kg] -->
  <xacro:arg name="Ixx_bf" default="1722.0"/>
  <xacro:arg name="Iyy_bf" default="1476.0"/>
  <xacro:arg name="Izz_bf" default="3067.0"/>
  <xacro:arg name="m_w" default="1813.0"/>         <!-- wheelset mass [kg] -->
  <xacro:arg name="Ixx_w" default="1120.0"/>
  <xacro:arg name="Iyy_w" default="112.0"/>
  <xacro:arg name="Izz_w" default="1120.0"/>
  <!-- chosen (not in the benchmark): bolster, a steel box beam 0.4 x 2.4 x 0.3 m of 600 kg -->
  <xacro:arg name="m_b" default="600.0"/>
  <xacro:arg name="Ixx_b" default="292.5"/>
  <xacro:arg name="Iyy_b" default="12.5"/>
  <xacro:arg name="Izz_b" default="296.0"/>
  <!-- geometry [m] -->
  <xacro:arg name="x_bogie" default="9.5"/>      <!-- bogie centre semi-spacing (x12 = x_bogie) -->
  <xacro:arg name="a" default="1.28"/>           <!-- bogie semi-wheelbase (x46) -->
  <xacro:arg name="b1" default="1.0"/>           <!-- lateral semi-spacing of the primary springs (tW) -->
  <xacro:arg name="tB" default="1.0"/>           <!-- lateral semi-spacing of the secondary springs -->
  <xacro:arg name="tC" default="0.8"/>           <!-- chosen: lateral semi-spacing of the side bearings -->
  <xacro:arg name="r0" default="0.46"/>          <!-- nominal rolling radius -->
  <xacro:arg name="l0" default="0.75"/>          <!-- half distance between the contact points -->
  <xacro:arg name="z_c" default="1.8"/>          <!-- car body centre of mass above rail -->
  <xacro:arg name="z_b" default="0.9"/>          <!-- chosen: bolster centre of mass above rail -->
  <xacro:arg name="z_bf" default="0.6"/>         <!-- bogie frame centre of mass above rail -->
  <xacro:arg name="z_sb" default="1.0"/>         <!-- chosen: side bearings above rail -->
  <xacro:arg name="z_sec" default="0.75"/>       <!-- chosen: secondary suspension above rail -->

  <xacro:property name="m_c" value="$(arg m_c)"/>
  <xacro:property name="Ixx_c" value="$(arg Ixx_c)"/>
  <xacro:property name="Iyy_c" value="$(arg Iyy_c)"/>
  <xacro:property name="Izz_c" value="$(arg Izz_c)"/>
  <xacro:property name="m_bf" value="$(arg m_bf)"/>
  <xacro:property name="Ixx_bf" value="$(arg Ixx_bf)"/>
  <xacro:property name="Iyy_bf" value="$(arg Iyy_bf)"/>
  <xacro:property name="Izz_bf" value="$(arg Izz_bf)"/>
  <xacro:property name="m_w" value="$(arg m_w)"/>
  <xacro:property name="Ixx_w" value="$(arg Ixx_w)"/>
  <xacro:property name="Iyy_w" value="$(arg Iyy_w)"/>
  <xacro:property name="Izz_w" value="$(arg Izz_w)"/>
  <xacro:property name="m_b" value="$(arg m_b)"/>
  <xacro:property name="Ixx_b" value="$(arg Ixx_b)"/>
  <xacro:property name="Iyy_b" value="$(arg Iyy_b)"/>
  <xacro:property name="Izz_b" value="$(arg Izz_b)"/>
  <xacro:property name="x_bogie" value="$(arg x_bogie)"/>
  <xacro:property name="a" value="$(arg a)"/>
  <xacro:property name="b1" value="$(arg b1)"/>
  <xacro:property name="tB" value="$(arg tB)"/>
  <xacro:property name="tC" value="$(arg tC)"/>
  <xacro:property name="r0" value="$(arg r0)"/>
  <xacro:property name="l0" value="$(arg l0)"/>
  <xacro:property name="z_c" value="$(arg z_c)"/>
  <xacro:property name="z_b" value="$(arg z_b)"/>
  <xacro:property name="z_bf" value="$(arg z_bf)"/>
  <xacro:property name="z_sb" value="$(arg z_sb)"/>
  <xacro:property name="z_sec" value="$(arg z_sec)"/>

  <xacro:zoo_materials/>

  <link name="track"/>

  <!-- 1: car body (y, z, yaw, pitch, roll); the visual is the shell, 2.6 m high above the floor -->
  <xacro:rv_dof_chain body="car_body" parent="track" dofs="y z yaw pitch roll" origin="0 0 ${z_c}">
    <content>
      <xacro:inertial_diag m="${m_c}" ixx="${Ixx_c}" iyy="${Iyy_c}" izz="${Izz_c}"/>
      <xacro:visual_box a="${2 * x_bogie + 5}" b="2.8" c="2.6" z="${z_sb + 1.4 - z_c}" material="red"/>
    </content>
  </xacro:rv_dof_chain>

  <!-- 2, 3: bolsters over bogies 4 (front, +x) and 5 (rear) -->
  <xacro:rv_bolster n="2" x="${x_bogie}" bogie="4"/>
  <xacro:rv_bolster n="3" x="${-x_bogie}" bogie="5"/>

  <!-- 4 (wheelsets 6, 7) and 5 (wheelsets 8, 9) -->
  <xacro:rv_bogie n="4" x="${x_bogie}" front="6" rear="7"/>
  <xacro:rv_bogie n="5" x="${-x_bogie}" front="8" rear="9"/>
</robot>
