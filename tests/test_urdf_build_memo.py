"""urdf_build.build_urdf remembers its URDF per (xacro file, arguments): a remembered text must be
what xacro gives now, so an edit of the file or of a file it includes is seen at once."""
from lagrangian_zoo.urdf_build import build_urdf

MAIN = """<?xml version="1.0"?>
<robot name="memo" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="m" default="1.0"/>
  <xacro:include filename="part.xacro"/>
  <xacro:part name="a" mass="$(arg m)"/>
</robot>
"""
PART = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="part" params="name mass">
    <link name="${name}"><inertial><mass value="${mass}"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  </xacro:macro>
</robot>
"""


def test_remembered_text_follows_arguments_and_edits(tmp_path):
    main, part = tmp_path / "memo.urdf.xacro", tmp_path / "part.xacro"
    main.write_text(MAIN)
    part.write_text(PART)
    first = build_urdf(main, {"m": 2.0})
    assert '<mass value="2.0"/>' in first
    assert build_urdf(main, {"m": 2.0}) == first
    assert '<mass value="3.0"/>' in build_urdf(main, {"m": 3.0})        # other arguments, other text
    # an edit of the included file, same size (a clock tick may keep its mtime): seen at once
    part.write_text(PART.replace('ixx="1"', 'ixx="7"'))
    assert 'ixx="7"' in build_urdf(main, {"m": 2.0})
    main.write_text(MAIN.replace('name="a"', 'name="b"'))
    assert '<link name="b">' in build_urdf(main, {"m": 2.0})
