<?xml version="1.0"?>
<!--
  The three-leg self-excited walker of Ono, Takahashi and Shimada (Section 5), as built:
  Table 2's parameter values AFTER the improvement, leg segments 0.40 m, knee stopper
  offset 2 degrees.

  Frames, signs and names follow docs/conventions.md:
  - base_link is the hip axis, rigidly attached to the outer thighs; z points from the knees to
    the hip when the outer legs hang straight down; x forward, y left (REP 103).
  - Every revolute joint turns about +y (axis 0 1 0); a positive joint angle is the paper's
    positive (counter-clockwise-from-down) relative angle.
  - Thigh and shank links have their origin at their proximal joint and lie along -z; the
    centre of mass is at (0, 0, -com_m) from the proximal joint (thigh: from the hip, shank:
    from the knee), as Table 2 measures it; ixx = iyy = the pitch inertia about the centre of
    mass; izz is the bar section's m*(a^2 + b^2)/12 (inner frame 40 x 80 mm, outer 30 x 80 mm).
  - The outer pair (Table 2's "outer" rows) is split into two equal legs at y = +-0.12 m; each
    carries half of the pair's mass and pitch inertia, with the pair's centre-of-mass offset.
  - Knee stopper: lower limit = -phi_off = -2 deg = -0.034906585 rad. The outer knee's
    damping (0.15 N m s/rad for the pair's one knee DOF) is on outer_knee; the mimic joint
    outer_knee_right adds none.

  Table 2 (after improvement):      mass (kg)  offset (m)  inertia (kg m^2)
    inner thigh                       3.88       0.0784      0.109
    inner shank                       1.20       0.192       0.0251
    outer thigh (pair)                4.26       0.080       0.1411
    outer shank (pair)                1.29       0.195       0.0266
-->
<robot name="walker">

  <material name="inner_leg_orange">
    <color rgba="1.0 0.35 0.0 1.0"/>
  </material>
  <material name="outer_leg_blue">
    <color rgba="0.0 0.45 1.0 1.0"/>
  </material>
  <material name="hip_shaft_grey">
    <color rgba="0.55 0.55 0.55 1.0"/>
  </material>
  <material name="foot_green">
    <color rgba="0.15 0.8 0.15 1.0"/>
  </material>

  <!-- The hip axis; massless (the shaft's mass is part of the outer thighs' measured values). -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry>
        <cylinder radius="0.02" length="0.30"/>
      </geometry>
      <material name="hip_shaft_grey"/>
    </visual>
  </link>

  <!-- ======================= outer legs (left: y = +0.12 m) ======================= -->
  <link name="outer_left_thigh">
    <inertial>
      <origin xyz="0 0 -0.080" rpy="0 0 0"/>
      <mass value="2.13"/>
      <inertia ixx="0.07055" ixy="0" ixz="0" iyy="0.07055" iyz="0" izz="0.00129575"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.03 0.40"/>
      </geometry>
      <material name="outer_leg_blue"/>
    </visual>
  </link>
  <joint name="outer_left_hip_mount" type="fixed">
    <parent link="base_link"/>
    <child link="outer_left_thigh"/>
    <origin xyz="0 0.12 0" rpy="0 0 0"/>
  </joint>

  <link name="outer_left_shank">
    <inertial>
      <origin xyz="0 0 -0.195" rpy="0 0 0"/>
      <mass value="0.645"/>
      <inertia ixx="0.0133" ixy="0" ixz="0" iyy="0.0133" iyz="0" izz="0.000392375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.03 0.40"/>
      </geometry>
      <material name="outer_leg_blue"/>
    </visual>
  </link>
  <joint name="outer_knee" type="revolute">
    <parent link="outer_left_thigh"/>
    <child link="outer_left_shank"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.034906585" upper="1.6" effort="0" velocity="20"/>
    <dynamics damping="0.15" friction="0"/>
  </joint>

  <link name="outer_left_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <material name="foot_green"/>
    </visual>
  </link>
  <joint name="outer_left_foot_mount" type="fixed">
    <parent link="outer_left_shank"/>
    <child link="outer_left_foot"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0"/>
  </joint>

  <!-- ======================= outer legs (right: y = -0.12 m) ====================== -->
  <link name="outer_right_thigh">
    <inertial>
      <origin xyz="0 0 -0.080" rpy="0 0 0"/>
      <mass value="2.13"/>
      <inertia ixx="0.07055" ixy="0" ixz="0" iyy="0.07055" iyz="0" izz="0.00129575"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.03 0.40"/>
      </geometry>
      <material name="outer_leg_blue"/>
    </visual>
  </link>
  <joint name="outer_right_hip_mount" type="fixed">
    <parent link="base_link"/>
    <child link="outer_right_thigh"/>
    <origin xyz="0 -0.12 0" rpy="0 0 0"/>
  </joint>

  <link name="outer_right_shank">
    <inertial>
      <origin xyz="0 0 -0.195" rpy="0 0 0"/>
      <mass value="0.645"/>
      <inertia ixx="0.0133" ixy="0" ixz="0" iyy="0.0133" iyz="0" izz="0.000392375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.03 0.40"/>
      </geometry>
      <material name="outer_leg_blue"/>
    </visual>
  </link>
  <!-- The slender frame joining the outer shanks makes them move together. -->
  <joint name="outer_knee_right" type="revolute">
    <parent link="outer_right_thigh"/>
    <child link="outer_right_shank"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.034906585" upper="1.6" effort="0" velocity="20"/>
    <dynamics damping="0" friction="0"/>
    <mimic joint="outer_knee" multiplier="1" offset="0"/>
  </joint>

  <link name="outer_right_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <material name="foot_green"/>
    </visual>
  </link>
  <joint name="outer_right_foot_mount" type="fixed">
    <parent link="outer_right_shank"/>
    <child link="outer_right_foot"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0"/>
  </joint>

  <!-- ============================ inner leg (y = 0) =============================== -->
  <link name="inner_thigh">
    <inertial>
      <origin xyz="0 0 -0.0784" rpy="0 0 0"/>
      <mass value="3.88"/>
      <inertia ixx="0.109" ixy="0" ixz="0" iyy="0.109" iyz="0" izz="0.00258666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.04 0.40"/>
      </geometry>
      <material name="inner_leg_orange"/>
    </visual>
  </link>
  <!-- The hip motor: hip = inner thigh angle - outer thigh angle. -->
  <joint name="hip" type="revolute">
    <parent link="base_link"/>
    <child link="inner_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
    <dynamics damping="0" friction="0"/>
  </joint>

  <link name="inner_shank">
    <inertial>
      <origin xyz="0 0 -0.192" rpy="0 0 0"/>
      <mass value="1.20"/>
      <inertia ixx="0.0251" ixy="0" ixz="0" iyy="0.0251" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.04 0.40"/>
      </geometry>
      <material name="inner_leg_orange"/>
    </visual>
  </link>
  <joint name="inner_knee" type="revolute">
    <parent link="inner_thigh"/>
    <child link="inner_shank"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.034906585" upper="1.6" effort="0" velocity="20"/>
    <dynamics damping="0.15" friction="0"/>
  </joint>

  <link name="inner_foot">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <material name="foot_green"/>
    </visual>
  </link>
  <joint name="inner_foot_mount" type="fixed">
    <parent link="inner_shank"/>
    <child link="inner_foot"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0"/>
  </joint>

</robot>
