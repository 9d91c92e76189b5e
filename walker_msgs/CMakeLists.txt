cmake_minimum_required(VERSION 3.10)
project(walker_msgs)

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs
  message_generation
  std_msgs
)

# The walker_msgs Python package (src/walker_msgs: the conventions module) beside the generated
# walker_msgs.msg and walker_msgs.srv, in the devel and the install space.
catkin_python_setup()

add_message_files(
  FILES
  GaitEvent.msg
  HipTorque.msg
  WalkerState.msg
)

add_service_files(
  FILES
  Reset.srv
)

generate_messages(
  DEPENDENCIES
  geometry_msgs
  std_msgs
)

catkin_package(
  CATKIN_DEPENDS geometry_msgs message_runtime std_msgs
)

# genmsg and dynamic_reconfigure install the .pyc files compiled in the devel space, which name
# it: compile the installed modules again, naming where they are installed (under $DESTDIR).
#catkin_lint: ignore_once env_var
install(CODE "execute_process(COMMAND \"${PYTHON_EXECUTABLE}\" -m compileall -q -f
  -d \"\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}\"
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}\")")

if(CATKIN_ENABLE_TESTING)
  # walker_msgs.conventions names and classifies every GaitEvent constant (Python unittest, no
  # master; rosunit's JUnit results).
  set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-conventions.xml")
  catkin_run_tests_target(rosunit conventions rosunit-conventions.xml
    COMMAND "timeout --signal=TERM --kill-after=30 120 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_conventions.py --gtest_output=xml:${_xml}"
    DEPENDENCIES ${PROJECT_NAME}_generate_messages_py)
endif()
