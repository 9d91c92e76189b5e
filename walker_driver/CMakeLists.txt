cmake_minimum_required(VERSION 3.10)
project(walker_driver)

if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ROS components are for the nodes (src/ros/) only: the protocol and driver-core libraries use
# none of them.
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
  walker_msgs
  walker_ros_utils
)
# No simulator: the emulated robot, its device and what runs the driver against it (the
# hardware-in-the-loop rostests, the latency benchmark) are walker_emulator's, which depends on
# this package (test/test_node_links.cpp holds the driver node to no walker_sim and no Ceres).
find_package(benchmark QUIET)
find_package(Threads REQUIRED)

# No CATKIN_DEPENDS: the exported libraries (the protocol and the driver core) are ROS-free.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_protocol ${PROJECT_NAME}_core
)

# walker_driver_protocol: the ROS-free link protocol (doc/protocol.md): COBS + CRC-16 framing,
# encoder, decoder, unit conversions.
set(WALKER_DRIVER_PROTOCOL_SOURCES
  src/cobs.cpp
  src/crc16.cpp
  src/decoder.cpp
  src/protocol.cpp
  src/units.cpp
)
# The ROS-free libraries take walker_ros_utils' headers alone (angles.h), not ${catkin_INCLUDE_DIRS},
# which would put roscpp's on their path: catkin_lint's duplicate-path warning does not apply.
#catkin_lint: ignore duplicate_include_path
# (walker_ros_utils: its header-only angles.h, the suite's kPi.)
include_directories(include ${walker_ros_utils_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_protocol ${WALKER_DRIVER_PROTOCOL_SOURCES})
target_compile_options(${PROJECT_NAME}_protocol PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow)

# Google Benchmark: encode + decode of a StateFrame, ns per frame.
if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_protocol_bench bench/protocol_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_protocol_bench ${PROJECT_NAME}_protocol benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_protocol_bench
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  )
else()
  message(STATUS "${PROJECT_NAME}: Google Benchmark not found, ${PROJECT_NAME}_protocol_bench not built")
endif()

# walker_driver_core: the host's safety state machine and conversions (DriverCore), the serial
# port, the pty and the I/O loop's link (SerialLink: the driver's, and walker_emulator's device end).
add_library(${PROJECT_NAME}_core
  src/driver_config.cpp
  src/driver_core.cpp
  src/driver_diagnostics.cpp
  src/driver_operator.cpp
  src/driver_state.cpp
  src/serial_link.cpp
  src/serial_port.cpp
)
# walker_control's law library alone (JointPlausibility, the joint checks the controller makes
# too), not the ROS libraries walker_control_LIBRARIES carries beside it.
set(WALKER_CONTROL_LAW_LIBRARY ${walker_control_LIBRARIES})
list(FILTER WALKER_CONTROL_LAW_LIBRARY INCLUDE REGEX "walker_control_law")
# catkin_INCLUDE_DIRS for walker_control's headers (walker_control_INCLUDE_DIRS is a part of
# it): driver_core.h includes walker_control/joint_plausibility.h.
target_include_directories(${PROJECT_NAME}_core PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_core ${PROJECT_NAME}_protocol ${WALKER_CONTROL_LAW_LIBRARY})
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# The node: a thin roscpp wrapper.
add_executable(${PROJECT_NAME}_node src/ros/driver_diagnostics.cpp src/ros/driver_io.cpp
  src/ros/driver_node.cpp src/ros/driver_options.cpp)
target_include_directories(${PROJECT_NAME}_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_node ${PROJECT_NAME}_core ${catkin_LIBRARIES} Threads::Threads)
target_compile_options(${PROJECT_NAME}_node PRIVATE -Wall -Wextra)
add_dependencies(${PROJECT_NAME}_node ${catkin_EXPORTED_TARGETS})
# ROS_INFO & co. carry __FILE__: relative to the workspace, so that the installed binaries name
# no path of the machine that built them (tools/install-test.sh checks).
target_compile_options(${PROJECT_NAME}_node PRIVATE
  -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/= -fmacro-prefix-map=${CMAKE_BINARY_DIR}/=
  -fmacro-prefix-map=${CATKIN_DEVEL_PREFIX}/=)

