<?xml version="1.0"?>
<package format="3">
  <name>walker_ros_utils</name>
  <version>0.1.0</version>
  <description>ROS helpers the walker's nodes share, none of them about walking but the rviz gait view's markers (the simulator's and the gait estimator's): the guarded subscription (only the accepted publishers connected, each message's bytes checked against its layout before it is built), parameter tables and their fail-fast checks, total arithmetic on received stamps, the one-command-source gate, the master watch, inline and polling callback queues, a realtime buffer, the process's exit status; and the network and launch tools: walker_bound and libwalker_bind.so, which keep every listening socket of the processes they start on one address; walker_firewall, the nftables rules that admit only listed peers over the robot's link; walker_roslaunch, roslaunch that exits with the status of a required node that fails.</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>xmlrpcpp</depend>
  <depend>geometry_msgs</depend>  <!-- walker_gait_markers -->
  <depend>visualization_msgs</depend>  <!-- walker_gait_markers; test_message_bounds -->
  <exec_depend>roslaunch</exec_depend>  <!-- scripts/walker_roslaunch -->
  <test_depend>rosunit</test_depend>
  <test_depend>sensor_msgs</test_depend>  <!-- test_message_bounds -->
  <test_depend>walker_msgs</test_depend>  <!-- fuzz/fuzz_bounds.cpp -->
</package>
