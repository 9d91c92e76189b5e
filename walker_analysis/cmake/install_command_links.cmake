# make install: bin/<command> -> ../lib/walker_analysis/<command> for each command users type
# (CMakeLists.txt makes the same links in the devel space). DESTDIR: where make install stages the
# prefix, as tools/install-test.sh does.
set(_bin "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/bin")
file(MAKE_DIRECTORY "${_bin}")
foreach(_command walker_analysis walker_section5_core walker_bag_report walker_plots)
  message(STATUS "Installing: ${_bin}/${_command} -> ../lib/walker_analysis/${_command}")
  file(CREATE_LINK "../lib/walker_analysis/${_command}" "${_bin}/${_command}" SYMBOLIC)
endforeach()
