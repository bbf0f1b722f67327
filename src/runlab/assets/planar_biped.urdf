<?xml version="1.0"?>
<!--
  Planar ATRIAS-like biped of Secer & Cinar (Sec. V), as a kinematic tree.
  The motion plane is x-y (x forward, y up); every revolute joint turns about z.
  Each leg is a parallelogram (symmetric five-bar with coaxial hip motors): upper links
  A and B hang from the hip; the lower link on A's knee stays parallel to B and the lower
  link on B's knee stays parallel to A. The tree cuts the loop at the foot, where lower A
  ends (frame footN); runlab.biped.model closes it by the linear map q_tree = G q.
  Masses and lengths here are the paper's nominal values; runlab.biped.model overrides
  them from BipedParams at load time.
-->
<robot name="planar_biped">
  <link name="world"/>
  <link name="slider_x"/>
  <link name="slider_y"/>
  <link name="trunk">
    <inertial>
      <origin xyz="0 0.15 0"/>
      <mass value="60.0"/>
      <inertia ixx="4.5" iyy="4.5" izz="4.5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="base_x" type="prismatic">
    <parent link="world"/><child link="slider_x"/>
    <axis xyz="1 0 0"/><limit lower="-1e6" upper="1e6" effort="0" velocity="1e6"/>
  </joint>
  <joint name="base_y" type="prismatic">
    <parent link="slider_x"/><child link="slider_y"/>
    <axis xyz="0 1 0"/><limit lower="-1e6" upper="1e6" effort="0" velocity="1e6"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="slider_y"/><child link="trunk"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="0" velocity="1e6"/>
  </joint>
  <!-- leg 1 -->
  <link name="upper_a1">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lower_a1">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="foot1"/>
  <link name="upper_b1">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lower_b1">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="a1" type="revolute">
    <parent link="trunk"/><child link="upper_a1"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="1e4" velocity="1e6"/>
  </joint>
  <joint name="knee_a1" type="revolute">
    <parent link="upper_a1"/><child link="lower_a1"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="0" velocity="1e6"/>
  </joint>
  <joint name="foot1_fixed" type="fixed">
    <parent link="lower_a1"/><child link="foot1"/><origin xyz="0.5 0 0"/>
  </joint>
  <joint name="b1" type="revolute">
    <parent link="trunk"/><child link="upper_b1"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="1e4" velocity="1e6"/>
  </joint>
  <joint name="knee_b1" type="revolute">
    <parent link="upper_b1"/><child link="lower_b1"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="0" velocity="1e6"/>
  </joint>
  <!-- leg 2 -->
  <link name="upper_a2">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lower_a2">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="foot2"/>
  <link name="upper_b2">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lower_b2">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="a2" type="revolute">
    <parent link="trunk"/><child link="upper_a2"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="1e4" velocity="1e6"/>
  </joint>
  <joint name="knee_a2" type="revolute">
    <parent link="upper_a2"/><child link="lower_a2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="0" velocity="1e6"/>
  </joint>
  <joint name="foot2_fixed" type="fixed">
    <parent link="lower_a2"/><child link="foot2"/><origin xyz="0.5 0 0"/>
  </joint>
  <joint name="b2" type="revolute">
    <parent link="trunk"/><child link="upper_b2"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="1e4" velocity="1e6"/>
  </joint>
  <joint name="knee_b2" type="revolute">
    <parent link="upper_b2"/><child link="lower_b2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="0" velocity="1e6"/>
  </joint>
</robot>
