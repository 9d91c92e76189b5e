cmake_minimum_required(VERSION 3.10)
project(walker_launch C)

find_package(catkin REQUIRED)

catkin_package()

# libwalker_bind.so, preloaded by scripts/walker_bound (and so by walker_sim's walker_demo): every
# wildcard bind() of the processes it starts goes to one address. Not exported (nothing links
# it): it sits beside the package's programs, in lib/walker_launch/.
add_library(walker_bind MODULE src/walker_bind.c)
set_target_properties(walker_bind PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
target_compile_options(walker_bind PRIVATE -Wall -Wextra -Werror)
target_link_libraries(walker_bind ${CMAKE_DL_LIBS} pthread)

install(TARGETS walker_bind
  LIBRARY DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(PROGRAMS scripts/walker_bound scripts/walker_firewall
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# walker_roslaunch: roslaunch that exits with the status of a required node that fails.
catkin_install_python(PROGRAMS scripts/walker_roslaunch
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/common.launch USE_TEST_DEPENDENCIES)
  roslaunch_add_file_check(launch/record.launch USE_TEST_DEPENDENCIES)
  # libwalker_bind.so and walker_bound; walker_firewall in network namespaces of its own (root;
  # skipped otherwise). rosunit writes the JUnit results.
  foreach(_test walker_bind walker_firewall)
    set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-${_test}.xml")
    catkin_run_tests_target(rosunit ${_test} rosunit-${_test}.xml
      COMMAND "timeout --signal=TERM --kill-after=30 300 ${CMAKE_CURRENT_SOURCE_DIR}/test/${_test}_test.py --library=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/libwalker_bind.so --gtest_output=xml:${_xml}"
      DEPENDENCIES walker_bind
    )
  endforeach()

  # hardware.launch starts walker_driver's nodes, and walker_driver builds on walker_sim, which
  # runs walker_launch's files: declaring walker_driver here would make a dependency cycle, so
  # roslaunch-check cannot resolve it. The hardware-in-the-loop rostests start it instead.
endif()
