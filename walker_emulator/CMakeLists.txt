cmake_minimum_required(VERSION 3.10)
project(walker_emulator)

if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ROS components are for the node (src/ros/), the benchmark and the rostests only: the device and
# robot libraries use none of them.
find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  roscpp
  sensor_msgs
  std_msgs
  std_srvs
  tf2_ros
  walker_control
  walker_driver
  walker_msgs
  walker_ros_utils
  walker_sim
)
find_package(Threads REQUIRED)

# No CATKIN_DEPENDS: the exported libraries (the device and the robot) are ROS-free.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_device ${PROJECT_NAME}_robot
)

include_directories(include)
# walker_driver's and walker_control's libraries alone, not the ROS libraries their package
# variables carry beside them: walker_driver_protocol (the frames DeviceLogic reads and writes),
# walker_driver_core (the pty and SerialLink, for the node), walker_control_law (JointAngles).
set(WALKER_DRIVER_PROTOCOL_LIBRARY ${walker_driver_LIBRARIES})
list(FILTER WALKER_DRIVER_PROTOCOL_LIBRARY INCLUDE REGEX "walker_driver_protocol")
set(WALKER_DRIVER_CORE_LIBRARY ${walker_driver_LIBRARIES})
list(FILTER WALKER_DRIVER_CORE_LIBRARY INCLUDE REGEX "walker_driver_core")
# walker_sim's ROS-free libraries alone (walker_sim_LIBRARIES also carries its message library).
set(WALKER_SIM_PLANT_LIBRARIES ${walker_sim_LIBRARIES})
list(FILTER WALKER_SIM_PLANT_LIBRARIES INCLUDE REGEX "walker_sim_(core|closed_loop|urdf)")

# walker_emulator_device: the device side of walker_driver's protocol (DeviceLogic: the
# emulator's firmware), on the protocol library alone.
add_library(${PROJECT_NAME}_device src/device_logic.cpp)
target_include_directories(${PROJECT_NAME}_device PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_device ${WALKER_DRIVER_PROTOCOL_LIBRARY})
target_compile_options(${PROJECT_NAME}_device PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# walker_emulator_robot: the robot behind the emulated device (walker_sim's core + encoders).
add_library(${PROJECT_NAME}_robot src/emulated_robot.cpp)
target_include_directories(${PROJECT_NAME}_robot PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_robot ${PROJECT_NAME}_device ${WALKER_SIM_PLANT_LIBRARIES})
target_compile_options(${PROJECT_NAME}_robot PRIVATE -Wall -Wextra -Wshadow)

# The node walker_emulator: a thin roscpp wrapper.
add_executable(${PROJECT_NAME} src/ros/emulator_node.cpp src/ros/emulator_options.cpp)
target_include_directories(${PROJECT_NAME} PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME} ${PROJECT_NAME}_robot ${WALKER_DRIVER_CORE_LIBRARY}
  ${catkin_LIBRARIES} Threads::Threads)
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra)
add_dependencies(${PROJECT_NAME} ${catkin_EXPORTED_TARGETS})
# ROS_INFO & co. carry __FILE__: relative to the workspace, so that the installed binaries name
# no path of the machine that built them (tools/install-test.sh checks).
target_compile_options(${PROJECT_NAME} PRIVATE
  -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/= -fmacro-prefix-map=${CMAKE_BINARY_DIR}/=
  -fmacro-prefix-map=${CATKIN_DEVEL_PREFIX}/=)

# The driver's latency and CPU figures at 1 kHz over a pty (a master of its own, walker_driver's
# node, this package's device and a controller stand-in): `make bench` runs it.
add_executable(walker_driver_latency_bench bench/driver_latency_bench.cpp)
target_include_directories(walker_driver_latency_bench PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_driver_latency_bench ${PROJECT_NAME}_device
  ${WALKER_DRIVER_CORE_LIBRARY} ${catkin_LIBRARIES} Threads::Threads)
