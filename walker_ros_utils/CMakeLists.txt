cmake_minimum_required(VERSION 3.10)
project(walker_ros_utils)

# scripts/fuzz_target.sh builds the suite's fuzz targets from the source tree (walker_add_fuzz_test,
# cmake/walker_fuzz-extras.cmake): a developer tool, not installed.
#catkin_lint: ignore uninstalled_script

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp xmlrpcpp geometry_msgs visualization_msgs)

# Most helpers are header-only. Three libraries: walker_message_bounds (ROS-free: a serialised
# message checked against its layout and limits before it is built; also for bag readers),
# walker_ros_utils (roscpp: the subscription that connects only to accepted
# publishers and checks every message; the status a node's process exits with) and
# walker_gait_markers (visualization_msgs: the rviz gait view's markers, the simulator's and the
# gait estimator's). libwalker_bind.so is preloaded by walker_bound, never
# linked: not exported.
#catkin_lint: ignore missing_export_lib
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES walker_message_bounds walker_ros_utils walker_gait_markers
  CATKIN_DEPENDS roscpp xmlrpcpp geometry_msgs visualization_msgs
  CFG_EXTRAS walker_fuzz-extras.cmake
)

add_library(walker_message_bounds src/message_bounds.cpp)
target_include_directories(walker_message_bounds PUBLIC include)
target_compile_options(walker_message_bounds PRIVATE -Wall -Wextra)

add_library(walker_ros_utils src/guarded_subscription.cpp src/process_exit.cpp)
target_include_directories(walker_ros_utils PUBLIC include PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(walker_ros_utils PRIVATE -Wall -Wextra)
target_link_libraries(walker_ros_utils walker_message_bounds ${catkin_LIBRARIES})
# The rviz gait view's markers from points in their frame (messages only: no node handle).
add_library(walker_gait_markers src/gait_markers.cpp)
target_include_directories(walker_gait_markers PUBLIC include PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(walker_gait_markers PRIVATE -Wall -Wextra)
target_link_libraries(walker_gait_markers ${catkin_LIBRARIES})
add_dependencies(walker_gait_markers ${catkin_EXPORTED_TARGETS})
# ROS_INFO & co. carry __FILE__: relative to the workspace, so that the installed libraries name
# no path of the machine that built them (tools/install-test.sh checks).
foreach(_target walker_message_bounds walker_ros_utils)
  target_compile_options(${_target} PRIVATE
    -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/= -fmacro-prefix-map=${CMAKE_BINARY_DIR}/=
    -fmacro-prefix-map=${CATKIN_DEVEL_PREFIX}/=)
endforeach()

install(TARGETS walker_message_bounds walker_ros_utils walker_gait_markers
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
# The test support (param_table_checks.h: the parameter tables' checks; temp_dir.h) serves the
# workspace's tests from the source tree and is not installed as API.
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
  PATTERN "param_table_checks.h" EXCLUDE
  PATTERN "temp_dir.h" EXCLUDE)

# libwalker_bind.so, preloaded by scripts/walker_bound (and so by walker_sim's walker_demo): every
# wildcard bind() of the processes it starts goes to one address. Not exported (nothing links
# it): it sits beside the package's programs, in lib/walker_ros_utils/.
add_library(walker_bind MODULE src/walker_bind.c)
set_target_properties(walker_bind PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
target_compile_options(walker_bind PRIVATE -Wall -Wextra -Werror)
target_link_libraries(walker_bind ${CMAKE_DL_LIBS} pthread)

install(TARGETS walker_bind
  LIBRARY DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# walker_bound (every listening socket on one address), walker_firewall (nftables: only listed
# peers over the robot's link).
install(PROGRAMS scripts/walker_bound scripts/walker_firewall
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# walker_roslaunch: roslaunch that exits with the status of a required node that fails.
catkin_install_python(PROGRAMS scripts/walker_roslaunch
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # Total arithmetic on received stamps; the one command source.
  catkin_add_gtest(test_stamp_checks test/test_stamp_checks.cpp test/gtest_main.cpp)
  target_include_directories(test_stamp_checks PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_stamp_checks ${catkin_LIBRARIES})

  # own_executable.h: the running program's directory (/proc/self/exe), a copy's and a link's.
  catkin_add_gtest(test_own_executable test/test_own_executable.cpp)
  target_include_directories(test_own_executable PRIVATE include)
  target_compile_definitions(test_own_executable PRIVATE
    WALKER_OWN_EXECUTABLE_TEST="$<TARGET_FILE:test_own_executable>")

  # A serialised message checked against its layout before it is built.
  find_package(sensor_msgs REQUIRED)
  catkin_add_gtest(test_message_bounds test/test_message_bounds.cpp test/gtest_main.cpp)
  target_include_directories(test_message_bounds PRIVATE include ${catkin_INCLUDE_DIRS}
    ${sensor_msgs_INCLUDE_DIRS})
  target_link_libraries(test_message_bounds walker_message_bounds ${catkin_LIBRARIES})

  # libFuzzer: the bounds every guarded subscription checks before a message is built; no
  # accepted message allocates beyond 16 x its size, none beyond 64 MB at all (-malloc_limit_mb).
  # walker_add_fuzz_test (cmake/walker_fuzz-extras.cmake) is exported to the other packages.
  find_package(walker_msgs REQUIRED)
  set(walker_ros_utils_SOURCE_PREFIX ${PROJECT_SOURCE_DIR})
  include(cmake/walker_fuzz-extras.cmake)
  walker_add_fuzz_test(NAME bounds FUZZER fuzz/fuzz_bounds.cpp
    SOURCES src/message_bounds.cpp INCLUDES include
    LIBS rostime roscpp_serialization MAX_LEN 4200
    FUZZER_ARGS -malloc_limit_mb=64 -rss_limit_mb=1024)
  if(TARGET walker_ros_utils_fuzz_bounds AND TARGET walker_msgs_generate_messages_cpp)
    add_dependencies(walker_ros_utils_fuzz_bounds walker_msgs_generate_messages_cpp)
  endif()

  # The gait view's markers: the floor under the stance foot with its slope, footprints, paths.
  catkin_add_gtest(test_gait_markers test/test_gait_markers.cpp test/gtest_main.cpp)
  target_link_libraries(test_gait_markers walker_gait_markers)

  # The inline and polling callback queues of the state -> command loop.
  catkin_add_gtest(test_callback_queues test/test_callback_queues.cpp)
  target_include_directories(test_callback_queues PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_callback_queues ${catkin_LIBRARIES})

  # A parameter table whose rows carry their fields, read into the options struct (no ROS).
  catkin_add_gtest(test_param_bindings test/test_param_bindings.cpp test/gtest_main.cpp)
  target_include_directories(test_param_bindings PRIVATE include)

  # libwalker_bind.so and walker_bound; walker_firewall in network namespaces of its own (root and
  # namespaces that can be made, test/network_namespaces.py: skipped with one line otherwise,
  # failed under CI=true). rosunit writes the JUnit results.
  foreach(_test walker_bind walker_firewall)
    set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-${_test}.xml")
    catkin_run_tests_target(rosunit ${_test} rosunit-${_test}.xml
      COMMAND "timeout --signal=TERM --kill-after=30 300 ${CMAKE_CURRENT_SOURCE_DIR}/test/${_test}_test.py --library=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/libwalker_bind.so --gtest_output=xml:${_xml}"
      DEPENDENCIES walker_bind
    )
  endforeach()
endif()
