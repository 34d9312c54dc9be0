<?xml version="1.0"?>
<!--
  A planar three-link arm (selfteach's second arm, docs/METHOD.md §7): three revolute joints about +z,
  every link in the x-y plane. Links 300, 250 and 100 mm (shoulder to elbow, elbow to wrist, wrist to
  tool flange). Zero pose: the arm straight along +x. tool0 sits at the flange with its x axis along
  the last link, so the end effector's angle in the plane (its yaw) is θ1 + θ2 + θ3.
  The elbow bends one way only (θ2 in [-160°, 0°]), so a position with a fixed yaw has exactly one
  solution within the limits (the teacher's task.teacher.end_yaw rule).
-->
<robot name="planar3">
  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1.0"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.2 1.0"/></material>

  <link name="base_link">
    <visual>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="10" velocity="2.0"/>
  </joint>

  <link name="link1">
    <visual>
      <origin xyz="0.150 0 0" rpy="0 0 0"/>
      <geometry><box size="0.300 0.03 0.02"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.300 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="0.0" effort="10" velocity="2.0"/>
  </joint>

  <link name="link2">
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.250 0.025 0.02"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="wrist" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.250 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="5" velocity="2.0"/>
  </joint>

  <link name="link3">
    <visual>
      <origin xyz="0.050 0 0" rpy="0 0 0"/>
      <geometry><box size="0.100 0.02 0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <!-- Tool flange: x along the last link. -->
  <joint name="tool0_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool0"/>
    <origin xyz="0.100 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool0"/>
</robot>
