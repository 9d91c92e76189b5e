<?xml version="1.0"?>
<package format="3">
  <name>walker_emulator</name>
  <version>0.1.0</version>
  <description>
    The emulated robot: the device side of walker_driver's serial protocol (ROS-free library
    walker_emulator_device: DeviceLogic, the firmware's Acks, watchdog and current limit), the
    robot behind it (ROS-free library walker_emulator_robot: walker_sim's core with the motor and
    the encoders), the node walker_emulator (the robot as a serial device on a pseudo-terminal, in
    real time, with fault injection), hardware.launch (the emulator and walker_driver's
    hardware.launch on it), and what runs the driver against it: the emulation chain test, the
    hardware-in-the-loop rostests and the driver's latency benchmark.
  </description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- build + exec, not <depend>: the exported libraries (device, robot) use no ROS, so nothing
       of these is exported to users of this package. -->
  <build_depend>roscpp</build_depend>
  <build_depend>sensor_msgs</build_depend>
  <build_depend>std_msgs</build_depend>
  <build_depend>std_srvs</build_depend>
  <build_depend>diagnostic_updater</build_depend>
  <build_depend>diagnostic_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <build_depend>tf2_ros</build_depend>
  <build_depend>walker_msgs</build_depend>
  <build_depend>walker_ros_utils</build_depend>
  <build_depend>walker_control</build_depend>
  <build_depend>walker_sim</build_depend>
  <build_depend>walker_driver</build_depend>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>walker_msgs</exec_depend>
  <exec_depend>walker_ros_utils</exec_depend>
  <exec_depend>walker_control</exec_depend>
  <exec_depend>walker_sim</exec_depend>
  <!-- the protocol's libraries; launch/hardware.launch: walker_driver's hardware.launch (the
       driver node, walker_control's common.launch) -->
  <exec_depend>walker_driver</exec_depend>
  <!-- launch/hardware.launch: robot_description (the robot emulated) -->
  <exec_depend>walker_description</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <!-- test/hil/test_rviz_gait_view.py: rviz under Xvfb (walker_sim's screenshot test's helpers) -->
  <test_depend>rviz</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <test_depend>visualization_msgs</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>
</package>
