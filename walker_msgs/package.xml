<?xml version="1.0"?>
<package format="3">
  <name>walker_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages and services of the walker suite (its public API): the hip motor torque command,
    the hybrid model's ground-truth state, gait events and the reset service; and the Python
    module walker_msgs.conventions (event names, the failure set, the joint names).
  </description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rosunit</test_depend>
</package>
