<?xml version="1.0"?>
<!--
  A six-joint arm: the Universal Robots UR5, kinematics only, built from its published Denavit-Hartenberg
  parameters (Universal Robots, "DH parameters for calculations of kinematics and dynamics",
  universal-robots.com support article; standard DH, T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)):

      joint          d (m)      a (m)     α (rad)
      shoulder_pan   0.089159   0         π/2
      shoulder_lift  0          -0.425    0
      elbow          0          -0.39225  0
      wrist_1        0.10915    0         π/2
      wrist_2        0.09465    0         -π/2
      wrist_3        0.0823     0         0

  Each joint i turns about the z axis of DH frame i-1; its <origin> is the fixed part Tz(d)Tx(a)Rx(α) of
  joint i-1 (identity for the first), and tool0 is DH frame 6 (the flange). The base frame is DH frame 0
  (not rotated by π about z as Universal Robots' own URDF is): tests/tasks/test_ur5.py checks this file's
  forward kinematics against the DH product.

  Joint limits leave one inverse-kinematics branch of the eight a UR5 pose has: the elbow bent one way
  only (θ3 in [0.15, π - 0.15] rad), the wrist one way only (θ5 in [-π + 0.15, -0.15] rad, away from the
  wrist singularity θ5 = 0), and the upper arm between upright and level in front (θ2 in [-90°, 0°]),
  which removes the shoulder's twin (the arm turned about and reaching back over the top, which the
  elbow and wrist signs alone leave: 22 of 300 random poses came back on it); the shoulder pan within
  ±90°, wrist_3 within ±180°, and wrist_1 within [-270°, 90°], centred on home's -90°: with the tool
  near pointing down θ2 + θ3 + θ4 stays near -90°, so wrist_1 within ±180° put its wrap-around inside
  the workspace (labels 98 mm apart at +3.04 and -2.81 rad: one wrist, two angles). Home: [0, -π/2,
  π/2, -π/2, -π/2, 0], the upper arm upright, the forearm level along -x and the tool pointing down.
  Measured by tests/tasks/test_ur5.py: 96.3 % of 1,000 random configurations within these limits come
  back from the teacher's full-pose IK (from home) as the same angles, 0.8 % as other angles that
  reach the pose too (the elbow folded within 0.3 rad of its limit, near its singularity), 2.9 % not
  solved from home (with wrist_1 within ±180°: 88.8 %, 0.9 %, 10.3 %).
-->
<robot name="ur5">
  <link name="base_link"/>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link"/>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="0" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link"/>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.15" upper="2.991592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link"/>
  <joint name="wrist_1" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="1.5707963267948966" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_1_link"/>
  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.991592653589793" upper="-0.15" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_2_link"/>
  <joint name="wrist_3" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_3_link"/>
  <joint name="flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
