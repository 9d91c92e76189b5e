# walker_sim's analysis part: the ROS-free library walker_sim_analysis, the walker_analysis tool,
# its tests and benchmarks, and the figure script. Included by walker_sim/CMakeLists.txt after
# catkin_package(); paths are relative to walker_sim/.
find_package(Threads REQUIRED)
# Debian 12: nlohmann-json3-dev (/usr/share/cmake/nlohmann_json), libcli11-dev (/usr/share/cmake/CLI11).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
# libceres-dev (/usr/lib/cmake/Ceres): the least-squares stage of `fit`.
find_package(Ceres REQUIRED)

add_library(walker_sim_analysis
  src/analysis/report.cpp
  src/analysis/model_options.cpp
  src/analysis/swing_leg.cpp
  src/analysis/parallel.cpp
  src/analysis/studies.cpp
  src/analysis/continuation.cpp
  src/analysis/gait_statistics.cpp
  src/analysis/cli.cpp
  src/analysis/commands.cpp
  src/analysis/commands/model.cpp
  src/analysis/commands/options.cpp
  src/analysis/commands/report_values.cpp
  src/analysis/commands/swing_linear.cpp
  src/analysis/commands/swing_sim.cpp
  src/analysis/commands/limit_cycle.cpp
  src/analysis/commands/k_range.cpp
  src/analysis/commands/sweep.cpp
  src/analysis/commands/bifurcation.cpp
  src/analysis/commands/knee_torque.cpp
  src/analysis/commands/clearance.cpp
  src/analysis/commands/basin.cpp
  src/analysis/commands/timestep.cpp
  src/analysis/commands/simulate.cpp
)
target_include_directories(walker_sim_analysis PUBLIC include)
target_include_directories(walker_sim_analysis PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_sim_analysis walker_sim_gait walker_sim_closed_loop walker_sim_urdf
  walker_sim_core Threads::Threads nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(walker_sim_analysis PRIVATE -Wall -Wextra)

# `fit` and the recorded walk it fits (Ceres): a library of its own, so that walker_analysis's
# other commands start without Ceres (registerFitCommand() adds `fit` to the command table).
add_library(walker_sim_fit
  src/analysis/fit_parameters.cpp
  src/analysis/fit.cpp
  src/analysis/recorded_walk.cpp
  src/analysis/recorded_walk_data.cpp
  src/analysis/commands/fit.cpp
  src/analysis/commands/fit_bag.cpp
)
target_include_directories(walker_sim_fit PUBLIC include)
target_link_libraries(walker_sim_fit walker_sim_analysis walker_sim_gait walker_sim_closed_loop
  walker_sim_urdf walker_sim_core Threads::Threads nlohmann_json::nlohmann_json Ceres::ceres)
target_compile_options(walker_sim_fit PRIVATE -Wall -Wextra)

# The bag reader of `fit --bag` (rosbag_storage via rosbag, found by nodes.cmake, included
# before this file; sensor_msgs), for the tool and its tests only: walker_sim_analysis stays
# ROS-free and gets the reader at run time.
add_library(walker_sim_bag src/analysis/bag_walk.cpp)
target_include_directories(walker_sim_bag PRIVATE ${catkin_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS})
target_link_libraries(walker_sim_bag walker_sim_fit ${catkin_LIBRARIES} ${rosbag_LIBRARIES})
target_compile_options(walker_sim_bag PRIVATE -Wall -Wextra)

# walker_analysis maps neither Ceres nor rosbag: `fit` runs walker_analysis_fit, its sibling
# (the same tool with fit and the bag reader), through execv.
add_executable(walker_analysis src/analysis/walker_analysis_main.cpp)
# (walker_ros_utils' own_executable.h, header-only: where walker_analysis_fit is; catkin_INCLUDE_DIRS
# has walker_ros_utils' headers.)
target_include_directories(walker_analysis PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_analysis walker_sim_analysis)
add_executable(walker_analysis_fit src/analysis/walker_analysis_fit_main.cpp)
target_link_libraries(walker_analysis_fit walker_sim_fit walker_sim_bag)
add_dependencies(walker_analysis walker_analysis_fit)
foreach(_target walker_analysis walker_analysis_fit)
  target_compile_options(${_target} PRIVATE -Wall -Wextra)
  set_target_properties(${_target} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_walker_analysis
    test/analysis/test_main.cpp
    test/analysis/test_swing_leg.cpp
    test/analysis/test_gait.cpp
    test/analysis/test_commands.cpp
    test/analysis/test_gait_statistics.cpp
    test/analysis/test_fit.cpp
    test/analysis/test_paper_readings.cpp
    test/analysis/test_fit_bag.cpp
    test/analysis/test_model_registry.cpp
  )
  if(TARGET test_walker_analysis)
    target_include_directories(test_walker_analysis PRIVATE ${catkin_INCLUDE_DIRS})
    target_include_directories(test_walker_analysis PRIVATE ${rosbag_INCLUDE_DIRS})
    target_link_libraries(test_walker_analysis walker_sim_fit walker_sim_bag)
    add_dependencies(test_walker_analysis walker_analysis walker_analysis_startup_bench)
    target_compile_definitions(test_walker_analysis PRIVATE
      WALKER_ANALYSIS_EXE="$<TARGET_FILE:walker_analysis>"
      WALKER_ANALYSIS_STARTUP_BENCH_EXE="$<TARGET_FILE:walker_analysis_startup_bench>"
      WALKER_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/..")
  endif()
endif()

# Google Benchmark: rosrun walker_sim walker_analysis_bench
# find_package(benchmark) is done by walker_sim/CMakeLists.txt
if(benchmark_FOUND)
  add_executable(walker_analysis_bench test/analysis/bench_analysis.cpp)
  target_include_directories(walker_analysis_bench PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(walker_analysis_bench walker_sim_analysis benchmark::benchmark)
  set_target_properties(walker_analysis_bench PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS walker_analysis_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# walker_analysis's start-up against a bare process (no Google Benchmark: whole processes).
# It links nothing of the suite (its bare process is libc and libstdc++ only): own_executable.h is
# header-only.
add_executable(walker_analysis_startup_bench test/analysis/bench_startup.cpp)
target_include_directories(walker_analysis_startup_bench PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(walker_analysis_startup_bench PRIVATE -Wall -Wextra)
add_dependencies(walker_analysis_startup_bench walker_analysis walker_analysis_fit)
set_target_properties(walker_analysis_startup_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS walker_analysis_startup_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

catkin_install_python(PROGRAMS scripts/walker_plots
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS walker_sim_analysis walker_sim_fit walker_sim_bag walker_analysis walker_analysis_fit
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
