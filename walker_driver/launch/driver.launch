<?xml version="1.0"?>
<!-- The hardware servo driver alone: /joint_states from the robot's encoders, walker/hip_torque
     to its hip motor, services ~enable ~disable ~estop ~reset_estop ~calibrate, diagnostics.
     hardware.launch includes it with walker_control's common.launch (robot_description, the
     controller).
       roslaunch walker_driver driver.launch port:=/dev/ttyUSB0 [auto_enable:=false] -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="the serial device, or a symlink to it (the emulator's link)"/>
  <arg name="baud" default="921600" doc="8N1 baud rate; the device's firmware must agree"/>
  <arg name="auto_enable" default="false" doc="enable by itself when a controller publishes (never after a fault other than the watchdog, an e-stop or ~disable: then only ~enable)"/>
  <arg name="config" default="$(find walker_driver)/config/driver.yaml" doc="the parameter file"/>
  <arg name="required" default="true" doc="stop the whole launch when the driver exits"/>
  <arg name="launch_prefix" default="" doc="a command prefix, e.g. walker_driver/scripts/rt_exec 40: the driver at SCHED_FIFO 40"/>

  <node name="walker_driver" pkg="walker_driver" type="walker_driver_node" output="screen"
        required="$(arg required)" launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)"/>
    <param name="port" value="$(arg port)"/>
    <param name="baud" value="$(arg baud)"/>
    <param name="auto_enable" value="$(arg auto_enable)"/>
  </node>
</launch>
