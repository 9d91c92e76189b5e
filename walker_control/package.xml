<?xml version="1.0"?>
<package format="3">
  <name>walker_control</name>
  <version>0.1.0</version>
  <description>The self-excitation hip controller T2 = -k*theta3 (ROS-free law class) and its ROS node (nodelet and node: phase estimation from the knee angles, eq. (10), dynamic_reconfigure of k, diagnostics).</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>walker_msgs</depend>
  <depend>walker_ros_utils</depend>
  <depend>urdfdom</depend>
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
