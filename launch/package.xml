<?xml version="1.0"?>
<package format="3">
  <name>walker_launch</name>
  <version>0.1.0</version>
  <description>System launch files of the walker suite: common.launch (robot_description, robot_state_publisher, the controller walker_control), shared by the simulation and the hardware launch; record.launch (a bag of every suite topic); walker_bound and libwalker_bind.so, which keep every listening socket of the processes they start on one address; walker_firewall, the nftables rules that admit only listed peers over the robot's link; walker_roslaunch, roslaunch that exits with the status of a required node that fails.</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>walker_description</exec_depend>
  <exec_depend>walker_control</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>  <!-- scripts/walker_roslaunch -->

  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
</package>
