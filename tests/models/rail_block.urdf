<?xml version="1.0"?>
<!-- Test model for the generic core: a 2 kg block on a horizontal rail (prismatic joint along the
     world x axis, gravity -z is orthogonal to the motion), position limits [-0.5, 0.5] m.
     <dynamics damping="b" friction="mu">: Pinocchio parses them into model.damping [N s/m] and
     model.friction [N] (a Coulomb friction FORCE, not a coefficient: mu = mu_c * normal force).
     Tests set model.damping / model.friction explicitly when they need other values. -->
<robot name="rail_block">
  <link name="world"/>
  <joint name="rail" type="prismatic">
    <parent link="world"/>
    <child link="block"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="5"/>
    <dynamics damping="0.5" friction="1.0"/>
  </joint>
  <link name="block">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <!-- box 0.1 x 0.1 x 0.1 m -->
      <inertia ixx="0.00333333333333" ixy="0" ixz="0" iyy="0.00333333333333" iyz="0" izz="0.00333333333333"/>
    </inertial>
  </link>
</robot>
