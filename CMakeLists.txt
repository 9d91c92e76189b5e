# The repository root is a catkin source space; this file makes it a catkin workspace:
#
#   cmake -S . -B build -DPYTHON_EXECUTABLE=/usr/bin/python3 && cmake --build build
#
# (what `make` runs). It does what catkin's own workspace CMakeLists.txt (toplevel.cmake) does,
# found wherever catkin is installed. When the repository is cloned into ~/catkin_ws/src/<name>,
# catkin_make uses the workspace's src/CMakeLists.txt and never reads this file; when the
# repository itself is a workspace's src/, catkin_make uses this file. (catkin writes
# CATKIN_IGNORE into the build directory, so build/ inside the tree is not searched for packages.)
cmake_minimum_required(VERSION 3.10)
project(walker_workspace NONE)  # toplevel.cmake declares the real project

# catkin's Python modules live in Debian's interpreter, not in another python3 on PATH.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter with catkin's modules")
endif()

# Find catkin's toplevel.cmake: the prefixes on CMAKE_PREFIX_PATH (the variable or the
# environment, e.g. from a sourced setup.bash), then Debian's /usr and /opt/ros/<distro>.
set(_walker_catkin_dirs)
string(REPLACE ":" ";" _walker_env_prefixes "$ENV{CMAKE_PREFIX_PATH}")
file(GLOB _walker_opt_ros_prefixes LIST_DIRECTORIES true /opt/ros/*)
foreach(_prefix ${CMAKE_PREFIX_PATH} ${_walker_env_prefixes} /usr ${_walker_opt_ros_prefixes})
  list(APPEND _walker_catkin_dirs "${_prefix}/share/catkin/cmake")
endforeach()
find_file(CATKIN_TOPLEVEL_CMAKE toplevel.cmake PATHS ${_walker_catkin_dirs} NO_DEFAULT_PATH)
if(NOT CATKIN_TOPLEVEL_CMAKE)
  message(FATAL_ERROR
    "catkin's toplevel.cmake was not found in: ${_walker_catkin_dirs}\n"
    "Install the Debian packages first (make deps, or see debian-packages.txt), "
    "or source a ROS setup.bash.")
endif()
message(STATUS "walker: catkin workspace from ${CATKIN_TOPLEVEL_CMAKE}")

# catkin caches the devel space's environment (catkin_generated/setup_cached.sh, which every
# run_tests command runs under) when it configures, and adds only the directories that exist
# then. On a fresh build tree the Python and library directories do not exist yet, so the
# cache would set PYTHONPATH='' and the Python rostests could not import walker_msgs.
if(DEFINED CATKIN_DEVEL_PREFIX)
  set(_walker_devel "${CATKIN_DEVEL_PREFIX}")
else()
  set(_walker_devel "${CMAKE_BINARY_DIR}/devel")
endif()
file(MAKE_DIRECTORY "${_walker_devel}/lib/python3/dist-packages" "${_walker_devel}/lib/pkgconfig")

include("${CATKIN_TOPLEVEL_CMAKE}")
