<?xml version="1.0"?>
<package format="3">
  <name>walker_sim</name>
  <version>0.1.0</version>
  <description>Hybrid-dynamics core of the self-excited kneed biped (ROS-free libraries: the plant, the closed loop, the URDF reader, the gait's limit cycle and its multipliers) and its simulation node. The gait analysis built on it is the walker_analysis package.</description>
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
  <!-- walker_sim.launch: walker_control's common.launch (robot_description from walker_description)
       and rviz; walker_demo: walker_ros_utils' walker_bound and walker_roslaunch; the URDFs are read
       by the node and walker_gait_reference -->
  <exec_depend>walker_description</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <!-- demo_sockets.py: the process tree of roslaunch -->
  <test_depend>python3-psutil</test_depend>
  <!-- walker_suite_bench: a master of its own -->
  <test_depend>rosmaster</test_depend>
  <test_depend>orocos_kdl</test_depend>
  <!-- rviz_screenshot: the screenshot's pixels -->
  <test_depend>python3-numpy</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
