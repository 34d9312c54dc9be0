<?xml version="1.0"?>
<!--
  Mitsubishi Movemaster RV-M1, 5 DOF (waist, shoulder, elbow, wrist pitch, wrist roll).
  Geometry from selfteach's METHOD.md section 6: shoulder axis 300 mm above the base mounting
  surface, upper arm 250 mm, forearm 160 mm, wrist-pitch axis to hand flange 72 mm, no shoulder offset.
  Convention: zero pose = arm straight and horizontal along +x; the waist turns about +z; shoulder,
  elbow and wrist pitch turn about -y, so a positive angle raises the arm; the roll turns about the
  tool axis. tool0 sits at the hand flange with its z axis along the approach (tool) direction.
  Visual geometry is deliberately simple (cylinders and boxes) so that any URDF viewer renders it.
-->
<robot name="rvm1">
  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1.0"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.2 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.10"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="waist_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="10" velocity="2.0"/>
  </joint>

  <link name="waist_link">
    <visual>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.10 0.12 0.20"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="waist_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.300" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5235987755982988" upper="1.7453292519943295" effort="10" velocity="2.0"/>
  </joint>

  <link name="upper_arm_link">
    <visual>
      <origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.250"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.250 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.9198621771937625" upper="0.0" effort="10" velocity="2.0"/>
  </joint>

  <link name="forearm_link">
    <visual>
      <origin xyz="0.080 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.028" length="0.160"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_link"/>
    <origin xyz="0.160 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="5" velocity="2.0"/>
  </joint>

  <link name="wrist_link">
    <visual>
      <origin xyz="0.020 0 0" rpy="0 0 0"/>
      <geometry><box size="0.040 0.060 0.050"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_link"/>
    <child link="hand_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="5" velocity="2.0"/>
  </joint>

  <link name="hand_link">
    <visual>
      <origin xyz="0.056 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.032"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <!-- Hand flange: z along the tool axis (at the zero pose, +x of the world). -->
  <joint name="tool0_joint" type="fixed">
    <parent link="hand_link"/>
    <child link="tool0"/>
    <origin xyz="0.072 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <link name="tool0"/>
</robot>
