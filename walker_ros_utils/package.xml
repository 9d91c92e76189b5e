<?xml version="1.0"?>
<package format="3">
  <name>walker_ros_utils</name>
  <version>0.1.0</version>
  <description>ROS helpers the walker's nodes share, none of them about walking: parameter tables and their fail-fast checks, total arithmetic on received stamps, the one-command-source gate, the master watch, inline and polling callback queues, a realtime buffer. Header-only.</description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>xmlrpcpp</depend>
  <test_depend>rosunit</test_depend>
</package>
