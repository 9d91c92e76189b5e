<?xml version="1.0"?>
<!-- The system under test of the hardware-in-the-loop rostests: launch/hardware.launch (the
     emulator, and walker_driver's hardware.launch on it: the driver, robot_description,
     robot_state_publisher) and the unchanged controller (walker_control_node with its own
     config/controller.yaml and theta3_source: estimate), started here rather than by common.launch so that a test can kill it (not
     required). rt:="$(find walker_driver)/scripts/rt_exec 40" runs the emulator, the driver and the
     controller whole-process SCHED_FIFO (where permitted); the tests run them at normal priority. -->
<launch>
  <arg name="model" default="uniform"/>
  <arg name="k" default="5.0"/>
  <arg name="auto_enable" default="true"/>
  <arg name="controller_required" default="true"/>
  <arg name="slope_deg" default="0.0"/>
  <arg name="heel_strike_velocity_factor" default="1.0"/>
  <arg name="step_length" default="0.22"/>
  <arg name="omega_ratio" default="7.53"/>
  <arg name="stance" default="inner"/>
  <arg name="rotor_inertia" default="0.0"/>
  <arg name="rt" default="$(find walker_driver)/scripts/rt_exec 40" doc="a launch prefix for the emulator, the driver and the controller"/>

  <!-- Every argument above passed on (walker_emulator's hardware.launch declares only the
       emulated robot's and passes the rest to walker_driver's hardware.launch). -->
  <include file="$(find walker_emulator)/launch/hardware.launch" pass_all_args="true">
    <arg name="controller" value="false"/>
    <arg name="launch_prefix" value="$(arg rt)"/>
  </include>

  <rosparam ns="walker_control" command="load" file="$(find walker_control)/config/controller.yaml"/>
  <param name="walker_control/k" value="$(arg k)"/>
  <param name="walker_control/theta3_source" value="estimate"/>
  <node name="walker_control" pkg="walker_control" type="walker_control_node" output="screen"
        required="$(arg controller_required)" launch-prefix="$(arg rt)"/>
</launch>
