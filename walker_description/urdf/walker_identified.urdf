<?xml version="1.0"?>
<!--
  The robot of Section 5 (walker.urdf) with the values identified for Section 5.3's experiment
  (docs/reproduction.md, "Section 5.3's experiment, fitted"): the fit of walker_analysis to the
  experiment's k = 7 N m/rad on the 0.8 deg slope with the 0.94 heel-strike factor (period 1.9 s,
  step 0.28 m, 0.29 m/s), its gait required to be stable, every value within the bounds argued
  there. Identified (the rest is walker.urdf's, Table 2 after the improvement):
    knee damping, both knees        0.114256 N m s/rad  (walker.urdf 0.15; bound 0 .. 0.2)
    inner knee stopper offset       1.178 deg           (Section 5.2's 2 deg; bound 1 .. 3)
    outer knee stopper offset       3.0 deg             (2 deg; at the bound 3)
    hip viscous damping             0.1 N m s/rad       (0; at the bound 0.1)
    hip Coulomb friction            0.6 N m at the hip  (0; at the bound 0.6)
    inner shank mass                1.23937 kg          (1.20; bound +-10 %)
    outer shank mass (pair)         1.161 kg            (1.29; at the bound -10 %)
  and the hip motor's rotor, which URDF has no place for: J_r = 2e-5 kg m^2 at the motor (at the
  bound), 100 x 2e-5 = 0.002 kg m^2 at the hip through the 1:10 gear. Give it to the emulator
  (rotor_inertia: 0.00002; hardware.launch model:=identified sets it), to the simulator
  (~rotor_inertia) and to walker_analysis (--rotor-inertia 2e-5). izz = m*(a^2 + b^2)/12 of the
  changed shanks as in walker.urdf. The identified walker's gait, in the analysis: stable,
  period 1.70 to 1.73 s, step 0.258 to 0.268 m, 0.303 to 0.309 m/s (not the experiment's 1.9 s).

  Frames, signs and names: as walker.urdf (docs/conventions.md). The outer pair is split into two
  equal legs at y = +-0.12 m; the outer knee's damping (the pair's one knee DOF) is on outer_knee.
-->
<robot name="walker_identified">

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
      <mass value="0.5805"/>
      <inertia ixx="0.0133" ixy="0" ixz="0" iyy="0.0133" iyz="0" izz="0.000353138"/>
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
    <limit lower="-0.052359878" upper="1.6" effort="0" velocity="20"/>
    <dynamics damping="0.114256" friction="0"/>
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
      <mass value="0.5805"/>
      <inertia ixx="0.0133" ixy="0" ixz="0" iyy="0.0133" iyz="0" izz="0.000353138"/>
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
    <limit lower="-0.052359878" upper="1.6" effort="0" velocity="20"/>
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
  <!-- The hip motor: hip = inner thigh angle - outer thigh angle. Its gear train's friction and
       damping are here; its rotor (J_r = 2e-5 kg m^2 at the motor) is the emulator's rotor_inertia. -->
  <joint name="hip" type="revolute">
    <parent link="base_link"/>
    <child link="inner_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
    <dynamics damping="0.1" friction="0.6"/>
  </joint>

  <link name="inner_shank">
    <inertial>
      <origin xyz="0 0 -0.192" rpy="0 0 0"/>
      <mass value="1.23937"/>
      <inertia ixx="0.0251" ixy="0" ixz="0" iyy="0.0251" iyz="0" izz="0.000826247"/>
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
    <limit lower="-0.020559947" upper="1.6" effort="0" velocity="20"/>
    <dynamics damping="0.114256" friction="0"/>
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