add_dependencies(walker_driver_latency_bench ${catkin_EXPORTED_TARGETS})
if(TARGET walker_driver_node)  # it runs walker_driver's node (the same workspace)
  add_dependencies(walker_driver_latency_bench walker_driver_node)
endif()

install(TARGETS walker_driver_latency_bench ${PROJECT_NAME}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(TARGETS ${PROJECT_NAME}_device ${PROJECT_NAME}_robot
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  set(WALKER_URDF_DIR "${PROJECT_SOURCE_DIR}/../walker_description/urdf")

  # The device side (the emulator's firmware), one TEST per rule.
  catkin_add_gtest(${PROJECT_NAME}_device_test test/gtest_main.cpp test/test_device_logic.cpp)
  target_include_directories(${PROJECT_NAME}_device_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_device_test ${PROJECT_NAME}_device
    ${WALKER_DRIVER_PROTOCOL_LIBRARY})

  # Driver core + device + emulated robot in one process, no ROS: the whole chain.
  catkin_add_gtest(${PROJECT_NAME}_emulation_test test/gtest_main.cpp test/test_emulation_chain.cpp)
  target_include_directories(${PROJECT_NAME}_emulation_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_emulation_test ${PROJECT_NAME}_robot
    ${WALKER_DRIVER_CORE_LIBRARY} ${WALKER_SIM_PLANT_LIBRARIES} ${walker_control_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_emulation_test PRIVATE
    WALKER_URDF_DIR="${WALKER_URDF_DIR}")

  # The node's parameter table against config/emulator.yaml and README.md (no ROS).
  catkin_add_gtest(${PROJECT_NAME}_param_tables_test test/gtest_main.cpp test/test_param_tables.cpp)
  target_include_directories(${PROJECT_NAME}_param_tables_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_definitions(${PROJECT_NAME}_param_tables_test PRIVATE
    WALKER_EMULATOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The table holds the model registry's rows (walker_sim_closed_loop).
  target_link_libraries(${PROJECT_NAME}_param_tables_test ${WALKER_SIM_PLANT_LIBRARIES})

  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # Hardware in the loop: this emulator + walker_driver's driver + the unchanged controller
  # (rostest, one .test per behaviour, each with its time limit).
  find_package(rostest REQUIRED)
  add_executable(${PROJECT_NAME}_hil_test test/hil/hil_test.cpp test/hil/hil_test_commands.cpp)
  target_include_directories(${PROJECT_NAME}_hil_test PRIVATE ${catkin_INCLUDE_DIRS}
    ${GTEST_INCLUDE_DIRS})
  # (walker_sim_closed_loop: the emulator's parameter table holds the model registry's rows.)
  target_link_libraries(${PROJECT_NAME}_hil_test ${catkin_LIBRARIES} ${GTEST_LIBRARIES}
    Threads::Threads)
  add_dependencies(${PROJECT_NAME}_hil_test ${catkin_EXPORTED_TARGETS})
  add_dependencies(tests ${PROJECT_NAME}_hil_test)
  set(_hil_dependencies ${PROJECT_NAME} ${PROJECT_NAME}_hil_test)
  if(TARGET walker_driver_node)  # walker_driver's node, the system under test
    list(APPEND _hil_dependencies walker_driver_node)
  endif()
  if(TARGET walker_gait_estimator)  # walker_control's, started by walker_driver's hardware.launch
    list(APPEND _hil_dependencies walker_gait_estimator)
  endif()
  foreach(t hil_walk hil_corrupt_bytes hil_disconnect hil_services
      hil_bad_parameters hil_controller_killed hil_section5 hil_section5_k7 hil_identified_k7
      hil_hostile_stamp hil_second_publisher hil_estop_release hil_encoder_fault
      hil_gait_estimator hil_gait_estimator_imu)
    add_rostest(test/hil/${t}.test DEPENDENCIES ${_hil_dependencies})
  endforeach()
  # rviz under Xvfb: the gait view of the emulated robot, from walker_gait_estimator alone.
  add_rostest(test/hil/hil_rviz_gait_view.test DEPENDENCIES ${_hil_dependencies})
endif()
