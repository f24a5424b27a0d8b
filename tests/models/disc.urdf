<?xml version="1.0"?>
<!-- Test model for rolling without slipping in 3D: a thin solid disc (to be given a free-flyer
     root), mass 1 kg, radius 0.1 m, axle along the body y axis: iyy = m r^2/2 = 5e-3,
     ixx = izz = m r^2/4 = 2.5e-3. -->
<robot name="disc">
  <link name="disc">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="2.5e-3" ixy="0" ixz="0" iyy="5e-3" iyz="0" izz="2.5e-3"/>
    </inertial>
  </link>
</robot>
