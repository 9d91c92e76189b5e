cmake_minimum_required(VERSION 3.10)
project(walker_launch)

find_package(catkin REQUIRED)

catkin_package()

install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
  # hardware.launch's emulated branch (the default checks the robot's).
  roslaunch_add_file_check(launch/hardware.launch emulated=true model=uniform USE_TEST_DEPENDENCIES)
endif()
