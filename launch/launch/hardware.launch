<?xml version="1.0"?>
<!-- The walker on its hardware (or, emulated:=true, on walker_driver's emulator): this is
     walker_driver's launch/hardware.launch, which declares and documents every argument; each one
     given here is passed on unchanged.
       roslaunch walker_launch hardware.launch port:=/dev/ttyUSB0            # the robot
       roslaunch walker_launch hardware.launch emulated:=true model:=uniform # no robot
     The arguments and their defaults: walker_driver/launch/hardware.launch.
     On the robot, through walker_ros_utils' walker_bound (README.md, "Network"). -->
<launch>
  <include file="$(find walker_driver)/launch/hardware.launch" pass_all_args="true"/>
</launch>
