<?xml version="1.0"?>
<!--
  Macros of the rail vehicle (robots/rail_vehicle/rail_vehicle.urdf.xacro). SI units.
  Every body hangs from the track frame on its own chain of 1-dof joints, in the order
  y (lateral), z (vertical), yaw (about z), pitch (about y), roll (about x) (those the body has):
  R = Rz(psi) Ry(phi) Rx(theta), the paper's z-y-x Euler sequence (its T = R^T, eqs. 4-8).
  Links between the joints of a chain are virtual (tiny mass and inertia, see rv_virtual_link).
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- A massless link would fail the inertia checks: 1 g and 1e-6 kg m^2, 2e-8 of the vehicle. -->
  <xacro:macro name="rv_virtual_link" params="name">
    <link name="${name}">
      <xacro:inertial_diag m="1e-3" ixx="1e-6" iyy="1e-6" izz="1e-6"/>
    </link>
  </xacro:macro>

  <!--
    The chain of body `body` from link `parent`: one joint per entry of `dofs` (a space-separated
    list of y z yaw pitch roll, in that order), the first at `origin` (the body's nominal centre of
    mass in the track frame), named <body>_<dof>. The last joint's child is the link `body`, whose
    inertial and visual come in the block.
  -->
  <xacro:macro name="rv_dof_chain" params="body parent dofs origin **content">
    <xacro:property name="d" value="${dofs.split()[0]}"/>
    <xacro:property name="rest" value="${' '.join(dofs.split()[1:])}"/>
    <xacro:property name="child" value="${body if rest == '' else body + '_' + d + '_link'}"/>
    <joint name="${body}_${d}" type="${'prismatic' if d in ('y', 'z') else 'revolute'}">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${origin}" rpy="0 0 0"/>
      <axis xyz="${'0 1 0' if d in ('y', 'pitch') else ('1 0 0' if d == 'roll' else '0 0 1')}"/>
      <limit lower="-1" upper="1" effort="1e9" velocity="100"/>
    </joint>
    <xacro:if value="${rest != ''}">
      <xacro:rv_virtual_link name="${child}"/>
      <xacro:rv_dof_chain body="${body}" parent="${child}" dofs="${rest}" origin="0 0 0">
        <content><xacro:insert_block name="content"/></content>
      </xacro:rv_dof_chain>
    </xacro:if>
    <xacro:unless value="${rest != ''}">
      <link name="${body}"><xacro:insert_block name="content"/></link>
    </xacro:unless>
  </xacro:macro>

  <!-- A fixed frame (a link without inertia, merged by Pinocchio into its parent body). -->
  <xacro:macro name="rv_frame" params="name parent xyz">
    <link name="${name}"/>
    <joint name="${name}_fixed" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>

  <!--
    Suspension element `name`: its two attachment frames <name>_a on body_a and <name>_b on body_b,
    at the same point of the track frame in the nominal (unloaded) position; xyz_a, xyz_b are that
    point relative to each body's centre of mass. The spring and damper between them are a
    lagrangian_zoo.forces.Bushing (mechanism module: stiffness and damping are not URDF).
  -->
  <xacro:macro name="rv_suspension" params="name body_a body_b xyz_a xyz_b">
    <xacro:rv_frame name="${name}_a" parent="${body_a}" xyz="${xyz_a}"/>
    <xacro:rv_frame name="${name}_b" parent="${body_b}" xyz="${xyz_b}"/>
  </xacro:macro>

  <!-- Wheelset `n` (y, z, yaw, roll; no spin) centred at x on the track, its two contact frames
       <name>_contact_L (left, +y) and _R at the nominal contact points on the rail heads. -->
  <xacro:macro name="rv_wheelset" params="n x">
    <xacro:rv_dof_chain body="wheelset${n}" parent="track" dofs="y z yaw roll" origin="${x} 0 ${r0}">
      <content>
        <xacro:inertial_diag m="${m_w}" ixx="${Ixx_w}" iyy="${Iyy_w}" izz="${Izz_w}"/>
        <xacro:visual_cylinder r="0.06" h="${2 * l0 + 0.2}" axis="y" material="grey"/>
        <xacro:visual_cylinder r="${r0}" h="0.12" axis="y" y="${l0}" material="dark"/>
        <xacro:visual_cylinder r="${r0}" h="0.12" axis="y" y="${-l0}" material="dark"/>
      </content>
    </xacro:rv_dof_chain>
    <xacro:rv_frame name="wheelset${n}_contact_L" parent="wheelset${n}" xyz="0 ${l0} ${-r0}"/>
    <xacro:rv_frame name="wheelset${n}_contact_R" parent="wheelset${n}" xyz="0 ${-l0} ${-r0}"/>
  </xacro:macro>

  <!--
    Bogie `n`: frame (y, z, yaw, pitch, roll) centred at x, height z_bf, and its two wheelsets
    `front` (at x + a) and `rear` (at x - a) with the eight primary suspension elements
    primary<wheelset>_<L|R> between frame and axlebox (axle height r0, lateral +-b1).
  -->
  <xacro:macro name="rv_bogie" params="n x front rear">
    <xacro:rv_dof_chain body="bogie${n}" parent="track" dofs="y z yaw pitch roll" origin="${x} 0 ${z_bf}">
      <content>
        <xacro:inertial_diag m="${m_bf}" ixx="${Ixx_bf}" iyy="${Iyy_bf}" izz="${Izz_bf}"/>
        <xacro:visual_box a="${2 * a + 0.6}" b="0.15" c="0.3" y="${b1}" material="blue"/>
        <xacro:visual_box a="${2 * a + 0.6}" b="0.15" c="0.3" y="${-b1}" material="blue"/>
        <xacro:visual_box a="0.3" b="${2 * b1}" c="0.25" material="blue"/>
      </content>
    </xacro:rv_dof_chain>
    <xacro:rv_wheelset n="${front}" x="${x + a}"/>
    <xacro:rv_wheelset n="${rear}" x="${x - a}"/>
    <xacro:rv_suspension name="primary${front}_L" body_a="bogie${n}" body_b="wheelset${front}"
                         xyz_a="${a} ${b1} ${r0 - z_bf}" xyz_b="0 ${b1} 0"/>
    <xacro:rv_suspension name="primary${front}_R" body_a="bogie${n}" body_b="wheelset${front}"
                         xyz_a="${a} ${-b1} ${r0 - z_bf}" xyz_b="0 ${-b1} 0"/>
    <xacro:rv_suspension name="primary${rear}_L" body_a="bogie${n}" body_b="wheelset${rear}"
                         xyz_a="${-a} ${b1} ${r0 - z_bf}" xyz_b="0 ${b1} 0"/>
    <xacro:rv_suspension name="primary${rear}_R" body_a="bogie${n}" body_b="wheelset${rear}"
                         xyz_a="${-a} ${-b1} ${r0 - z_bf}" xyz_b="0 ${-b1} 0"/>
  </xacro:macro>

  <!--
    Bolster `n` (y, z, roll) above bogie `bogie` at x: the side bearings cb<n>_<L|R> to the car body
    (lateral +-tC, height z_sb) and the secondary suspension sec<n>_<L|R> to the bogie frame
    (lateral +-tB, height z_sec).
  -->
  <xacro:macro name="rv_bolster" params="n x bogie">
    <xacro:rv_dof_chain body="bolster${n}" parent="track" dofs="y z roll" origin="${x} 0 ${z_b}">
      <content>
        <xacro:inertial_diag m="${m_b}" ixx="${Ixx_b}" iyy="${Iyy_b}" izz="${Izz_b}"/>
        <xacro:visual_box a="0.4" b="${2 * tB + 0.3}" c="0.3" material="orange"/>
      </content>
    </xacro:rv_dof_chain>
    <xacro:rv_suspension name="cb${n}_L" body_a="car_body" body_b="bolster${n}"
                         xyz_a="${x} ${tC} ${z_sb - z_c}" xyz_b="0 ${tC} ${z_sb - z_b}"/>
    <xacro:rv_suspension name="cb${n}_R" body_a="car_body" body_b="bolster${n}"
                         xyz_a="${x} ${-tC} ${z_sb - z_c}" xyz_b="0 ${-tC} ${z_sb - z_b}"/>
    <xacro:rv_suspension name="sec${n}_L" body_a="bolster${n}" body_b="bogie${bogie}"
                         xyz_a="0 ${tB} ${z_sec - z_b}" xyz_b="0 ${tB} ${z_sec - z_bf}"/>
    <xacro:rv_suspension name="sec${n}_R" body_a="bolster${n}" body_b="bogie${bogie}"
                         xyz_a="0 ${-tB} ${z_sec - z_b}" xyz_b="0 ${-tB} ${z_sec - z_bf}"/>
  </xacro:macro>
</robot>
