cmake_minimum_required(VERSION 3.10)
project(walker_launch)

find_package(catkin REQUIRED)

catkin_package()

install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/common.launch USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(launch/record.launch USE_TEST_DEPENDENCIES)
  # hardware.launch starts walker_driver's nodes, and walker_driver builds on walker_sim, which
  # runs walker_launch's files: declaring walker_driver here would make a dependency cycle, so
  # roslaunch-check cannot resolve it. The hardware-in-the-loop rostests start it instead.
endif()
