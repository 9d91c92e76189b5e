cmake_minimum_required(VERSION 3.10)
project(walker_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ROS components are for the controller node only; the law library uses none of them.
find_package(catkin REQUIRED COMPONENTS
  diagnostic_updater
  geometry_msgs
  dynamic_reconfigure
  nodelet
  pluginlib
  roscpp
  sensor_msgs
  tf2_ros
  visualization_msgs
  walker_msgs
  walker_ros_utils
)
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED)

generate_dynamic_reconfigure_options(cfg/Controller.cfg)

# The exported libraries (the law, the URDF reader and the gait estimator) and the installed headers use no ROS, so
# no CATKIN_DEPENDS: walker_control_LIBRARIES is those three and urdfdom, without roscpp, nodelet
# or tf2 (tools/check-ros-free-links.py checks). The node's headers (include/walker_control/ros/)
# are the plugin's own, not installed; the node's ROS dependencies are build and exec depends.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES walker_control_law walker_control_urdf walker_control_gait
  DEPENDS urdfdom
)

# The ROS-free law: shared by the controller node, the simulator's tools and the tests; with the
# joints' plausibility check (joint_plausibility.h), the controller's and the driver's, and the
# heel- and knee-strike detection from the encoders (gait_detection.h), the gait estimator's and
# walker_analysis fit --bag's.
# The ROS-free libraries take walker_ros_utils' headers alone (angles.h), not ${catkin_INCLUDE_DIRS},
# which would put roscpp's on their path: catkin_lint's duplicate-path warning does not apply.
#catkin_lint: ignore duplicate_include_path
add_library(walker_control_law src/gait_detection.cpp src/joint_plausibility.cpp
  src/self_excitation_law.cpp)
