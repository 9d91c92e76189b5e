<?xml version="1.0"?>
<package format="3">
  <name>walker_description</name>
  <version>0.1.0</version>
  <description>
    Plain-URDF description of the three-leg self-excited walker (an inner leg and a pair of
    outer legs joined by a hip shaft; passive knees with stoppers; a hip motor): the robot as
    built (Table 2 after improvement) and the uniform-bar analytical model (Table 1), with an
    rviz viewer.
  </description>
  <maintainer email="walker@example.org">walker developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>joint_state_publisher</exec_depend>
  <exec_depend>joint_state_publisher_gui</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>urdfdom</test_depend>
  <test_depend>walker_ros_utils</test_depend>
  <test_depend>liburdfdom-tools</test_depend>
  <test_depend>imagemagick</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-psutil</test_depend>
</package>
