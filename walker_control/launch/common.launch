<?xml version="1.0"?>
<!-- What every walker system launch shares: robot_description, walker_state_publisher (TF of
     the legs from /joint_states, as robot_state_publisher) and the self-excitation controller
     walker_control. A system launch includes this file and adds the one node that publishes /joint_states and takes
     /walker/hip_torque: walker_sim (walker_sim/launch/walker_sim.launch) or the hardware driver
     (walker_driver/launch/hardware.launch).
       roslaunch walker_control common.launch [model:=robot|uniform] [k:=6] [controller:=false] -->
<launch>
  <arg name="model" default="robot" doc="robot (Table 2, walker.urdf) or uniform (Table 1, walker_uniform.urdf)"/>
  <arg name="controller" default="true" doc="start walker_control"/>
  <arg name="controller_required" default="true" doc="the whole launch ends when walker_control ends"/>
  <arg name="k" default="6.0" doc="self-excitation gain k, N m/rad (live: dynamic_reconfigure on /walker_control)"/>
  <arg name="theta3_source" default="estimate"
       doc="estimate: eq. (10) from the joint angles (as the robot must); ground_truth: from /walker/state (simulation)"/>
  <arg name="manager" default=""
       doc="a nodelet manager to load walker_control into; empty: walker_control runs in its own process"/>
  <arg name="knee_free_above" default="0.02"
       doc="rad above the knee stopper at which the controller takes the swing knee as free (encoder noise margin; the simulation's encoders are exact)"/>
  <arg name="knee_locked_below" default="0.005" doc="rad above the stopper at which the swing knee counts as locked again"/>
  <arg name="controller_prefix" default="" doc="launch-prefix of walker_control (e.g. chrt -f 50: real-time scheduling)"/>
  <arg name="rsp" default="true" doc="start walker_state_publisher (the legs' TF from /joint_states, as robot_state_publisher)"/>
  <arg name="rsp_frequency" default="50" doc="walker_state_publisher's /tf rate, Hz"/>
  <arg name="state_source" default="walker_sim walker_driver"
       doc="the nodes whose /joint_states the controller and walker_state_publisher read (no other publisher is connected; a nodelet manager's name for nodelets:=true)"/>

  <include file="$(find walker_description)/launch/load.launch">
    <arg name="model" value="$(arg model)"/>
  </include>

  <!-- The suite's robot_state_publisher (walker_control's walker_state_publisher): the same TF of
       the legs from /joint_states, read from the state source only (a plain robot_state_publisher
       reads any publisher's, and allocates what a hostile message claims). Its own name: a
       robot_state_publisher of another launch (display.launch) beside it leaves it alone. -->
  <node if="$(arg rsp)" name="walker_state_publisher" pkg="walker_control" type="walker_state_publisher">
    <param name="publish_frequency" value="$(arg rsp_frequency)"/>
    <param name="state_source" value="$(arg state_source)"/>
  </node>

  <group if="$(arg controller)">
    <rosparam ns="walker_control" command="load" file="$(find walker_control)/config/controller.yaml"/>
    <param name="walker_control/k" value="$(arg k)"/>
    <param name="walker_control/theta3_source" value="$(arg theta3_source)"/>
    <param name="walker_control/knee_free_above" value="$(arg knee_free_above)"/>
    <param name="walker_control/knee_locked_below" value="$(arg knee_locked_below)"/>
    <param name="walker_control/state_source" value="$(arg state_source)"/>
    <node if="$(eval manager == '')" name="walker_control" pkg="walker_control" type="walker_control_node"
          output="screen" required="$(arg controller_required)" launch-prefix="$(arg controller_prefix)"/>
    <node unless="$(eval manager == '')" name="walker_control" pkg="nodelet" type="nodelet"
          args="load walker_control/ControllerNodelet $(arg manager) --no-bond" output="screen"
          required="$(arg controller_required)"/>
  </group>
</launch>
