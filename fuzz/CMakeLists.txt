# Fuzz targets: one per parser of outside input (fuzz/<name>_fuzz.cpp), each built twice.
#   ACTIVESLAM_BUILD_FUZZ (tools/fuzz.sh, clang only): linked with libFuzzer as
#     activeslam_fuzz_<name>, every project library instrumented for coverage with ASan and
#     UBSan.
#   ACTIVESLAM_BUILD_TESTS (the normal build): linked with replay_main.cpp as
#     activeslam_fuzz_<name>_replay, and a ctest per target (label unit) that feeds it the
#     seed corpus and the regression inputs, so a fixed crash cannot come back unnoticed.
option(ACTIVESLAM_BUILD_FUZZ "Build the libFuzzer targets (clang; see tools/fuzz.sh)" OFF)

# name -> the library its parser lives in
set(ACTIVESLAM_FUZZ_TARGETS
  world:sim
  model_card:policy
  network:policy
  robot_config:nav
  rawlog:slam
  lcm:bus
  kobuki:drivers
  rplidar:drivers
  bag:interop)

# robot.yaml's reader is compiled into its target rather than through the node library,
# whose other sources (the nodes, the controller) the target does not need.
function(activeslam_fuzz_extra t name)
  if(name STREQUAL "robot_config")
    target_sources(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src/node/robot_config.cpp)
    target_include_directories(${t} PRIVATE ${CMAKE_BINARY_DIR}/include/node)
    target_link_libraries(${t} PRIVATE activeslam_bus_lib yaml-cpp)
  endif()
  if(name STREQUAL "bag")  # fuzz_common.hpp's ConfigError; the interop module needs no common
    target_link_libraries(${t} PRIVATE activeslam_common_lib)
  endif()
endfunction()

# activeslam_fuzz_executable(ENTRY SUFFIX SOURCE...): for a "name:lib" entry of the list
# above, the executable activeslam_fuzz_<name><SUFFIX> of <name>_fuzz.cpp and SOURCE, linked
# with its parser's library; sets `fuzz_name` and `fuzz_target` in the caller.
function(activeslam_fuzz_executable entry suffix)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  set(t activeslam_fuzz_${name}${suffix})
  add_executable(${t} ${name}_fuzz.cpp ${ARGN})
  target_link_libraries(${t} PRIVATE activeslam_${lib}_lib)
  activeslam_fuzz_extra(${t} ${name})
  set(fuzz_name ${name} PARENT_SCOPE)
  set(fuzz_target ${t} PARENT_SCOPE)
endfunction()

if(ACTIVESLAM_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ACTIVESLAM_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Sanitizer findings must stop the run: libFuzzer counts only a crash as a finding.
  set(sanitize address,undefined)
  set(no_recover -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  foreach(m ${ACTIVESLAM_MODULES})
    target_compile_options(activeslam_${m}_lib PRIVATE -fsanitize=fuzzer-no-link,${sanitize} ${no_recover})
  endforeach()
  add_custom_target(activeslam_fuzz_all)
  foreach(entry ${ACTIVESLAM_FUZZ_TARGETS})
    activeslam_fuzz_executable(${entry} "")
    target_compile_options(${fuzz_target} PRIVATE -fsanitize=fuzzer,${sanitize} ${no_recover})
    target_link_options(${fuzz_target} PRIVATE -fsanitize=fuzzer,${sanitize})
    add_dependencies(activeslam_fuzz_all ${fuzz_target})
  endforeach()
endif()

if(ACTIVESLAM_BUILD_TESTS)
  foreach(entry ${ACTIVESLAM_FUZZ_TARGETS})
    activeslam_fuzz_executable(${entry} _replay replay_main.cpp)
    add_test(NAME fuzz.replay.${fuzz_name} COMMAND ${fuzz_target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${fuzz_name}
             --optional=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${fuzz_name})
    set_tests_properties(fuzz.replay.${fuzz_name} PROPERTIES LABELS unit)
  endforeach()
  # The generated seeds (fuzz/corpus/lcm, fuzz/corpus/rawlog); see make_seeds.cpp.
  add_executable(activeslam_fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(activeslam_fuzz_make_seeds PRIVATE activeslam_bus_lib activeslam_slam_lib mrpt::slam)
endif()
