<?xml version="1.0"?>
<!-- The robot as a serial device: a pseudo-terminal (symlinked at link) speaking the device side
     of walker_driver's doc/protocol.md, with walker_sim's core on robot_description's robot in
     real time. Ground truth on /walker_emulator/ground_truth and /walker_emulator/gait_event (the driver never
     uses them); fault injection by parameters and the services ~disconnect ~stall ~set_estop
     ~set_amplifier_alarm ~set_encoder_fault ~reset. Needs robot_description (walker_control
     common.launch); hardware.launch starts it with the driver and the controller.
       roslaunch walker_emulator emulator.launch link:=/tmp/walker_pty -->
<launch>
  <arg name="link" default="/tmp/walker_emulator_pty" doc="the symlink to the pseudo-terminal's slave (the driver's port)"/>
  <arg name="slope_deg" default="0.0" doc="floor slope, deg (> 0 descends in the walking direction)"/>
  <arg name="heel_strike_velocity_factor" default="1.0" doc="Section 5.3's 0.94 for the robot"/>
  <arg name="step_length" default="0.22" doc="the start's step length, m"/>
  <arg name="omega_ratio" default="7.53" doc="the start's theta1' / theta0, 1/s (paperInitialState)"/>
  <arg name="stance" default="inner" doc="the leg that stands first: inner or outer"/>
  <arg name="rotor_inertia" default="0.0" doc="the hip motor rotor's inertia at the motor, kg m^2 (the model's hip sees gear_ratio^2 times it; the URDF has no place for it)"/>
  <arg name="base_frame" default="base_link" doc="the child frame of the ground truth's world -> base pose on /tf (hardware.launch: base_link_ground_truth, as walker_gait_estimator's odometry places base_link)"/>
  <arg name="config" default="$(find walker_emulator)/config/emulator.yaml" doc="the parameter file"/>
  <arg name="required" default="true" doc="stop the whole launch when the emulator exits"/>
  <arg name="launch_prefix" default="" doc="a command prefix, e.g. walker_driver/scripts/rt_exec 45: the device stand-in at SCHED_FIFO"/>

  <node name="walker_emulator" pkg="walker_emulator" type="walker_emulator" output="screen"
        required="$(arg required)" launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)"/>
    <param name="link" value="$(arg link)"/>
    <param name="slope_deg" value="$(arg slope_deg)"/>
    <param name="heel_strike_velocity_factor" value="$(arg heel_strike_velocity_factor)"/>
    <param name="initial_step_length" value="$(arg step_length)"/>
    <param name="initial_omega_ratio" value="$(arg omega_ratio)"/>
    <param name="initial_stance" value="$(arg stance)"/>
    <param name="rotor_inertia" value="$(arg rotor_inertia)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
  </node>
</launch>
