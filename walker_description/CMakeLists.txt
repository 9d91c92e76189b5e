cmake_minimum_required(VERSION 3.10)
project(walker_description)

find_package(catkin REQUIRED)

catkin_package()

catkin_install_python(PROGRAMS scripts/joint_state_gui
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY launch rviz urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(walker_ros_utils REQUIRED)  # its header-only angles.h

  # Every launch file resolves (packages, nodes, args).
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # Both URDFs against docs/conventions.md and the paper's Tables 1 and 2.
  catkin_add_gtest(${PROJECT_NAME}_urdf_test test/urdf_test.cpp)
  if(TARGET ${PROJECT_NAME}_urdf_test)
    set_target_properties(${PROJECT_NAME}_urdf_test PROPERTIES
      CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    target_include_directories(${PROJECT_NAME}_urdf_test SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS}
      ${walker_ros_utils_INCLUDE_DIRS})
    target_compile_definitions(${PROJECT_NAME}_urdf_test PRIVATE
      WALKER_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_options(${PROJECT_NAME}_urdf_test PRIVATE -Wall -Wextra -Werror)
    target_link_libraries(${PROJECT_NAME}_urdf_test ${urdfdom_LIBRARIES})
  endif()

  # Python unittests (rosunit writes their JUnit results).
  foreach(_test check_urdf rviz_screenshot)
    set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-${_test}.xml")
    catkin_run_tests_target(rosunit ${_test} rosunit-${_test}.xml
      COMMAND "timeout --signal=TERM --kill-after=30 540 ${CMAKE_CURRENT_SOURCE_DIR}/test/${_test}_test.py --gtest_output=xml:${_xml}"
    )
  endforeach()
endif()
