<?xml version="1.0"?>
<!--
  A redundant seven-joint arm: the Franka Emika Panda, kinematics only, built from Franka's published
  modified (Craig) Denavit-Hartenberg parameters (Franka Emika, "Robot and interface specifications",
  frankaemika.github.io/docs/control_parameters.html; T_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)):

      joint    a_{i-1} (m)   d_i (m)   α_{i-1} (rad)   limits (rad)
      joint1   0             0.333     0               [-2.8973, 2.8973]
      joint2   0             0         -π/2            [-1.7628, 1.7628]
      joint3   0             0.316     π/2             [-2.8973, 2.8973]
      joint4   0.0825        0         π/2             [-3.0718, -0.0698]
      joint5   -0.0825       0.384     -π/2            [-2.8973, 2.8973]
      joint6   0             0         π/2             [-0.0175, 3.7525]
      joint7   0.088         0         π/2             [-2.8973, 2.8973]
      flange   0             0.107     0               (fixed)

  Each joint i turns about the z axis of its own frame; its <origin> is the fixed part Rx(α) Tx(a) Tz(d)
  of its row, written as xyz = (a, -d sin α, d cos α) and rpy = (α, 0, 0); panda_link8 is the flange
  (no hand). The limits are Franka's own, velocity (rad/s) and effort (N m) too: 2.175 and 87 for
  joints 1-4, 2.61 and 12 for joints 5-7. Seven joints for a six-coordinate pose: every reachable pose
  has a one-parameter family of postures (the elbow swinging, roughly about the shoulder-wrist line),
  which the limits do not cut down to one: the teacher answers with the posture its solver's path from
  the ready posture ends on. Ready: [0, -π/4, 0, -3π/4, 0, π/2, π/4], the flange at (0.307, 0, 0.590) m
  with the tool pointing straight down. tests/tasks/test_panda.py checks this file's forward kinematics
  against the DH product, the ready pose and the limits.
-->
<robot name="panda">
  <link name="panda_link0"/>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link1"/>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link2"/>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link3"/>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link4"/>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link5"/>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link6"/>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link7"/>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8"/>
</robot>
