cmake_minimum_required(VERSION 3.10)
project(walker_analysis)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The gait analysis on walker_sim's ROS-free core: the library walker_analysis_studies, the
# walker_analysis tool, `fit` (walker_analysis_fitting, Ceres) and its bag reader
# (walker_analysis_bag, rosbag), walker_section5_core, the tests and benchmarks, and the scripts
# walker_bag_report and walker_plots. rosbag and sensor_msgs are for the bag reader and the tests;
# walker_ros_utils for own_executable.h (header-only) and the bag reader's message bounds.
find_package(catkin REQUIRED COMPONENTS
  rosbag
  sensor_msgs
  walker_control
  walker_msgs
  walker_ros_utils
  walker_sim
)
find_package(Eigen3 REQUIRED)
find_package(Threads REQUIRED)
# Debian 12: nlohmann-json3-dev (/usr/share/cmake/nlohmann_json), libcli11-dev (/usr/share/cmake/CLI11).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
# libceres-dev (/usr/lib/cmake/Ceres): the least-squares stage of `fit`.
find_package(Ceres REQUIRED)

# No CATKIN_DEPENDS: the exported libraries (the studies, the fit) use no ROS.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES walker_analysis_studies walker_analysis_fitting
)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# walker_sim's and walker_control's ROS-free libraries alone, not the ROS libraries their package
# variables carry beside them: the core, the closed loop, the URDF reader, the gait (limit cycle,
# variational equations), the self-excitation law and walker_control's URDF limits.
set(WALKER_SIM_GAIT_LIBRARIES ${walker_sim_LIBRARIES})
list(FILTER WALKER_SIM_GAIT_LIBRARIES INCLUDE REGEX "walker_sim_(gait|closed_loop|urdf|core)")
set(WALKER_CONTROL_LAW_LIBRARIES ${walker_control_LIBRARIES})
list(FILTER WALKER_CONTROL_LAW_LIBRARIES INCLUDE REGEX "walker_control_")

# The version (package.xml) and the git commit the build came from, for --version and the JSON
# outputs' provenance: build_info.h, written at every build (cmake/build_info.cmake; unchanged, it
# keeps its time stamp), so that a new commit or an edit shows without re-configuring.
set(WALKER_ANALYSIS_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/walker_analysis/build_info.h)
add_custom_target(walker_analysis_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
    -DVERSION=${walker_analysis_VERSION} -DOUTPUT=${WALKER_ANALYSIS_BUILD_INFO}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${WALKER_ANALYSIS_BUILD_INFO}
  COMMENT "walker_analysis: version and git commit"
  VERBATIM)

