# Writes OUTPUT (walker_analysis's build_info.h): the package.xml version VERSION and the git
# commit the source tree SOURCE_DIR is at (`git describe --always --dirty --abbrev=12`), or
# "unknown" when there is no git or the tree is not a git checkout of its own (a tarball, an
# export inside another repository). Run at every build (cmake -P): configure_file leaves the file
# untouched when nothing changed, so a new commit recompiles provenance.cpp alone.
set(_commit "unknown")
find_program(_git git)
if(_git)
  execute_process(COMMAND "${_git}" -C "${SOURCE_DIR}" rev-parse --show-toplevel
    RESULT_VARIABLE _top_status OUTPUT_VARIABLE _top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  get_filename_component(_expected "${SOURCE_DIR}/.." REALPATH)
  if(_top_status EQUAL 0)
    get_filename_component(_top "${_top}" REALPATH)
  endif()
  if(_top_status EQUAL 0 AND _top STREQUAL _expected)
    execute_process(COMMAND "${_git}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
      RESULT_VARIABLE _status OUTPUT_VARIABLE _described OUTPUT_STRIP_TRAILING_WHITESPACE
      ERROR_QUIET)
    if(_status EQUAL 0 AND NOT _described STREQUAL "")
      set(_commit "${_described}")
    endif()
  endif()
endif()
set(WALKER_ANALYSIS_VERSION "${VERSION}")
set(WALKER_ANALYSIS_GIT_COMMIT "${_commit}")
configure_file("${SOURCE_DIR}/cmake/build_info.h.in" "${OUTPUT}" @ONLY)
