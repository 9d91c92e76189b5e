cmake_minimum_required(VERSION 3.10)
project(walker_ros_utils)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp xmlrpcpp)

# Header-only: the simulator, the controller and the driver include these.
catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS roscpp xmlrpcpp
)

install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Total arithmetic on received stamps; the one command source.
  catkin_add_gtest(test_stamp_checks test/test_stamp_checks.cpp test/gtest_main.cpp)
  target_include_directories(test_stamp_checks PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_stamp_checks ${catkin_LIBRARIES})

  # The inline and polling callback queues of the state -> command loop.
  catkin_add_gtest(test_callback_queues test/test_callback_queues.cpp)
  target_include_directories(test_callback_queues PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_callback_queues ${catkin_LIBRARIES})
endif()
