<?xml version="1.0"?>
<!--
  Barrett WAM 7-DOF arm with a BH8-280 BarrettHand, written for ompl_grasp from the public
  figures in shared/facts/robot-facts.md (Barrett's DH table, joint limits, BarrettHand
  dimensions). Not derived from any existing WAM/BarrettHand model.

  Conventions
  - Units: m, rad, rad/s. Every revolute joint turns about its local z axis (arm) or the axis
    given (hand).
  - The arm chain reproduces the standard DH forward kinematics exactly, with the J1/J2 axes
    0.346 m above the mounting surface (tests/state_spaces compare both at random configurations).
  - Velocity limits: the faster published set (1.571, 1.047, 2.094, 2.094, 4.189, 4.189, 1.047) rad/s
    (the other published set is the conservative (0.75, 0.75, 2.0, 2.0, 2.5, 2.5, 2.5));
    ompl_grasp time-parameterises paths with these values.
  - Hand: F1/F2 spread (bh_j11 / bh_j21, mirrored, bh_j21 mimics bh_j11), proximal joints
    bh_jk2 (-0.8..2.44 rad), distal joints bh_jk3 (-0.27..0.84 rad) coupled to the proximal
    (distal = proximal / 3, 0.81 rad at full close). At 0 the fingers are straight (the open hand the
    arm travels with); below 0 they open outward, as the real hand's fingers open toward flat, for
    objects wider than the straight fingers' 81 mm gap (the hand description's max_opening). The facts also mention a fixed ~42 deg distal
    bend; modelled as an open-hand offset it leaves the open fingertips only ~34 mm apart, so no
    object of the bundled scenes (cans 60 mm) could enter the hand and every straight approach would
    end in a fingertip-only, non-force-closure grasp. We therefore keep the open fingers straight and
    read the facts' distal range (0..48 deg) as the joint value; see docs/ROBOT.md. The hand closing
    simulation (TorqueSwitch breakaway) drives the distal joints independently; <mimic> states the
    free-space coupling.
  - grasp_frame: the grasp centre point (GCP) 0.18 m past the wrist centre on the flange z axis;
    +z = approach direction (out of the palm), +x = direction in which F1/F2 close toward F3 at
    spread 0.
  - Collision geometry: primitives only (cylinders, spheres, boxes; URDF has no capsule), sized
    to the real links.
