<?xml version="1.0"?>
<!-- The walker on its hardware: walker_control common.launch (robot_description,
     robot_state_publisher, the unchanged controller walker_control with theta3_source: estimate,
     eq. 10, as the robot has no absolute angle sensor) plus the servo driver walker_driver,
     which stands where walker_sim stands in walker_sim.launch (same /joint_states, same
     walker/hip_torque). Users start it as walker_launch hardware.launch (the same file, every
     argument passed on).
     The emulated robot is walker_emulator's (walker_driver depends on no simulator):
     walker_emulator's launch/hardware.launch starts the emulator and includes this file with
     emulated:=true and emulator_link (the driver on the emulator's pseudo-terminal, enabling by
     itself); walker_launch hardware.launch emulated:=true starts that one. emulated:=true here
     without an emulator_link is refused (one line: start walker_emulator's hardware.launch).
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
     To see it: rviz:=true here (or rosrun rviz rviz -d $(rospack find walker_description)/rviz/walker_gait.rviz
     on another machine): the gait view walker_sim.launch shows too, fixed frame odom; the robot's
     place, its footprints, paths and status text from walker_gait_estimator alone (its leg
     odometry odom -> base_link, its walker/markers); emulated, also world -> odom and the
     emulator's ground truth world -> base_link_ground_truth. -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="the robot's serial device (emulated:=true uses emulator_link instead)"/>
  <arg name="baud" default="921600" doc="8N1 baud rate of the link"/>
  <arg name="emulated" default="false" doc="the robot is walker_emulator: the driver opens emulator_link (walker_emulator's hardware.launch sets both and starts the emulator)"/>
  <arg name="emulator_link" default="" doc="emulated: the emulator's pseudo-terminal (its symlink), given by walker_emulator's hardware.launch"/>
  <group if="$(eval emulated and emulator_link == '' and (m for m in ()).throw(ValueError(
      'emulated:=true: the emulator is walker_emulator\'s: roslaunch walker_emulator hardware.launch (or walker_launch hardware.launch emulated:=true) starts it and this file')))"/>
  <arg name="model" default="robot" doc="robot (Table 2, walker.urdf), uniform (Table 1) or identified (walker_identified.urdf, fitted to Section 5.3): robot_description and the emulated robot"/>
  <arg name="k" default="$(eval 7.0 if model in ('robot', 'identified') else 5.0)"
       doc="self-excitation gain, N m/rad: 7 is Section 5.3's robot; with the eq.-(10) estimate the uniform model walks robustly at 4.8 .. 5 (6 is its basin's edge)"/>
  <arg name="controller" default="true" doc="start walker_control"/>
  <arg name="knee_free_above" default="$(eval 0.006 if model == 'identified' else 0.02)"
       doc="walker_control's: rad above the knee stopper at which the swing knee counts as free (model:=identified: 0.006, 4 knee counts: its hip friction holds the knee near the stopper)"/>
  <arg name="knee_locked_below" default="$(eval 0.003 if model == 'identified' else 0.005)" doc="walker_control's: rad above the stopper at which it counts as locked again"/>
  <arg name="auto_enable" default="$(arg emulated)" doc="the driver enables by itself (the robot: false, call ~enable)"/>
  <arg name="launch_prefix" default=""
       doc="prefix of the driver process (walker_emulator's hardware.launch: and the emulator's), e.g. the path of walker_driver/scripts/rt_exec and 40: SCHED_FIFO 40"/>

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

  <arg name="gait_estimator" default="true" doc="start walker_gait_estimator: the gait events (walker/gait_event) and the estimated state (walker/estimated_state) from the driver's joint states"/>
  <group if="$(arg gait_estimator)">
    <rosparam ns="walker_gait_estimator" command="load" file="$(find walker_control)/config/gait_estimator.yaml"/>
    <node name="walker_gait_estimator" pkg="walker_control" type="walker_gait_estimator" output="screen"/>
  </group>

  <arg name="rviz" default="false" doc="start rviz with the gait view (walker_description's walker_gait.rviz, as walker_sim.launch: fixed frame odom; needs a display)"/>
  <arg name="rviz_config" default="$(find walker_description)/rviz/walker_gait.rviz" doc="the rviz configuration (rviz:=true)"/>
  <node if="$(arg rviz)" name="walker_rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)"/>

  <include file="$(find walker_driver)/launch/driver.launch">
    <arg name="port" value="$(eval emulator_link if emulated else port)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="auto_enable" value="$(arg auto_enable)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
  </include>
</launch>
