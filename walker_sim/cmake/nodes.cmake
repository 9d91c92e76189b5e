# walker_sim's ROS part: the SimNodelet (plugin library walker_sim_nodelet), its node
# walker_sim_node (a nodelet::Loader), the scripts (walker_demo, the suite benchmark), the
# launch files, and the rostests of the suite (test/ros/, one .test per behaviour). Included by
# walker_sim/CMakeLists.txt after catkin_package().
# pluginlib (PLUGINLIB_EXPORT_CLASS) on its own, so that catkin_LIBRARIES keeps walker_sim's components.
find_package(pluginlib REQUIRED)

# walker_sim_ros_messages: the suite's messages filled from the core's state and events
# (JointState, WalkerState, GaitEvent, the world -> base_link transform, the rviz markers' points:
# walker_ros_utils' walker_gait_markers builds them) and the world geometry they use. The
# simulator and walker_emulator both publish through it.
add_library(walker_sim_ros_messages
  src/nodes/ros_messages.cpp
  src/nodes/world_geometry.cpp
)
target_include_directories(walker_sim_ros_messages PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_sim_ros_messages walker_sim_closed_loop walker_sim_core ${catkin_LIBRARIES})
target_compile_options(walker_sim_ros_messages PRIVATE -Wall -Wextra)
add_dependencies(walker_sim_ros_messages ${catkin_EXPORTED_TARGETS})