add_library(walker_analysis_studies
  src/report.cpp
  src/sha256.cpp
  src/provenance.cpp
  src/commands/merge.cpp
  src/model_options.cpp
  src/swing_leg.cpp
  src/parallel.cpp
  src/studies.cpp
  src/continuation.cpp
  src/gait_statistics.cpp
  src/cli.cpp
  src/commands.cpp
  src/commands/model.cpp
  src/commands/options.cpp
  src/commands/report_values.cpp
  src/commands/swing_linear.cpp
  src/commands/swing_sim.cpp
  src/commands/limit_cycle.cpp
  src/commands/k_range.cpp
  src/commands/sweep.cpp
  src/commands/bifurcation.cpp
  src/commands/knee_torque.cpp
  src/commands/clearance.cpp
  src/commands/basin.cpp
  src/commands/timestep.cpp
  src/commands/simulate.cpp
  src/commands/section5.cpp
  src/section5.cpp
)
target_link_libraries(walker_analysis_studies ${WALKER_SIM_GAIT_LIBRARIES}
  ${WALKER_CONTROL_LAW_LIBRARIES} Threads::Threads nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(walker_analysis_studies PRIVATE -Wall -Wextra)
# provenance.cpp includes it by its path (#include WALKER_ANALYSIS_BUILD_INFO).
set_source_files_properties(src/provenance.cpp PROPERTIES
  COMPILE_DEFINITIONS "WALKER_ANALYSIS_BUILD_INFO=\"${WALKER_ANALYSIS_BUILD_INFO}\"")
add_dependencies(walker_analysis_studies walker_analysis_build_info)

# `fit` and the recorded walk it fits (Ceres): a library of its own, so that walker_analysis's
# other commands start without Ceres (registerFitCommand() adds `fit` to the command table).
add_library(walker_analysis_fitting
  src/fit_parameters.cpp
  src/fit.cpp
  src/recorded_walk.cpp
  src/recorded_walk_data.cpp
  src/commands/fit.cpp
  src/commands/fit_bag.cpp
  src/bag_steps.cpp
  src/commands/bag_steps.cpp
)
target_link_libraries(walker_analysis_fitting walker_analysis_studies ${WALKER_SIM_GAIT_LIBRARIES}
  ${WALKER_CONTROL_LAW_LIBRARIES} Threads::Threads nlohmann_json::nlohmann_json Ceres::ceres)
target_compile_options(walker_analysis_fitting PRIVATE -Wall -Wextra)

# The bag reader of `fit --bag` (rosbag_storage via rosbag; sensor_msgs), for the tool and its
# tests only: walker_analysis_studies stays ROS-free and gets the reader at run time.
add_library(walker_analysis_bag src/bag_walk.cpp)
target_link_libraries(walker_analysis_bag walker_analysis_fitting ${catkin_LIBRARIES})
target_compile_options(walker_analysis_bag PRIVATE -Wall -Wextra)
add_dependencies(walker_analysis_bag ${catkin_EXPORTED_TARGETS})

# walker_analysis maps neither Ceres nor rosbag: `fit` runs walker_analysis_fit, its sibling
# (the same tool with fit and the bag reader), through execv (walker_ros_utils' own_executable.h:
# where walker_analysis_fit is).
add_executable(walker_analysis src/walker_analysis_main.cpp)
target_link_libraries(walker_analysis walker_analysis_studies)
add_executable(walker_analysis_fit src/walker_analysis_fit_main.cpp)
target_link_libraries(walker_analysis_fit walker_analysis_fitting walker_analysis_bag)
add_dependencies(walker_analysis walker_analysis_fit)

# Section 5 on the core alone (no ROS): does the robot walk at k = 7 on 0.8 deg with the 0.94
# heel-strike factor and the eq.-(10) estimate, and from which starts.
add_executable(walker_section5_core src/section5_core.cpp)
target_link_libraries(walker_section5_core walker_analysis_studies ${WALKER_SIM_GAIT_LIBRARIES}
  ${WALKER_CONTROL_LAW_LIBRARIES})

foreach(_target walker_analysis walker_analysis_fit walker_section5_core)
  target_compile_options(${_target} PRIVATE -Wall -Wextra)
  set_target_properties(${_target} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_walker_analysis
    test/test_main.cpp
    test/test_swing_leg.cpp
    test/test_gait.cpp
    test/test_commands.cpp
    test/test_gait_statistics.cpp
    test/test_fit.cpp
    test/test_paper_readings.cpp
    test/test_fit_bag.cpp
    test/test_bag_steps.cpp
    test/test_model_registry.cpp
    test/test_provenance.cpp
  )
  if(TARGET test_walker_analysis)
    target_link_libraries(test_walker_analysis walker_analysis_fitting walker_analysis_bag)
    add_dependencies(test_walker_analysis walker_analysis walker_analysis_startup_bench)
    target_compile_definitions(test_walker_analysis PRIVATE
      WALKER_ANALYSIS_EXE="$<TARGET_FILE:walker_analysis>"
      WALKER_ANALYSIS_STARTUP_BENCH_EXE="$<TARGET_FILE:walker_analysis_startup_bench>"
      WALKER_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/..")
  endif()

  # walker_section5_core's refusals of bad step counts and numbers (it runs beside the test).
  # (and `walker_analysis section5` against it).
  catkin_add_gtest(test_section5_core test/test_section5_core.cpp test/gtest_main.cpp)
  if(TARGET test_section5_core)
    target_link_libraries(test_section5_core walker_analysis_studies)
    add_dependencies(test_section5_core walker_section5_core)
  endif()

  # The scripts' Python unittests (test/scripts/, no master; rosunit's JUnit results):
  # bag_report_errors (walker_bag_report on bad bags, outputs and options; ~45 s),
  # bag_report_events (every GaitEvent type named, every failure a fall; ~2 s),
  # bag_report_geometry (the stick figure's link lengths from `walker_analysis model`; ~5 s),
  # bag_report_figures (--format, the phase plane's and the stick figure's make-up; ~5 s),
  # bag_report_joint_states (a bag without gait events: its steps from /joint_states through
  # `walker_analysis bag-steps`, against the simulator's; ~20 s; the five share
  # test/scripts/bag_report_support.py: the script's run, the bags they write);
  # plots (walker_plots: --only, --format, what its figures are made of; ~30 s).
  foreach(_test bag_report_errors:360 bag_report_events:120 bag_report_geometry:120 bag_report_figures:120
          bag_report_joint_states:120
          plots:300)
    string(REPLACE ":" ";" _test "${_test}")
    list(GET _test 0 _name)
    list(GET _test 1 _limit)
    set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-${_name}.xml")
    catkin_run_tests_target(rosunit ${_name} rosunit-${_name}.xml
      COMMAND "timeout --signal=TERM --kill-after=30 ${_limit} ${CMAKE_CURRENT_SOURCE_DIR}/test/scripts/test_${_name}.py --gtest_output=xml:${_xml}"
      DEPENDENCIES walker_analysis)
  endforeach()

  # bag_record: record:=true on a lockstep walk of walker_sim.launch, the bag's report against the
  # limit cycle of walker_analysis.
  find_package(rostest REQUIRED)
  add_rostest(test/ros/bag_record.test DEPENDENCIES walker_analysis)
  # hardware_bag: a bag of the emulated robot (walker_emulator), its ground truth filtered out, with
  # and without the gait estimator's events: walker_bag_report against the ground truth (~65 s:
  # ~20 s of walking, the emulator's start, two reports of ~5 s).
  add_rostest(test/ros/hardware_bag.test DEPENDENCIES walker_analysis)
endif()

# Google Benchmark: rosrun walker_analysis walker_analysis_bench
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(walker_analysis_bench test/bench_analysis.cpp)
  target_link_libraries(walker_analysis_bench walker_analysis_studies benchmark::benchmark)
  set_target_properties(walker_analysis_bench PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS walker_analysis_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# walker_analysis's start-up against a bare process (no Google Benchmark: whole processes).
# It links nothing of the suite (its bare process is libc and libstdc++ only): own_executable.h is
# header-only.
add_executable(walker_analysis_startup_bench test/bench_startup.cpp)
target_compile_options(walker_analysis_startup_bench PRIVATE -Wall -Wextra)
add_dependencies(walker_analysis_startup_bench walker_analysis walker_analysis_fit)
set_target_properties(walker_analysis_startup_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS walker_analysis_startup_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# catkin_install_python also puts relays into devel/lib/walker_analysis/.
catkin_install_python(PROGRAMS scripts/walker_bag_report scripts/walker_plots
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS walker_analysis_studies walker_analysis_fitting walker_analysis_bag
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS walker_analysis walker_analysis_fit walker_section5_core
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# The commands users type, on PATH too: a sourced devel or install space puts its bin/ there, and
# bin/<command> is a link to lib/walker_analysis/<command> (so walker_analysis still finds
# walker_analysis_fit beside itself: /proc/self/exe names the link's target). `rosrun
# walker_analysis <command>` works as well.
# (The same list: cmake/install_command_links.cmake, run by make install.)
set(WALKER_ANALYSIS_COMMANDS walker_analysis walker_section5_core walker_bag_report walker_plots)
file(MAKE_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_BIN_DESTINATION})
foreach(_command ${WALKER_ANALYSIS_COMMANDS})
  execute_process(COMMAND ${CMAKE_COMMAND} -E create_symlink
    ../${CATKIN_PACKAGE_BIN_DESTINATION}/${_command}
    ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_BIN_DESTINATION}/${_command})
endforeach()
install(SCRIPT cmake/install_command_links.cmake)
