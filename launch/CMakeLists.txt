cmake_minimum_required(VERSION 3.10)
project(walker_launch NONE)

find_package(catkin REQUIRED)

catkin_package()

install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)

  # System tests, Python unittests without a rostest master (rosunit writes their JUnit results):
  # bad_model (model:= that is not a walker model: one line, no master, in every launch file that
  # takes it), master_restart (its own master, killed and started again: the simulator, the
  # controller, the driver and the emulator say so and register again).
  foreach(_test bad_model:180 master_restart:420)
    string(REPLACE ":" ";" _test "${_test}")
    list(GET _test 0 _name)
    list(GET _test 1 _limit)
    set(_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-${_name}.xml")
    catkin_run_tests_target(rosunit ${_name} rosunit-${_name}.xml
      COMMAND "timeout --signal=TERM --kill-after=30 ${_limit} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_${_name}.py --gtest_output=xml:${_xml}")
  endforeach()

  # fit_emulated_bag: the emulator walks hidden parameters (test/data/walker_uniform_hidden.urdf
  # and a rotor), a bag of the driver's /joint_states, walker_analysis fit recovers them.
  find_package(rostest REQUIRED)
  add_rostest(test/fit_emulated_bag.test)
endif()
