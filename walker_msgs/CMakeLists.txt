cmake_minimum_required(VERSION 3.10)
project(walker_msgs)

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs
  message_generation
  std_msgs
)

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
