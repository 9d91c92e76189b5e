<?xml version="1.0"?>
<!-- The walker on its hardware, or, emulated:=true, on walker_emulator's emulated robot: this is
     walker_driver's launch/hardware.launch (the robot) or walker_emulator's launch/hardware.launch
     (the emulator and walker_driver's hardware.launch on it), which declare and document every
     argument; each one given here is passed on unchanged.
       roslaunch walker_launch hardware.launch port:=/dev/ttyUSB0            # the robot
       roslaunch walker_launch hardware.launch emulated:=true model:=uniform # no robot
     The arguments and their defaults: walker_driver/launch/hardware.launch (the driver and the
     controller), walker_emulator/launch/hardware.launch (the emulated robot).
     On the robot, through walker_ros_utils' walker_bound (README.md, "Network"). -->
<launch>
  <arg name="emulated" default="false" doc="the robot is walker_emulator on a pseudo-terminal (walker_emulator's hardware.launch)"/>
  <include unless="$(arg emulated)" file="$(find walker_driver)/launch/hardware.launch" pass_all_args="true"/>
  <include if="$(arg emulated)" file="$(find walker_emulator)/launch/hardware.launch" pass_all_args="true"/>
</launch>