add_library(walker_sim_nodelet
  src/nodes/sim_nodelet.cpp
  src/nodes/sim_nodelet_commands.cpp
  src/nodes/sim_nodelet_loop.cpp
  src/nodes/sim_options.cpp
  src/nodes/command_checks.cpp
)
target_include_directories(walker_sim_nodelet PRIVATE ${catkin_INCLUDE_DIRS} ${pluginlib_INCLUDE_DIRS})
# walker_sim_gait for the limit-cycle reset (nothing of walker_analysis: no CLI, no fit, no Ceres).
target_link_libraries(walker_sim_nodelet walker_sim_ros_messages walker_sim_gait walker_sim_urdf walker_sim_core ${catkin_LIBRARIES} ${pluginlib_LIBRARIES})
target_compile_options(walker_sim_nodelet PRIVATE -Wall -Wextra)
add_dependencies(walker_sim_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(walker_sim_node src/nodes/sim_node.cpp)
target_include_directories(walker_sim_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_sim_node ${catkin_LIBRARIES})
target_compile_options(walker_sim_node PRIVATE -Wall -Wextra)
# ROS_INFO & co. carry __FILE__: relative to the workspace, so that the installed binaries name
# no path of the machine that built them (tools/install-test.sh checks).
foreach(_target ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_node)
  target_compile_options(${_target} PRIVATE
    -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/= -fmacro-prefix-map=${CMAKE_BINARY_DIR}/=
    -fmacro-prefix-map=${CATKIN_DEVEL_PREFIX}/=)
endforeach()

# A recorder with deep subscriber queues (record.launch), on rosbag_storage and topic_tools.
# (rosbag brings rosbag_storage and topic_tools.)
find_package(rosbag REQUIRED)
# src/nodes/bag_path.cpp: where it may write a bag (also record.launch's check of bag:=).
add_executable(walker_record src/nodes/bag_path.cpp src/nodes/record_node.cpp)
target_include_directories(walker_record PRIVATE ${catkin_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS})
target_link_libraries(walker_record ${catkin_LIBRARIES} ${rosbag_LIBRARIES})
target_compile_options(walker_record PRIVATE -Wall -Wextra
  -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/= -fmacro-prefix-map=${CMAKE_BINARY_DIR}/=
  -fmacro-prefix-map=${CATKIN_DEVEL_PREFIX}/=)

# The bare roscpp round trip (walker_suite_bench's baseline).
add_executable(walker_pingpong src/nodes/pingpong_node.cpp)
target_include_directories(walker_pingpong PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_pingpong ${catkin_LIBRARIES})
target_compile_options(walker_pingpong PRIVATE -Wall -Wextra)

install(TARGETS walker_sim_ros_messages walker_sim_nodelet walker_sim_node walker_record walker_pingpong
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Scripts. catkin_install_python also puts relays into devel/lib/walker_sim/, which is where
# `make bench` finds walker_suite_bench.
catkin_install_python(PROGRAMS
  scripts/walker_suite_bench
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/walker_demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

find_package(roslaunch REQUIRED)  # the launch file checks
# walker_sim.launch includes walker_control's common.launch and this package's record.launch.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # libFuzzer (walker_ros_utils' walker_add_fuzz_test): the HipTorque commands and Reset requests
  # the node accepts, through its checks (command_checks.h, state_checks.h) and the core.
  walker_add_fuzz_test(NAME commands FUZZER fuzz/fuzz_sim_commands.cpp
    SOURCES src/nodes/command_checks.cpp src/parameters.cpp src/walker_model.cpp src/simulator.cpp
      src/simulator_impacts.cpp src/state_checks.cpp
    INCLUDES include ${walker_ros_utils_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS}
    LIBS rostime roscpp_serialization)

  # Unit tests of the node-side pieces (no master).
  catkin_add_gtest(test_sim_node_parts test/ros/test_sim_node_parts.cpp)
  target_compile_definitions(test_sim_node_parts PRIVATE
    WALKER_URDF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../walker_description/urdf")
  target_include_directories(test_sim_node_parts PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_sim_node_parts walker_sim_nodelet walker_sim_gait)
  # walker_record's check of a bag path (no master).
  catkin_add_gtest(test_bag_path test/ros/test_bag_path.cpp src/nodes/bag_path.cpp test/gtest_main.cpp)
  target_include_directories(test_bag_path PRIVATE ${catkin_INCLUDE_DIRS})

  # rostest nodes written in C++ (they use the core for their reference).
  add_executable(test_lockstep_walk test/ros/test_lockstep_walk.cpp)
  target_link_libraries(test_lockstep_walk walker_sim_nodelet walker_sim_gait ${GTEST_LIBRARIES} ${catkin_LIBRARIES})
  set_target_properties(test_lockstep_walk PROPERTIES EXCLUDE_FROM_ALL TRUE)
  target_include_directories(test_lockstep_walk PRIVATE ${GTEST_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  add_dependencies(tests test_lockstep_walk)

  # The parameter table against config/sim.yaml and README.md, and the node refusing each entry.
  add_executable(test_param_table test/ros/test_param_table.cpp)
  target_link_libraries(test_param_table walker_sim_nodelet ${GTEST_LIBRARIES} ${catkin_LIBRARIES})
  set_target_properties(test_param_table PROPERTIES EXCLUDE_FROM_ALL TRUE)
  target_include_directories(test_param_table PRIVATE ${GTEST_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_compile_definitions(test_param_table PRIVATE WALKER_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(tests test_param_table)
  add_rostest(test/ros/param_table.test DEPENDENCIES test_param_table walker_sim_node)

  # A foreign publisher of commands as fast as it can (command_flood, command_flood_open).
  add_executable(walker_test_flood test/ros/flood_publisher.cpp)
  target_include_directories(walker_test_flood PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(walker_test_flood ${catkin_LIBRARIES})
  add_dependencies(walker_test_flood ${catkin_EXPORTED_TARGETS})
  set_target_properties(walker_test_flood PROPERTIES EXCLUDE_FROM_ALL TRUE)
  add_dependencies(tests walker_test_flood)

  # One .test per behaviour, each with its time limit inside.
  foreach(t
      lockstep_walk lockstep_walk_nodelets lockstep_determinism estimate_walk estimate_walk_k6
      realtime_rate controller_killed malformed_inputs bad_parameters services_and_falls duration_ends
      rviz_screenshot
      hostile_stamp hostile_messages second_publisher plant_torque_limit reconfigure_refused
      lockstep_clock command_flood command_flood_open
      absurd_reset)
    add_rostest(test/ros/${t}.test DEPENDENCIES test_lockstep_walk walker_gait_reference)
  endforeach()
  # walker_ros_utils' walker_roslaunch (and walker_demo) exit with a failed required node's status.
  add_rostest(test/ros/required_exit.test)
  # The network exposure of walker_demo (it runs walker_ros_utils' walker_bound).
  add_rostest(test/ros/demo_loopback.test)
  add_rostest(test/ros/demo_netns.test)

  # record_paths: bag:= with a space, an apostrophe, a newline, a bad directory (Python unittest,
  # each launch with a master of its own on a free port; a full disk; ~1.5-3 min).
  set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-record_paths.xml")
  catkin_run_tests_target(rosunit record_paths rosunit-record_paths.xml
    COMMAND "timeout --signal=TERM --kill-after=30 480 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/test_record_paths.py --gtest_output=xml:${_xml}"
    DEPENDENCIES walker_record walker_sim_node)

  # conventions_match: the joint names, event names and failure set of the C++ code (what
  # walker_test_conventions_dump prints) are walker_msgs.conventions' (Python unittest, no master).
  add_executable(walker_test_conventions_dump test/ros/conventions_dump.cpp)
  target_include_directories(walker_test_conventions_dump PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(walker_test_conventions_dump walker_sim_core)
  add_dependencies(walker_test_conventions_dump ${catkin_EXPORTED_TARGETS})
  set_target_properties(walker_test_conventions_dump PROPERTIES EXCLUDE_FROM_ALL TRUE)
  add_dependencies(tests walker_test_conventions_dump)
  set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-conventions_match.xml")
  catkin_run_tests_target(rosunit conventions_match rosunit-conventions_match.xml
    COMMAND "timeout --signal=TERM --kill-after=30 120 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/test_conventions_match.py --dump=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/walker_test_conventions_dump --gtest_output=xml:${_xml}"
    DEPENDENCIES walker_test_conventions_dump)

  # bad_model and master_restart, which start the hardware launch too, are walker_launch's tests.
  # The scripts' Python unittests (test/scripts/, no master; rosunit's JUnit results):
  # demo_environment (walker_demo refusing IPv6 addresses; ~1 s), network_namespace_skips
  # (walker_ros_utils' walker_firewall and demo_netns where `ip netns add` is refused; ~3 s).
  # (walker_bag_report's tests and bag_record are walker_analysis's.)
  foreach(_test demo_environment:120 network_namespace_skips:120)
    string(REPLACE ":" ";" _test "${_test}")
    list(GET _test 0 _name)
    list(GET _test 1 _limit)
    set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-${_name}.xml")
    catkin_run_tests_target(rosunit ${_name} rosunit-${_name}.xml
      COMMAND "timeout --signal=TERM --kill-after=30 ${_limit} ${CMAKE_CURRENT_SOURCE_DIR}/test/scripts/test_${_name}.py --gtest_output=xml:${_xml}")
  endforeach()
endif()
