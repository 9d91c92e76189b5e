# walker_add_fuzz_test(): a libFuzzer target of the calling package, beside the checks it fuzzes,
# built with clang++ by walker_ros_utils' scripts/fuzz_target.sh (-fsanitize=fuzzer,address,
# undefined: not this project's compiler) and run briefly and deterministically as a test
# (run_tests_<package>_fuzz_<NAME>). Skipped, with a status line, where clang++ cannot build a
# libFuzzer program, and outside a devel space (the script is in walker_ros_utils' sources).
#
#   walker_add_fuzz_test(NAME name FUZZER src [SEEDER src] [SOURCES src...] [INCLUDES dir...]
#                        [LIBS lib...] [MAX_LEN n] [RUNS n] [FUZZER_ARGS arg...])
#
# Paths are relative to the calling package. The devel space's include directory (generated
# messages) and walker_ros_utils' fuzz/ (walker_fuzz_support.h: what the targets share) are always
# on the include path.
function(walker_add_fuzz_test)
  cmake_parse_arguments(F "" "NAME;FUZZER;SEEDER;MAX_LEN;RUNS"
    "SOURCES;INCLUDES;LIBS;FUZZER_ARGS" ${ARGN})
  if(NOT walker_ros_utils_SOURCE_PREFIX)
    message(STATUS "${PROJECT_NAME}: fuzz target ${F_NAME} skipped (no walker_ros_utils sources)")
    return()
  endif()
  if(NOT DEFINED WALKER_FUZZ_CLANGXX_WORKS)
    find_program(WALKER_FUZZ_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
    set(_works FALSE)
    if(WALKER_FUZZ_CLANGXX)
      set(_probe_dir ${CMAKE_BINARY_DIR}/walker_libfuzzer_probe)
      file(WRITE ${_probe_dir}/probe.cpp
        "#include <cstddef>\n#include <cstdint>\n"
        "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
      execute_process(
        COMMAND ${WALKER_FUZZ_CLANGXX} -fsanitize=fuzzer,address,undefined
                ${_probe_dir}/probe.cpp -o ${_probe_dir}/probe
        RESULT_VARIABLE _probe_result OUTPUT_QUIET ERROR_QUIET)
      if(_probe_result EQUAL 0)
        set(_works TRUE)
      endif()
    endif()
    set(WALKER_FUZZ_CLANGXX_WORKS ${_works} CACHE INTERNAL "clang++ builds libFuzzer programs")
  endif()
  if(NOT WALKER_FUZZ_CLANGXX_WORKS)
    message(STATUS "${PROJECT_NAME}: clang++ with libFuzzer not found, fuzz test ${F_NAME} skipped")
    return()
  endif()
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 1024)
  endif()
  if(NOT F_RUNS)
    set(F_RUNS 200000)
  endif()
  set(_args --name ${F_NAME} --package ${PROJECT_NAME} --fuzzer ${PROJECT_SOURCE_DIR}/${F_FUZZER}
      --max-len ${F_MAX_LEN} --dir ${PROJECT_BINARY_DIR}/fuzz_${F_NAME}
      --cxx ${WALKER_FUZZ_CLANGXX} -I ${CATKIN_DEVEL_PREFIX}/include
      -I ${walker_ros_utils_SOURCE_PREFIX}/fuzz)
  if(F_SEEDER)
    list(APPEND _args --seeder ${PROJECT_SOURCE_DIR}/${F_SEEDER})
  endif()
  foreach(_s ${F_SOURCES})
    list(APPEND _args --source ${PROJECT_SOURCE_DIR}/${_s})
  endforeach()
  foreach(_i ${F_INCLUDES})
    if(IS_ABSOLUTE ${_i})
      list(APPEND _args -I ${_i})
    else()
      list(APPEND _args -I ${PROJECT_SOURCE_DIR}/${_i})
    endif()
  endforeach()
  foreach(_l ${F_LIBS})
    list(APPEND _args --lib ${_l})
  endforeach()
  set(_script ${walker_ros_utils_SOURCE_PREFIX}/scripts/fuzz_target.sh)
  set(_target ${PROJECT_NAME}_fuzz_${F_NAME})
  add_custom_target(${_target}
    COMMAND ${_script} --build-only ${_args}
    COMMENT "Building the ${PROJECT_NAME} fuzz target ${F_NAME} with ${WALKER_FUZZ_CLANGXX}"
    VERBATIM)
  # (The generated messages' headers.)
  if(catkin_EXPORTED_TARGETS)
    add_dependencies(${_target} ${catkin_EXPORTED_TARGETS})
  endif()
  add_dependencies(tests ${_target})
  string(REPLACE ";" " " _line "${_args}")
  set(_extra "")
  if(F_FUZZER_ARGS)
    string(REPLACE ";" " " _extra " -- ${F_FUZZER_ARGS}")
  endif()
  set(_result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/fuzz-${F_NAME}.xml)
  catkin_run_tests_target("fuzz" "${F_NAME}" "fuzz-${F_NAME}.xml"
    COMMAND "${_script} --runs ${F_RUNS} --seed 1 --fresh-corpus ${_line} --junit ${_result}${_extra}"
    DEPENDENCIES ${_target})
endfunction()
