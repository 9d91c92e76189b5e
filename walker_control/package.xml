<?xml version="1.0"?>
<package format="3">
  <name>walker_control</name>
  <version>0.1.0</version>
  <description>The self-excitation hip controller T2 = -k*theta3 (ROS-free law class) and its ROS node (nodelet and node: phase estimation from the knee angles, eq. (10), dynamic_reconfigure of k, diagnostics).</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- The node's (ControllerNodelet, walker_state_publisher): build and exec, not exported (the
       exported libraries and installed headers use no ROS; catkin_package has no CATKIN_DEPENDS) -->
  <build_depend>roscpp</build_depend>
  <build_depend>nodelet</build_depend>
  <build_depend>pluginlib</build_depend>
  <build_depend>dynamic_reconfigure</build_depend>
  <build_depend>diagnostic_updater</build_depend>
  <build_depend>sensor_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <build_depend>tf2_ros</build_depend>
  <build_depend>visualization_msgs</build_depend>  <!-- walker/markers (walker_ros_utils' walker_gait_markers) -->
  <build_depend>walker_msgs</build_depend>
  <build_depend>walker_ros_utils</build_depend>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>pluginlib</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>walker_msgs</exec_depend>
  <exec_depend>walker_ros_utils</exec_depend>
  <build_depend>eigen</build_depend>  <!-- gait_detection.cpp's least squares; not in a header -->
  <depend>urdfdom</depend>  <!-- walker_control_urdf: exported (catkin_package DEPENDS) -->
  <!-- launch/common.launch: robot_description (walker_description's load.launch) beside the
       controller and walker_state_publisher -->
  <exec_depend>walker_description</exec_depend>
  <test_depend>kdl_parser</test_depend>  <!-- test_joint_transforms: robot_state_publisher's KDL -->
  <test_depend>orocos_kdl</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
