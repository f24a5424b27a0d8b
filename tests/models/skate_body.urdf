<?xml version="1.0"?>
<!-- Test model for velocity constraints: the sleigh body of skate.urdf alone (same inertial data),
     to be given a planar root joint: pin.buildModelFromXML(urdf, pin.JointModelPlanar()),
     q = (x, y, cos th, sin th), v = (u, w, th_dot) in the body frame; the knife-edge constraint is
     then the constant row w = 0. -->
<robot name="skate_body">
  <link name="sleigh">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00354166666667" ixy="0" ixz="0" iyy="0.00770833333333" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
