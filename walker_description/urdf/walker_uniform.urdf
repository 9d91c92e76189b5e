<?xml version="1.0"?>
<!--
  The analytical model of Section 3 (Table 1, uniform bars) on the same tree as walker.urdf:
  the inner leg is one Table 1 leg and each outer leg half of one. Knee stopper offset 0.

  Frames, signs and names follow docs/conventions.md (see walker.urdf for the details).
  Each segment is a uniform bar of length 0.40 m: centre of mass 0.20 m from its proximal
  joint, pitch inertia m*l^2/12 (Table 1 prints these rounded: 0.027; the whole leg's 0.21 is
  0.2133 rounded). izz is the bar section's m*(a^2 + b^2)/12 (inner 40 x 80 mm, outer 30 x 80 mm).
  The outer knee's damping (0.15 N m s/rad for the pair's one knee DOF) is on outer_knee; the
  mimic joint outer_knee_right adds none.

  Table 1:                          link 1     link 2     link 3
    mass (kg)                         4.0        2.0        2.0
    length (m)                        0.80       0.40       0.40
    inertia (kg m^2)                  0.21       0.027      0.027
    offset of mass centre (m)         0.40       0.20       0.20
  Here: inner thigh and shank 2.0 kg, I = 0.0266666667; each outer thigh and shank 1.0 kg,
  I = 0.0133333333.
-->
<robot name="walker_uniform">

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
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0133333333" ixy="0" ixz="0" iyy="0.0133333333" iyz="0" izz="0.000608333333"/>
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
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0133333333" ixy="0" ixz="0" iyy="0.0133333333" iyz="0" izz="0.000608333333"/>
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
    <limit lower="0" upper="1.6" effort="0" velocity="20"/>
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
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0133333333" ixy="0" ixz="0" iyy="0.0133333333" iyz="0" izz="0.000608333333"/>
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
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0133333333" ixy="0" ixz="0" iyy="0.0133333333" iyz="0" izz="0.000608333333"/>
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
    <limit lower="0" upper="1.6" effort="0" velocity="20"/>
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
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0266666667" ixy="0" ixz="0" iyy="0.0266666667" iyz="0" izz="0.00133333333"/>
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
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0266666667" ixy="0" ixz="0" iyy="0.0266666667" iyz="0" izz="0.00133333333"/>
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
    <limit lower="0" upper="1.6" effort="0" velocity="20"/>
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
