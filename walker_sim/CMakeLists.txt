cmake_minimum_required(VERSION 3.10)
project(walker_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ROS components are for the nodes (nodes.cmake); the core and its tools use none of them.
find_package(catkin REQUIRED COMPONENTS
  walker_control
  walker_msgs
  walker_ros_utils
  roscpp
  nodelet
  sensor_msgs
  geometry_msgs
  visualization_msgs
  rosgraph_msgs
  std_srvs
  tf2_ros
  diagnostic_updater
)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES walker_sim_core walker_sim_closed_loop walker_sim_urdf walker_sim_gait
    walker_sim_ros_messages
  CATKIN_DEPENDS walker_control walker_msgs walker_ros_utils roscpp nodelet sensor_msgs geometry_msgs
    visualization_msgs rosgraph_msgs std_srvs tf2_ros diagnostic_updater
  DEPENDS EIGEN3 urdfdom
)

# The ROS-free libraries take walker_ros_utils' headers alone (angles.h), not ${catkin_INCLUDE_DIRS},
# which would put roscpp's on their path: catkin_lint's duplicate-path warning does not apply.
#catkin_lint: ignore duplicate_include_path
# (walker_ros_utils: its header-only angles.h, the suite's kPi, under walker_sim/constants.h; no
# library of it is linked.)
include_directories(include ${EIGEN3_INCLUDE_DIRS} ${walker_ros_utils_INCLUDE_DIRS})

# walker_control's two ROS-free libraries, each alone (walker_control_LIBRARIES holds both): the
# law, and the URDF's safe reading (its text limits, xml_limits.h).
set(WALKER_CONTROL_LAW_LIBRARY ${walker_control_LIBRARIES})
list(FILTER WALKER_CONTROL_LAW_LIBRARY INCLUDE REGEX "walker_control_law")
set(WALKER_CONTROL_URDF_LIBRARY ${walker_control_LIBRARIES})
list(FILTER WALKER_CONTROL_URDF_LIBRARY INCLUDE REGEX "walker_control_urdf")

# The ROS-free hybrid-dynamics core: model, integrators, events, metrics. The hip torque is an
# input (torque_source.h): the core knows no controller and does not see walker_control.
add_library(walker_sim_core
  src/parameters.cpp
  src/walker_model.cpp
  src/simulator.cpp
  src/simulator_impacts.cpp
  src/state_checks.cpp
  src/simulation_session.cpp
)
target_compile_options(walker_sim_core PRIVATE -Wall -Wextra)

# The closed loop (ROS-free): the core driven by walker_control's law (closed_loop.h), for the
# analysis, the simulation node and the emulator. catkin_INCLUDE_DIRS is for walker_control's
# headers here and below (walker_control_INCLUDE_DIRS is a part of it).
add_library(walker_sim_closed_loop src/closed_loop.cpp src/model_registry.cpp)
target_include_directories(walker_sim_closed_loop PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_sim_closed_loop walker_sim_core ${WALKER_CONTROL_LAW_LIBRARY})
target_compile_options(walker_sim_closed_loop PRIVATE -Wall -Wextra)

# Building the model from a URDF, in its own unit (urdfdom; walker_control_urdf's xml_limits.h
# checks the text before urdfdom parses it).
add_library(walker_sim_urdf src/package_files.cpp src/urdf_loader.cpp)
target_include_directories(walker_sim_urdf PRIVATE ${catkin_INCLUDE_DIRS}
  ${urdfdom_INCLUDE_DIRS})
target_link_libraries(walker_sim_urdf walker_sim_core ${WALKER_CONTROL_URDF_LIBRARY}
  ${urdfdom_LIBRARIES})
target_compile_options(walker_sim_urdf PRIVATE -Wall -Wextra)

# The gait (ROS-free, no Ceres): the step map, the limit cycle (Newton's fixed point) and its
# Floquet multipliers by central differences and by the variational equations (gait/gait.h). The
# analysis (the walker_analysis package) builds on it, and the simulation nodelet's limit-cycle
# reset links it alone (not the analysis, its CLI and Ceres).
add_library(walker_sim_gait src/gait/gait.cpp src/gait/variational.cpp)
target_include_directories(walker_sim_gait PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_sim_gait walker_sim_closed_loop walker_sim_core)
target_compile_options(walker_sim_gait PRIVATE -Wall -Wextra)

# The rostests' reference gait (test/ros/limit_cycle_reference.py): a URDF's limit cycle as
# walker_analysis limit-cycle computes it, as JSON, on the gait library alone.
add_executable(walker_gait_reference src/gait/gait_reference_main.cpp)
target_include_directories(walker_gait_reference PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_gait_reference walker_sim_gait walker_sim_urdf walker_sim_closed_loop
  walker_sim_core)
target_compile_options(walker_gait_reference PRIVATE -Wall -Wextra)
set_target_properties(walker_gait_reference PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS walker_sim_core walker_sim_closed_loop walker_sim_urdf walker_sim_gait
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS walker_gait_reference RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

find_package(benchmark QUIET)

# The ROS nodes (thin wrappers) live in their own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/nodes.cmake)

if(benchmark_FOUND)
  add_executable(walker_sim_core_bench test/bench_core.cpp)
  target_include_directories(walker_sim_core_bench PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(walker_sim_core_bench walker_sim_closed_loop walker_sim_core
    benchmark::benchmark)
  set_target_properties(walker_sim_core_bench PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS walker_sim_core_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(orocos_kdl REQUIRED)
  set(WALKER_URDF_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../walker_description/urdf")
  catkin_add_gtest(test_walker_core
    test/test_energy.cpp
    test/test_impacts.cpp
    test/test_simulator.cpp
    test/test_outcomes.cpp
    test/test_urdf_loader.cpp
    test/test_kdl_dynamics.cpp
    test/test_no_allocation.cpp
    test/test_events.cpp
    test/test_joint_dissipation.cpp
    test/gtest_main.cpp
  )
  target_compile_definitions(test_walker_core PRIVATE WALKER_URDF_DIR="${WALKER_URDF_DIR}")
  target_include_directories(test_walker_core PRIVATE ${catkin_INCLUDE_DIRS}
    ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_walker_core walker_sim_closed_loop walker_sim_urdf walker_sim_core
    ${orocos_kdl_LIBRARIES})
  # findPackageFile: walker_description's files found at run time (source, devel, install space).
  catkin_add_gtest(test_package_files test/test_package_files.cpp test/gtest_main.cpp)
  target_link_libraries(test_package_files ${PROJECT_NAME}_urdf)
  # The simulation node's session (its states, timeouts, falls, resets) without a master.
  catkin_add_gtest(test_simulation_session test/test_simulation_session.cpp test/gtest_main.cpp)
  target_compile_definitions(test_simulation_session PRIVATE WALKER_URDF_DIR="${WALKER_URDF_DIR}")
  target_link_libraries(test_simulation_session walker_sim_urdf walker_sim_core)
endif()
