<?xml version="1.0"?>
<!-- The walker on its emulated hardware: walker_emulator (launch/emulator.launch: the robot as a
     serial device on a pseudo-terminal) and walker_driver's launch/hardware.launch on it
     (walker_control common.launch: robot_description, walker_state_publisher, the controller; the
     driver on the emulator's link, enabling by itself). Every other argument is passed on to
     walker_driver's hardware.launch (which declares and documents them: model, k, controller,
     knee_free_above, knee_locked_below, auto_enable, baud): a launch file that includes this one
     and sets those passes them with pass_all_args (as test/hil/hil_system.launch does).
       roslaunch walker_emulator hardware.launch model:=uniform
       roslaunch walker_emulator hardware.launch slope_deg:=0.8 heel_strike_velocity_factor:=0.94
     Users start it as walker_launch hardware.launch emulated:=true (every argument passed on);
     the hardware-in-the-loop rostests (test/hil/) start this one. On loopback only
     (ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1), or through walker_ros_utils'
     walker_bound: see walker_driver's hardware.launch. -->
<launch>
  <arg name="model" default="robot" doc="robot (walker.urdf), uniform (Table 1) or identified (walker_identified.urdf): robot_description and the emulated robot"/>
  <arg name="emulator_link" default="/tmp/$(anon walker_emulator_pty)" doc="the pseudo-terminal's symlink: the driver's port"/>
  <arg name="slope_deg" default="0.0" doc="floor slope, deg"/>
  <arg name="heel_strike_velocity_factor" default="1.0" doc="Section 5.3's 0.94 for the robot"/>
  <arg name="step_length" default="0.22" doc="the start's step length, m"/>
  <arg name="omega_ratio" default="7.53" doc="the start's theta1' / theta0, 1/s"/>
  <arg name="stance" default="inner" doc="the leg that stands first (inner or outer)"/>
  <arg name="rotor_inertia" default="$(eval '0.00002' if model == 'identified' else '0.0')" doc="the hip motor rotor's inertia at the motor, kg m^2 (the hip sees 10^2 times it; model:=identified: its identified 0.00002; write it so: roslaunch reads 2e-5 as text)"/>
  <arg name="launch_prefix" default=""
       doc="prefix of the driver and emulator processes, e.g. the path of walker_driver/scripts/rt_exec and 40: SCHED_FIFO 40"/>

  <!-- The controller and the driver: every argument of this file and the command line passed on. -->
  <include file="$(find walker_driver)/launch/hardware.launch" pass_all_args="true">
    <arg name="emulated" value="true"/>
  </include>

  <!-- REP 105 as on the robot: walker_gait_estimator's odom -> base_link places the robot; world ->
       odom is fixed (the odometry starts at the first stance foot, where the emulator's world
       starts), and the emulator's ground truth is a frame of its own beside it. -->
  <node pkg="tf2_ros" type="static_transform_publisher" name="world_to_odom" args="0 0 0 0 0 0 world odom"/>

  <include file="$(find walker_emulator)/launch/emulator.launch">
    <arg name="link" value="$(arg emulator_link)"/>
    <arg name="slope_deg" value="$(arg slope_deg)"/>
    <arg name="heel_strike_velocity_factor" value="$(arg heel_strike_velocity_factor)"/>
    <arg name="step_length" value="$(arg step_length)"/>
    <arg name="omega_ratio" value="$(arg omega_ratio)"/>
    <arg name="stance" value="$(arg stance)"/>
    <arg name="rotor_inertia" value="$(arg rotor_inertia)"/>
    <arg name="base_frame" value="base_link_ground_truth"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>
</launch>
