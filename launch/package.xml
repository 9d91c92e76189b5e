<?xml version="1.0"?>
<package format="3">
  <name>walker_launch</name>
  <version>0.1.0</version>
  <description>The walker suite's top: hardware.launch (walker_driver's hardware launch, or with emulated:=true walker_emulator's, under the name users start), and the system tests that start several packages' launch files (a model:= that is not a walker model in every launch file that takes it; the nodes registering again after a master restart, in simulation and on the emulated hardware). No package depends on this one.</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>walker_driver</exec_depend>
  <exec_depend>walker_emulator</exec_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>walker_msgs</test_depend>
  <!-- test/test_bad_model.py, test/test_master_restart.py: the launch files they start -->
  <test_depend>walker_sim</test_depend>
  <test_depend>walker_control</test_depend>
  <test_depend>walker_description</test_depend>
  <!-- test/test_fit_emulated_bag.py: walker_analysis fit on the emulated robot's bag -->
  <test_depend>walker_analysis</test_depend>
  <!-- test_master_restart: a master of its own, a new subscriber, a service call -->
  <test_depend>rosmaster</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>rosservice</test_depend>
</package>
