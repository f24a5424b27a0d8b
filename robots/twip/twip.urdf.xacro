<?xml version="1.0"?>
<!--
  Two-wheeled self-balancing robot (twip) of E. Lew, "Modeling the Two-Wheeled Self-Balancing
  Robot" (slides, 2019). Defaults: NXTway-GS (Y. Yamamoto, "NXTway-GS (Self-Balancing Two-Wheeled
  Robot) Controller Design", 2008), SI units; see README.md for every source.
  Structure: a platform (base_link) that yaws but does not pitch, carried r above the floor z = 0 by a
  planar root joint (x, y, heading theta of base_footprint); two wheels on the axle (continuous joints about the platform's
  y axis, at y = +-d/2: d is the full track); the body (pendulum) pitching about the axle (joint
  `pitch`, alpha = 0 upright, alpha > 0 tilts it forward, towards the platform's +x).
  Rolling without slipping is not expressible in URDF: lagrangian_zoo/mechanisms/twip/model.py adds it.
  Generated URDF: twip.urdf (lagrangian-zoo urdf twip -o ...).
-->
<robot name="twip" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../common/macros.xacro"/>

  <xacro:arg name="r" default="0.04"/>        <!-- wheel radius [m], NXTway-GS R -->
  <xacro:arg name="d" default="0.14"/>        <!-- track: distance between the wheels' mid-planes [m], NXTway-GS W -->
  <xacro:arg name="w" default="0.02"/>        <!-- wheel width [m], chosen (display, diametral inertia) -->
  <xacro:arg name="Mw" default="0.03"/>       <!-- mass of each wheel [kg], NXTway-GS m -->
  <xacro:arg name="Iw" default="2.4e-05"/>    <!-- wheel inertia about its axle [kg m^2], NXTway-GS Jw = m R^2/2 -->
  <xacro:arg name="M" default="0.05"/>        <!-- platform (non-pitching axle carrier) mass [kg], chosen -->
  <xacro:arg name="Ip" default="8.166666666666668e-05"/>  <!-- platform yaw inertia [kg m^2], chosen: M d^2/12 -->
  <xacro:arg name="m" default="0.6"/>         <!-- body (pendulum) mass [kg], NXTway-GS M -->
  <xacro:arg name="l" default="0.072"/>       <!-- axle to body COM [m], NXTway-GS L = H/2 -->
  <xacro:arg name="IM" default="0.0010367999999999998"/>  <!-- body pitch inertia about its COM [kg m^2], NXTway-GS J_psi = M L^2/3 -->
  <xacro:arg name="Jyaw" default="0.0010600000000000002"/>  <!-- body yaw inertia about its COM [kg m^2], NXTway-GS J_phi = M (W^2 + D^2)/12 = 0.6 (0.14^2 + 0.04^2) / 12, written as the float the formula gives (1.06e-3) so that plain xacro equals the derived default -->
  <xacro:arg name="Jroll" default="0.0020167999999999996"/>  <!-- body roll inertia about its COM [kg m^2], chosen: box M (W^2 + H^2)/12 -->
  <xacro:arg name="H" default="0.144"/>       <!-- body height [m], NXTway-GS H (display) -->
  <xacro:arg name="D" default="0.04"/>        <!-- body depth [m], NXTway-GS D (display) -->
  <!--
    variant: "consistent" (every body with its full inertia), or "slides_yaw" (the slides' energies:
    no yaw inertia of the body and no diametral inertia of the wheels; violates the triangle
    inequality on purpose and is named so the loader accepts it; see README.md)
  -->
  <xacro:arg name="variant" default="consistent"/>
  <xacro:property name="variant" value="$(arg variant)"/>

  <xacro:property name="r" value="$(arg r)"/>
  <xacro:property name="d" value="$(arg d)"/>
  <xacro:property name="w" value="$(arg w)"/>
  <xacro:property name="M" value="$(arg M)"/>
  <xacro:property name="Ip" value="$(arg Ip)"/>
  <xacro:property name="H" value="$(arg H)"/>
  <xacro:property name="D" value="$(arg D)"/>
  <!-- wheel inertia about a diameter: a solid disc of radius r and width w -->
  <xacro:property name="Id" value="${$(arg Mw)*(3*r*r + w*w)/12}"/>

  <xacro:zoo_materials/>

  <!-- the planar root moves this frame on the floor (z = 0); the axle is r above it -->
  <link name="base_footprint"/>
  <joint name="axle_height" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 ${r}" rpy="0 0 0"/>
  </joint>

  <!-- platform: the axle carrier, COM on the axle midpoint; yaw inertia Ip, a thin rod along y (axial M (r/4)^2/2) -->
  <link name="base_link">
    <xacro:inertial_diag m="${M}" ixx="${Ip}" iyy="${M*r*r/32}" izz="${Ip}"/>
    <xacro:visual_cylinder r="${r/4}" h="${d}" axis="y" material="grey"/>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left"/>
    <origin xyz="0 ${d/2} 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_left">
    <xacro:if value="${variant == 'consistent'}"><xacro:inertial_diag m="$(arg Mw)" ixx="${Id}" iyy="$(arg Iw)" izz="${Id}"/></xacro:if>
    <xacro:if value="${variant == 'slides_yaw'}"><xacro:inertial_diag m="$(arg Mw)" ixx="0" iyy="$(arg Iw)" izz="0"/></xacro:if>
    <xacro:visual_cylinder r="${r}" h="${w}" axis="y" material="dark"/>
    <!-- a spoke on the outer face, so that the replay shows the wheel turning (display only) -->
    <xacro:visual_box a="${1.6*r}" b="0.002" c="${r/5}" y="${(w/2 + 0.001)}" material="red"/>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right"/>
    <origin xyz="0 ${-d/2} 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_right">
    <xacro:if value="${variant == 'consistent'}"><xacro:inertial_diag m="$(arg Mw)" ixx="${Id}" iyy="$(arg Iw)" izz="${Id}"/></xacro:if>
    <xacro:if value="${variant == 'slides_yaw'}"><xacro:inertial_diag m="$(arg Mw)" ixx="0" iyy="$(arg Iw)" izz="0"/></xacro:if>
    <xacro:visual_cylinder r="${r}" h="${w}" axis="y" material="dark"/>
    <!-- a spoke on the outer face, so that the replay shows the wheel turning (display only) -->
    <xacro:visual_box a="${1.6*r}" b="0.002" c="${r/5}" y="${-(w/2 + 0.001)}" material="red"/>
  </link>

  <!-- body: pitches about the axle; COM l above it when upright -->
  <joint name="pitch" type="continuous">
    <parent link="base_link"/>
    <child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="body">
    <xacro:if value="${variant == 'consistent'}"><xacro:inertial_diag m="$(arg m)" ixx="$(arg Jroll)" iyy="$(arg IM)" izz="$(arg Jyaw)" z="$(arg l)"/></xacro:if>
    <xacro:if value="${variant == 'slides_yaw'}"><xacro:inertial_diag m="$(arg m)" ixx="0" iyy="$(arg IM)" izz="0" z="$(arg l)"/></xacro:if>
    <xacro:visual_box a="${D}" b="${d - w - 0.004}" c="${H}" z="${H/2}" material="orange"/>
  </link>
</robot>
