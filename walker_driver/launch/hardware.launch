<?xml version="1.0"?>
<!-- The walker on its hardware: walker_control common.launch (robot_description,
     robot_state_publisher, the unchanged controller walker_control with theta3_source: estimate,
     eq. 10, as the robot has no absolute angle sensor) plus the servo driver walker_driver,
     which stands where walker_sim stands in walker_sim.launch (same /joint_states, same
     walker/hip_torque). With emulated:=true the robot is walker_emulator on a pseudo-terminal.
     Users start it as walker_launch hardware.launch (the same file, every argument passed on); the
     hardware-in-the-loop rostests (test/hil/) start this one.
     ROS 1 cannot authenticate, and a plain roslaunch leaves every roscpp node's XML-RPC port on
     0.0.0.0: on the robot, start it through walker_bound on the address of the robot's dedicated
     link (every socket of roslaunch, the master and the nodes on that address only) and admit
     only the laptop with walker_firewall (README.md, "Network", says what remains exposed):
       export ROS_MASTER_URI=http://10.42.0.1:11311 ROS_IP=10.42.0.1
       (as root) rosrun walker_ros_utils walker_firewall apply, interface eth1, allowing 10.42.0.2
       rosrun walker_ros_utils walker_bound roslaunch walker_launch hardware.launch port:=/dev/ttyUSB0
         rosservice call /walker_driver/enable                           # (after ~calibrate)
     Emulated, on loopback only (ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1):
       rosrun walker_ros_utils walker_bound roslaunch walker_launch hardware.launch emulated:=true model:=uniform
       roslaunch walker_launch hardware.launch emulated:=true slope_deg:=0.8 heel_strike_velocity_factor:=0.94
     To see it: rosrun rviz rviz -d $(rospack find walker_description)/rviz/walker.rviz (the
     emulator publishes its ground-truth world -> base_link; on the robot, rviz shows the legs). -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="the robot's serial device (emulated:=true uses the emulator's instead)"/>
  <arg name="baud" default="921600" doc="8N1 baud rate of the link"/>
  <arg name="emulated" default="false" doc="start walker_emulator and point the driver at its pseudo-terminal"/>
  <arg name="model" default="robot" doc="robot (Table 2, walker.urdf), uniform (Table 1) or identified (walker_identified.urdf, fitted to Section 5.3): robot_description and the emulated robot"/>
  <arg name="k" default="$(eval 7.0 if model in ('robot', 'identified') else 5.0)"
       doc="self-excitation gain, N m/rad: 7 is Section 5.3's robot; with the eq.-(10) estimate the uniform model walks robustly at 4.8 .. 5 (6 is its basin's edge)"/>
  <arg name="controller" default="true" doc="start walker_control"/>
  <arg name="knee_free_above" default="$(eval 0.006 if model == 'identified' else 0.02)"
       doc="walker_control's: rad above the knee stopper at which the swing knee counts as free (model:=identified: 0.006, 4 knee counts: its hip friction holds the knee near the stopper)"/>
  <arg name="knee_locked_below" default="$(eval 0.003 if model == 'identified' else 0.005)" doc="walker_control's: rad above the stopper at which it counts as locked again"/>
  <arg name="auto_enable" default="$(arg emulated)" doc="the driver enables by itself (the robot: false, call ~enable)"/>
  <arg name="emulator_link" default="/tmp/$(anon walker_emulator_pty)" doc="emulated: the pseudo-terminal's symlink"/>
  <arg name="slope_deg" default="0.0" doc="emulated: floor slope, deg"/>
  <arg name="heel_strike_velocity_factor" default="1.0" doc="emulated: Section 5.3's 0.94 for the robot"/>
  <arg name="step_length" default="0.22" doc="emulated: the start's step length, m"/>
  <arg name="omega_ratio" default="7.53" doc="emulated: the start's theta1' / theta0, 1/s"/>
  <arg name="stance" default="inner" doc="emulated: the leg that stands first (inner or outer)"/>
  <arg name="rotor_inertia" default="$(eval '0.00002' if model == 'identified' else '0.0')" doc="emulated: the hip motor rotor's inertia at the motor, kg m^2 (the hip sees 10^2 times it; model:=identified: its identified 0.00002; write it so: roslaunch reads 2e-5 as text)"/>
  <arg name="launch_prefix" default=""
       doc="prefix of the driver (and emulator) processes, e.g. the path of walker_driver/scripts/rt_exec and 40: SCHED_FIFO 40"/>

  <include file="$(find walker_control)/launch/common.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="k" value="$(arg k)"/>
    <arg name="theta3_source" value="estimate"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="knee_free_above" value="$(arg knee_free_above)"/>
    <arg name="knee_locked_below" value="$(arg knee_locked_below)"/>
    <!-- /joint_states come from the driver only. -->
    <arg name="state_source" value="walker_driver"/>
  </include>

  <include if="$(arg emulated)" file="$(find walker_driver)/launch/emulator.launch">
    <arg name="link" value="$(arg emulator_link)"/>
    <arg name="slope_deg" value="$(arg slope_deg)"/>
    <arg name="heel_strike_velocity_factor" value="$(arg heel_strike_velocity_factor)"/>
    <arg name="step_length" value="$(arg step_length)"/>
    <arg name="omega_ratio" value="$(arg omega_ratio)"/>
    <arg name="stance" value="$(arg stance)"/>
    <arg name="rotor_inertia" value="$(arg rotor_inertia)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>

  <include file="$(find walker_driver)/launch/driver.launch">
    <arg name="port" value="$(eval emulator_link if emulated else port)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="auto_enable" value="$(arg auto_enable)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>
</launch>
