<?xml version="1.0"?>
<package format="3">
  <name>walker_sim</name>
  <version>0.1.0</version>
  <description>Hybrid-dynamics core of the self-excited kneed biped (ROS-free library), its simulation node and the gait-analysis tool.</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>walker_control</depend>
  <depend>walker_ros_utils</depend>
  <depend>eigen</depend>
  <depend>urdfdom</depend>
  <depend>walker_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_updater</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>roslaunch</depend>
  <!-- walker_analysis: reading JSON back (report.cpp); header-only -->
  <build_depend>nlohmann-json-dev</build_depend>
  <exec_depend>walker_launch</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <!-- test_master_restart: a master of its own, a new subscriber, a service call -->
  <test_depend>rosmaster</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>orocos_kdl</test_depend>
  <test_depend>walker_description</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