target_include_directories(walker_control_law PUBLIC include)
target_include_directories(walker_control_law SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_options(walker_control_law PRIVATE -Wall -Wextra)

# The URDF's safe reading (urdfdom, no ROS, no law): the limits on its text before urdfdom parses
# it (xml_limits.h: also the simulator's URDF reader's), the knee stoppers and the joint limits
# (the controller's and the driver's: the calibration pose, the plausibility checks), the
# transforms its joints make (walker_state_publisher).
add_library(walker_control_urdf src/xml_limits.cpp src/knee_stoppers.cpp src/joint_transforms.cpp)
target_include_directories(walker_control_urdf PUBLIC include)
target_include_directories(walker_control_urdf PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(walker_control_urdf ${urdfdom_LIBRARIES})
target_compile_options(walker_control_urdf PRIVATE -Wall -Wextra)

# The gait estimator (ROS-free): the heel and knee strikes with their step figures, the state from
# the knees (walker_gait_estimator's logic; walker_sim's and walker_emulator's tests).
add_library(walker_control_gait src/gait_estimator.cpp)
target_include_directories(walker_control_gait PUBLIC include PRIVATE ${walker_ros_utils_INCLUDE_DIRS})
target_link_libraries(walker_control_gait walker_control_urdf walker_control_law)
target_compile_options(walker_control_gait PRIVATE -Wall -Wextra)

install(TARGETS walker_control_law walker_control_urdf walker_control_gait
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
  PATTERN ros EXCLUDE)
# genmsg and dynamic_reconfigure install the .pyc files compiled in the devel space, which name
# it: compile the installed modules again, naming where they are installed (under $DESTDIR).
#catkin_lint: ignore_once env_var
install(CODE "execute_process(COMMAND \"${PYTHON_EXECUTABLE}\" -m compileall -q -f
  -d \"\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}\"
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}\")")

# ---- The controller node: ControllerNodelet (plugin) and walker_control_node (its Loader).
add_library(walker_control_nodelet
  src/ros/controller_logic.cpp
  src/ros/controller_nodelet.cpp
  src/ros/controller_params.cpp
  src/ros/gait_estimator_logic.cpp
  src/ros/gait_estimator_nodelet.cpp
  src/ros/gait_estimator_params.cpp
  src/ros/joint_state_reader.cpp
)
target_include_directories(walker_control_nodelet PUBLIC include)
target_include_directories(walker_control_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_control_nodelet walker_control_gait walker_control_urdf walker_control_law
  ${catkin_LIBRARIES})
target_compile_options(walker_control_nodelet PRIVATE -Wall -Wextra)
add_dependencies(walker_control_nodelet ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

# walker_state_publisher: the suite's robot_state_publisher (TF of the legs from the state source's
# /joint_states only, through walker_ros_utils' guarded subscription).
add_executable(walker_state_publisher src/ros/state_publisher_node.cpp)
target_include_directories(walker_state_publisher PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_state_publisher walker_control_urdf ${catkin_LIBRARIES})
target_compile_options(walker_state_publisher PRIVATE -Wall -Wextra)
add_dependencies(walker_state_publisher ${catkin_EXPORTED_TARGETS})

add_executable(walker_control_node src/ros/controller_node.cpp)
target_include_directories(walker_control_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_control_node ${catkin_LIBRARIES})
target_compile_options(walker_control_node PRIVATE -Wall -Wextra)
# walker_gait_estimator: the GaitEstimatorNodelet's Loader.
add_executable(walker_gait_estimator src/ros/gait_estimator_node.cpp)
target_include_directories(walker_gait_estimator PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(walker_gait_estimator ${catkin_LIBRARIES})
target_compile_options(walker_gait_estimator PRIVATE -Wall -Wextra)
# ROS_INFO & co. carry __FILE__: relative to the workspace, so that the installed binaries name
# no path of the machine that built them (tools/install-test.sh checks).
foreach(_target ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_node walker_state_publisher
    walker_gait_estimator)
  target_compile_options(${_target} PRIVATE
    -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/= -fmacro-prefix-map=${CMAKE_BINARY_DIR}/=
    -fmacro-prefix-map=${CATKIN_DEVEL_PREFIX}/=)
endforeach()

install(TARGETS walker_control_node walker_control_nodelet walker_state_publisher
  walker_gait_estimator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# launch/common.launch: robot_description, robot_state_publisher and this controller, what the
# simulation (walker_sim.launch) and the hardware launch (walker_driver's hardware.launch) share.
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # libFuzzer (walker_ros_utils' walker_add_fuzz_test): the JointState messages and reconfigure
  # values the controller accepts, through its checks (controller_logic.h) and the law.
  walker_add_fuzz_test(NAME inputs FUZZER fuzz/fuzz_controller_inputs.cpp
    SOURCES src/joint_plausibility.cpp src/self_excitation_law.cpp src/xml_limits.cpp
      src/ros/controller_logic.cpp src/ros/joint_state_reader.cpp
    INCLUDES include ${walker_ros_utils_INCLUDE_DIRS}
    LIBS rostime roscpp_serialization urdfdom_model console_bridge)

  catkin_add_gtest(test_self_excitation_law test/test_self_excitation_law.cpp test/gtest_main.cpp)
  target_link_libraries(test_self_excitation_law walker_control_law)

  # The limits on URDF text and files before urdfdom parses them.
  catkin_add_gtest(test_xml_limits test/test_xml_limits.cpp test/gtest_main.cpp)
  target_include_directories(test_xml_limits PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_xml_limits walker_control_urdf)

  # walker_state_publisher's transforms against KDL's (robot_state_publisher's) for the URDFs.
  find_package(kdl_parser REQUIRED)
  find_package(orocos_kdl REQUIRED)
  catkin_add_gtest(test_joint_transforms test/test_joint_transforms.cpp test/gtest_main.cpp)
  target_include_directories(test_joint_transforms PRIVATE ${kdl_parser_INCLUDE_DIRS}
    ${orocos_kdl_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(test_joint_transforms walker_control_urdf ${kdl_parser_LIBRARIES}
    ${orocos_kdl_LIBRARIES})
  target_compile_definitions(test_joint_transforms PRIVATE
    WALKER_DESCRIPTION_DIR="${PROJECT_SOURCE_DIR}/../walker_description")

  # The controller node's logic without a master: message validation, pairing, the law.
  catkin_add_gtest(test_controller_logic test/test_controller_logic.cpp)
  target_include_directories(test_controller_logic PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_controller_logic walker_control_nodelet ${catkin_LIBRARIES})

  # The parameter table: sane entries, config/controller.yaml's values are its defaults, README.md
  # holds it, and a bad value of every entry stops walker_control_node with its full name and range.
  find_package(rostest REQUIRED)
  add_executable(test_controller_params test/test_controller_params.cpp)
  target_include_directories(test_controller_params PRIVATE ${GTEST_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_controller_params walker_control_nodelet ${GTEST_LIBRARIES} ${catkin_LIBRARIES})
  target_compile_definitions(test_controller_params PRIVATE
    WALKER_CONTROL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(test_controller_params PROPERTIES EXCLUDE_FROM_ALL TRUE)
  if(TARGET tests)
    add_dependencies(tests test_controller_params)
  endif()
  add_rostest(test/controller_params.test DEPENDENCIES test_controller_params walker_control_node)

  # The gait estimator's detection (a stream against the batch) and its logic's refusals.
  catkin_add_gtest(test_gait_estimator test/test_gait_estimator.cpp test/gtest_main.cpp)
  target_include_directories(test_gait_estimator PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_gait_estimator walker_control_nodelet ${catkin_LIBRARIES})
  target_compile_definitions(test_gait_estimator PRIVATE
    WALKER_DESCRIPTION_DIR="${PROJECT_SOURCE_DIR}/../walker_description")

  # walker_gait_estimator's parameter table, as the controller's (test_controller_params).
  add_executable(test_gait_estimator_params test/test_gait_estimator_params.cpp)
  target_include_directories(test_gait_estimator_params PRIVATE ${GTEST_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_gait_estimator_params walker_control_nodelet ${GTEST_LIBRARIES} ${catkin_LIBRARIES})
  target_compile_definitions(test_gait_estimator_params PRIVATE
    WALKER_CONTROL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(test_gait_estimator_params PROPERTIES EXCLUDE_FROM_ALL TRUE)
  if(TARGET tests)
    add_dependencies(tests test_gait_estimator_params)
  endif()
  add_rostest(test/gait_estimator_params.test DEPENDENCIES test_gait_estimator_params
    walker_gait_estimator)
endif()