install(TARGETS ${PROJECT_NAME}_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(PROGRAMS scripts/rt_exec
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY config launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_protocol
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(FILES doc/protocol.md
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/doc
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_protocol_test
    test/gtest_main.cpp
    test/test_crc_cobs.cpp
    test/test_protocol.cpp
  )
  target_link_libraries(${PROJECT_NAME}_protocol_test ${PROJECT_NAME}_protocol)

  catkin_add_gtest(${PROJECT_NAME}_protocol_doc_test test/gtest_main.cpp test/test_protocol_doc.cpp)
  target_link_libraries(${PROJECT_NAME}_protocol_doc_test ${PROJECT_NAME}_protocol)
  target_compile_definitions(${PROJECT_NAME}_protocol_doc_test PRIVATE
    WALKER_DRIVER_PROTOCOL_MD="${PROJECT_SOURCE_DIR}/doc/protocol.md"
  )

  catkin_add_gtest(${PROJECT_NAME}_no_alloc_test test/gtest_main.cpp test/test_no_alloc.cpp)
  target_link_libraries(${PROJECT_NAME}_no_alloc_test ${PROJECT_NAME}_protocol)

  # DriverCore without ROS: one TEST per safety behaviour.
  catkin_add_gtest(${PROJECT_NAME}_core_test test/gtest_main.cpp test/test_driver_core.cpp
    test/test_driver_core_operator.cpp test/test_driver_core_plausibility.cpp)
  target_include_directories(${PROJECT_NAME}_core_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core)

  # The safety state machine's transitions and the diagnostics' summaries: one TEST per behaviour.
  catkin_add_gtest(${PROJECT_NAME}_state_machine_test test/gtest_main.cpp
    test/test_driver_state_machine.cpp)
  target_include_directories(${PROJECT_NAME}_state_machine_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_state_machine_test ${PROJECT_NAME}_core)

  # The serial port (termios, raw) on a pty and SerialLink (the I/O loop's waiting, reading and
  # reopening) over pseudo-terminals and a socketpair.
  catkin_add_gtest(${PROJECT_NAME}_serial_link_test test/gtest_main.cpp test/test_serial_link.cpp
    test/test_serial_pty.cpp)
  target_link_libraries(${PROJECT_NAME}_serial_link_test ${PROJECT_NAME}_core Threads::Threads)

  # The node's parameter table against config/driver.yaml and README.md (no ROS).
  catkin_add_gtest(${PROJECT_NAME}_param_tables_test test/gtest_main.cpp test/test_param_tables.cpp)
  target_include_directories(${PROJECT_NAME}_param_tables_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_definitions(${PROJECT_NAME}_param_tables_test PRIVATE
    WALKER_DRIVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The driver node links no simulator: no walker_sim library, no Ceres (ldd of the binary).
  catkin_add_gtest(${PROJECT_NAME}_node_links_test test/gtest_main.cpp test/test_node_links.cpp)
  add_dependencies(${PROJECT_NAME}_node_links_test ${PROJECT_NAME}_node)
  target_compile_definitions(${PROJECT_NAME}_node_links_test PRIVATE
    WALKER_DRIVER_NODE_EXE="$<TARGET_FILE:${PROJECT_NAME}_node>")

  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
  # (The hardware-in-the-loop rostests run this package's node against the emulated robot:
  # walker_emulator's test/hil/.)

  # libFuzzer: the protocol decoder (walker_ros_utils' walker_add_fuzz_test: built by clang++
  # with -fsanitize=fuzzer,address,undefined; a brief deterministic run is the test).
  walker_add_fuzz_test(NAME decoder FUZZER fuzz/fuzz_decoder.cpp SEEDER fuzz/make_seed_corpus.cpp
    SOURCES src/cobs.cpp src/crc16.cpp src/decoder.cpp src/protocol.cpp
    INCLUDES include test MAX_LEN 512)
endif()