-->
<robot name="wam7_bh280">
  <material name="wam_grey"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="wam_dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="bh_black"><color rgba="0.12 0.12 0.12 1"/></material>

  <!-- ============================ arm ============================ -->
  <link name="wam_base">
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.1" length="0.2"/></geometry><material name="wam_dark"/></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.1" length="0.2"/></geometry></collision>
  </link>

  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/><child link="wam_link1"/>
    <origin xyz="0 0 0.346" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="1.571" effort="60"/>
  </joint>
  <!-- shoulder housing: J2 axis is link1's y axis -->
  <link name="wam_link1">
    <visual><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.09" length="0.2"/></geometry><material name="wam_grey"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.09" length="0.2"/></geometry></collision>
  </link>

  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/><child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="1.047" effort="60"/>
  </joint>
  <link name="wam_link2">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.08"/></geometry><material name="wam_grey"/></visual>
  </link>

  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/><child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.094" effort="45"/>
  </joint>
  <!-- upper arm: along link3 z from the shoulder to the elbow (0.045, 0, 0.55) -->
  <link name="wam_link3">
    <visual><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.048" length="0.4"/></geometry><material name="wam_grey"/></visual>
    <collision><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.048" length="0.4"/></geometry></collision>
  </link>

  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/><child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" velocity="2.094" effort="30"/>
  </joint>
  <!-- elbow housing (about the J4 axis) and forearm (along link4 -y to the wrist centre) -->
  <link name="wam_link4">
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.065" length="0.13"/></geometry><material name="wam_grey"/></visual>
    <visual><origin xyz="-0.045 -0.14 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.2"/></geometry><material name="wam_grey"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.065" length="0.13"/></geometry></collision>
    <collision><origin xyz="-0.045 -0.14 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision>
  </link>

  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/><child link="wam_link5"/>
    <origin xyz="-0.045 -0.3 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" velocity="4.189" effort="10"/>
  </joint>
  <!-- wrist: spherical wrist centre at the origin of links 5, 6, 7 -->
  <link name="wam_link5">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.055"/></geometry><material name="wam_dark"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.055"/></geometry></collision>
  </link>

  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/><child link="wam_link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" velocity="4.189" effort="10"/>
  </joint>
  <link name="wam_link6"/>

  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/><child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" velocity="1.047" effort="5"/>
  </joint>
  <!-- wrist output to the flange, 0.06 m past the wrist centre -->
  <link name="wam_link7">
    <visual><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.045" length="0.05"/></geometry><material name="wam_dark"/></visual>
    <collision><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.045" length="0.05"/></geometry></collision>
  </link>

  <joint name="wam_flange_joint" type="fixed">
    <parent link="wam_link7"/><child link="wam_flange"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="wam_flange"/>

  <!-- ============================ hand ============================ -->
  <!-- hand mount: its yaw about the flange z axis is set at load time (RobotModelOptions::handYaw) -->
  <joint name="bh_mount_joint" type="fixed">
    <parent link="wam_flange"/><child link="bh_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- palm: cylinder of diameter 0.089 m and height 0.08 m; palm surface 0.08 m past the flange
       (0.14 m past the wrist centre) -->
  <link name="bh_palm">
    <visual><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.0445" length="0.08"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.0445" length="0.08"/></geometry></collision>
  </link>

  <joint name="grasp_frame_joint" type="fixed">
    <parent link="bh_palm"/><child link="grasp_frame"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="grasp_frame"/>

  <!-- Finger bases: spread pivots Aw = 0.025 m from the palm centre (F1 at +y, F2 at -y, F3 at
       the centre line), knuckle A1 = 0.05 m from the pivot along the base x axis, flexion axes
       0.075 m past the flange. At spread 0 F1/F2 sit at -x and close toward +x, F3 sits at +x. -->
  <joint name="bh_j11" type="revolute">
    <parent link="bh_palm"/><child link="bh_f1_base"/>
    <origin xyz="0 0.025 0.075" rpy="0 0 3.141592653589793"/><axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592653589793" velocity="1.0" effort="5"/>
  </joint>
  <link name="bh_f1_base">
    <visual><origin xyz="0.025 0 -0.005"/><geometry><box size="0.05 0.022 0.02"/></geometry><material name="bh_black"/></visual>
  </link>
  <joint name="bh_j21" type="revolute">
    <parent link="bh_palm"/><child link="bh_f2_base"/>
    <origin xyz="0 -0.025 0.075" rpy="0 0 3.141592653589793"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="3.141592653589793" velocity="1.0" effort="5"/>
    <mimic joint="bh_j11" multiplier="1" offset="0"/>
  </joint>
  <link name="bh_f2_base">
    <visual><origin xyz="0.025 0 -0.005"/><geometry><box size="0.05 0.022 0.02"/></geometry><material name="bh_black"/></visual>
  </link>
  <joint name="bh_f3_base_joint" type="fixed">
    <parent link="bh_palm"/><child link="bh_f3_base"/>
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
  </joint>
  <link name="bh_f3_base">
    <visual><origin xyz="0.025 0 -0.005"/><geometry><box size="0.05 0.022 0.02"/></geometry><material name="bh_black"/></visual>
  </link>

  <!-- Proximal links: A2 = 0.07 m, pad 0.0095 m either side of the link line, width 0.021 m.
       Closing turns the finger about -y of its base: the tip moves toward the palm centre. -->
  <joint name="bh_j12" type="revolute">
    <parent link="bh_f1_base"/><child link="bh_f1_prox"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.8" upper="2.44" velocity="1.5" effort="5"/>
  </joint>
  <link name="bh_f1_prox">
    <visual><origin xyz="0 0 0.035"/><geometry><box size="0.019 0.021 0.07"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.035"/><geometry><box size="0.019 0.021 0.07"/></geometry></collision>
  </link>
  <joint name="bh_j22" type="revolute">
    <parent link="bh_f2_base"/><child link="bh_f2_prox"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.8" upper="2.44" velocity="1.5" effort="5"/>
  </joint>
  <link name="bh_f2_prox">
    <visual><origin xyz="0 0 0.035"/><geometry><box size="0.019 0.021 0.07"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.035"/><geometry><box size="0.019 0.021 0.07"/></geometry></collision>
  </link>
  <joint name="bh_j32" type="revolute">
    <parent link="bh_f3_base"/><child link="bh_f3_prox"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.8" upper="2.44" velocity="1.5" effort="5"/>
  </joint>
  <link name="bh_f3_prox">
    <visual><origin xyz="0 0 0.035"/><geometry><box size="0.019 0.021 0.07"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.035"/><geometry><box size="0.019 0.021 0.07"/></geometry></collision>
  </link>

  <!-- Distal links: A3 = 0.05 m, coupled 1/3 to the proximal (see the header on the 42 deg bend). -->
  <joint name="bh_j13" type="revolute">
    <parent link="bh_f1_prox"/><child link="bh_f1_dist"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.27" upper="0.84" velocity="0.5" effort="5"/>
    <mimic joint="bh_j12" multiplier="0.3333333333333333" offset="0"/>
  </joint>
  <link name="bh_f1_dist">
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.019 0.021 0.05"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.019 0.021 0.05"/></geometry></collision>
  </link>
  <joint name="bh_j23" type="revolute">
    <parent link="bh_f2_prox"/><child link="bh_f2_dist"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.27" upper="0.84" velocity="0.5" effort="5"/>
    <mimic joint="bh_j22" multiplier="0.3333333333333333" offset="0"/>
  </joint>
  <link name="bh_f2_dist">
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.019 0.021 0.05"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.019 0.021 0.05"/></geometry></collision>
  </link>
  <joint name="bh_j33" type="revolute">
    <parent link="bh_f3_prox"/><child link="bh_f3_dist"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.27" upper="0.84" velocity="0.5" effort="5"/>
    <mimic joint="bh_j32" multiplier="0.3333333333333333" offset="0"/>
  </joint>
  <link name="bh_f3_dist">
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.019 0.021 0.05"/></geometry><material name="bh_black"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.019 0.021 0.05"/></geometry></collision>
  </link>
</robot>
