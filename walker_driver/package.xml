<?xml version="1.0"?>
<package format="3">
  <name>walker_driver</name>
  <version>0.1.0</version>
  <description>
    The hardware side of the walker: the serial link protocol to the robot's microcontroller
    bridge (ROS-free library walker_driver_protocol, documented in doc/protocol.md for firmware
    authors), the driver's safety core and serial link (ROS-free library walker_driver_core), the
    driver node walker_driver_node (/joint_states and walker/hip_torque like the simulator),
    hardware.launch, their tests, fuzzers and a benchmark. It depends on no simulator: the
    emulated robot and the hardware-in-the-loop rostests are walker_emulator's.
  </description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- build + exec, not <depend>: the exported libraries (protocol, core) are ROS-free, so
       nothing of these is exported to users of this package. -->
  <build_depend>roscpp</build_depend>
  <build_depend>sensor_msgs</build_depend>
  <build_depend>std_msgs</build_depend>
  <build_depend>std_srvs</build_depend>
  <build_depend>diagnostic_updater</build_depend>
  <build_depend>diagnostic_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <build_depend>tf2_ros</build_depend>
  <build_depend>walker_msgs</build_depend>
  <build_depend>walker_control</build_depend>
  <build_depend>walker_ros_utils</build_depend>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>walker_msgs</exec_depend>
  <exec_depend>walker_control</exec_depend>
  <exec_depend>walker_ros_utils</exec_depend>
  <!-- launch/hardware.launch: walker_control's common.launch (robot_description, robot_state_publisher) -->
  <exec_depend>walker_description</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>  <!-- hardware.launch rviz:=true: the gait view -->

  <!-- Optional, found with find_package(benchmark QUIET): Google Benchmark (Debian's
       libbenchmark-dev) for walker_driver_protocol_bench; clang with libFuzzer (clang,
       libclang-rt-dev) for the fuzz test. Neither has a rosdep key checked here. -->
  <test_depend>gtest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>roslaunch</test_depend>
</package>
