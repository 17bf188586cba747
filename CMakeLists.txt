cmake_minimum_required(VERSION 3.22)
project(activeslam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Executables land in build/ itself, so `cd build && ./activeslam_run` works.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(ACTIVESLAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ACTIVESLAM_BUILD_BENCH "Build activeslam_bench (Google Benchmark)" ON)

find_package(box2d 2.4 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(mrpt-slam REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs dnn highgui)

add_compile_options(-Wall -Wextra)

# AddressSanitizer and UndefinedBehaviorSanitizer for every target (tools/build.sh --sanitize
# builds build-asan/ with it; tools/test.sh runs the unit and cli tests there). -Og -g1 (line
# tables only) because gcc 12 compiles a sanitized translation unit of this project about 2.6x
# faster than at -O1 -g (eval_main.cpp: 29 s against 76 s), the sanitized tests still run
# fast enough for every CI pass, and a report's stack trace still names file and line.
# The vptr check is off: gcc 12's UBSan reports a false "member call on address which does
# not point to an object of type" on calls through pointers to member functions, which LCM's
# own lcm-cpp-impl.hpp makes for every subscription handler.
option(ACTIVESLAM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ACTIVESLAM_SANITIZE)
  set(ACTIVESLAM_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
  add_compile_options(${ACTIVESLAM_SANITIZE_FLAGS} -Og -g1)
  add_link_options(${ACTIVESLAM_SANITIZE_FLAGS})
endif()

# --- LCM 1.3.1: no CMake config, and lcm.pc needs glib, so find the pieces directly ------
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)
add_library(lcm::lcm UNKNOWN IMPORTED)
set_target_properties(lcm::lcm PROPERTIES IMPORTED_LOCATION ${LCM_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${LCM_INCLUDE_DIR})

# Message types, generated at build time (never committed).
file(GLOB LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcmtypes/*.lcm)
set(LCM_GEN_DIR ${CMAKE_BINARY_DIR}/lcmtypes)
set(LCM_GEN_HEADERS)
foreach(t ${LCM_TYPES})
  get_filename_component(n ${t} NAME_WE)
  list(APPEND LCM_GEN_HEADERS ${LCM_GEN_DIR}/activeslam/${n}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${LCM_GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_GEN_DIR}
  COMMAND ${LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${LCM_GEN_DIR} ${LCM_TYPES}
  DEPENDS ${LCM_TYPES}
  COMMENT "lcm-gen: C++ message types from lcmtypes/")
add_custom_target(activeslam_lcmgen DEPENDS ${LCM_GEN_HEADERS})
add_library(activeslam_lcmtypes INTERFACE)
add_dependencies(activeslam_lcmtypes activeslam_lcmgen)
target_include_directories(activeslam_lcmtypes INTERFACE ${LCM_GEN_DIR})
target_link_libraries(activeslam_lcmtypes INTERFACE lcm::lcm)
# LCM 1.3.1's generated decode writes a double through an int64_t pointer: under strict
# aliasing gcc 12 keeps a value-initialised message's doubles at zero. Every target that
# includes the generated types compiles without that assumption.
target_compile_options(activeslam_lcmtypes INTERFACE -fno-strict-aliasing)

# --- one library per module, linked along the layering ------------------------------------
#   common <- sensors <- {sim, slam, policy} <- nav <- bus <- report <- node <- app
#   {sim, policy, sensors} <- training <- app
#   interop (ROS messages and files, no other module) <- bus
# Each library publishes only its own headers, through a folder of its own in the build tree
# (include/<module>/activeslam/<module> -> include/activeslam/<module>), so a module sees the
# headers of the modules it links and no others: an include that runs up the layering fails
# to compile (tests/layering/ checks that it does).
set(ACTIVESLAM_MODULES)
function(activeslam_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PUBLIC_EXTERNAL;PRIVATE" ${ARGN})
  set(stage ${CMAKE_BINARY_DIR}/include/${name})
  file(MAKE_DIRECTORY ${stage}/activeslam)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/activeslam/${name} ${stage}/activeslam/${name} SYMBOLIC)
  # Targets activeslam_<module>_lib (activeslam_sim and activeslam_nav are executables).
  set(t activeslam_${name}_lib)
  add_library(${t} STATIC ${M_SOURCES})
  set_target_properties(${t} PROPERTIES OUTPUT_NAME activeslam_${name})
  target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${stage}>)
  list(TRANSFORM M_DEPS PREPEND activeslam_)
  list(TRANSFORM M_DEPS APPEND _lib)
  target_link_libraries(${t} PUBLIC ${M_DEPS} ${M_PUBLIC_EXTERNAL} PRIVATE ${M_PRIVATE})
  target_compile_definitions(${t} PRIVATE
    ACTIVESLAM_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds"
    ACTIVESLAM_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
  # The Python binding links them into a shared module.
  set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(ACTIVESLAM_MODULES ${ACTIVESLAM_MODULES} ${name} PARENT_SCOPE)
endfunction()

activeslam_module(common SOURCES src/common/config_error.cpp)
activeslam_module(sensors DEPS common
  SOURCES src/sensors/camera.cpp src/sensors/depth_net.cpp src/sensors/lidar.cpp src/sensors/odometry.cpp
  PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_dnn)
activeslam_module(sim DEPS sensors common
  SOURCES src/sim/shapes.cpp src/sim/world_io.cpp src/sim/world_validate.cpp src/sim/simulator.cpp
          src/sim/random_world.cpp src/sim/random_layouts.cpp src/sim/disc_grid.cpp
          src/sim/static_geometry.cpp src/sim/oracle.cpp src/sim/social_force.cpp src/sim/route.cpp
  PRIVATE box2d::box2d yaml-cpp)
activeslam_module(slam DEPS sensors common
  SOURCES src/slam/dead_reckoning.cpp src/slam/rbpf_slam.cpp src/slam/rawlog.cpp
          src/slam/scan_noise.cpp src/slam/grid_insertion.cpp
          src/slam/resampling.cpp src/slam/grid_matching.cpp src/slam/grid_refine.cpp
          src/slam/rbpf_builder.cpp src/slam/proposal.cpp
  PRIVATE mrpt::slam Eigen3::Eigen yaml-cpp)
activeslam_module(policy DEPS sensors common
  SOURCES src/policy/observation.cpp src/policy/actions.cpp src/policy/q_policy.cpp
  PRIVATE yaml-cpp opencv_core opencv_dnn)
# The pooling's branch-free loop vectorises only where FP operations may be assumed not to
# trap (no code here enables FP exceptions); the results are the same.
set_source_files_properties(src/policy/observation.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
activeslam_module(nav DEPS policy slam sensors common
  SOURCES src/nav/goal_seeker.cpp src/nav/planner.cpp src/nav/grid_path.cpp src/nav/dwa.cpp
          src/nav/obstacle_tracker.cpp src/nav/safety.cpp src/nav/explorer.cpp
  PRIVATE yaml-cpp)
# ROS messages, MCAP and bag files (docs/ros.md): plain structs, no LCM.
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(SQLite3 REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
activeslam_module(interop
  SOURCES src/interop/ros_msgs.cpp src/interop/ros_serialize.cpp src/interop/mcap.cpp
          src/interop/compression.cpp src/interop/ros1_bag.cpp src/interop/bag.cpp
  PRIVATE ZLIB::ZLIB BZip2::BZip2 SQLite::SQLite3 ${ZSTD_LIBRARY} ${LZ4_LIBRARY})
activeslam_module(bus DEPS sim slam sensors common interop
  PUBLIC_EXTERNAL activeslam_lcmtypes
  SOURCES src/bus/bus.cpp src/bus/messages.cpp src/bus/log.cpp src/bus/staleness.cpp
          src/bus/ros_export.cpp src/bus/ros_import.cpp)
activeslam_module(report DEPS bus sim slam common
  SOURCES src/report/outputs.cpp src/report/map_quality.cpp src/report/shards.cpp
  PUBLIC_EXTERNAL nlohmann_json::nlohmann_json
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_highgui)
activeslam_module(node DEPS report bus nav sim slam sensors common
  SOURCES src/node/sim_node.cpp src/node/nav_node.cpp src/node/mover_filter.cpp src/node/episode.cpp src/node/robot_config.cpp
          src/node/robot_controller.cpp
          src/node/soak.cpp
  PUBLIC_EXTERNAL nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
activeslam_module(training DEPS sim policy sensors common
  SOURCES src/training/training_env.cpp src/training/camera_frames.cpp)
# Turtlebot2 drivers: the Kobuki and RPLIDAR serial protocols, odometry, scan assembly, the
# serial port (docs/turtlebot2.md); plain C++, the LCM wiring is in their executables.
activeslam_module(drivers DEPS common
  SOURCES src/drivers/kobuki_protocol.cpp src/drivers/kobuki_base.cpp src/drivers/rplidar_protocol.cpp
          src/drivers/scan_assembler.cpp src/drivers/serial_port.cpp src/drivers/drivers_config.cpp
  PRIVATE yaml-cpp)
# The executables' shared command line (header-only, include/activeslam/app/).
add_library(activeslam_app INTERFACE)
set(app_stage ${CMAKE_BINARY_DIR}/include/app)
file(MAKE_DIRECTORY ${app_stage}/activeslam)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/activeslam/app ${app_stage}/activeslam/app SYMBOLIC)
target_include_directories(activeslam_app INTERFACE ${app_stage})
target_link_libraries(activeslam_app INTERFACE activeslam_node_lib activeslam_report_lib activeslam_training_lib CLI11::CLI11)

add_executable(activeslam_run src/app/run_main.cpp)
target_link_libraries(activeslam_run PRIVATE activeslam_app nlohmann_json::nlohmann_json)

add_executable(activeslam_worldgen src/app/worldgen_main.cpp)
target_link_libraries(activeslam_worldgen PRIVATE activeslam_app)

add_executable(activeslam_sim src/app/sim_main.cpp)
target_link_libraries(activeslam_sim PRIVATE activeslam_app)

add_executable(activeslam_nav src/app/nav_main.cpp)
target_link_libraries(activeslam_nav PRIVATE activeslam_app)
add_executable(activeslam_robot src/app/robot_main.cpp)
target_link_libraries(activeslam_robot PRIVATE activeslam_app)

foreach(d kobuki rplidar)
  add_executable(activeslam_${d} src/app/${d}_main.cpp)
  target_link_libraries(activeslam_${d} PRIVATE activeslam_drivers_lib activeslam_bus_lib CLI11::CLI11)
endforeach()

add_executable(activeslam_rawlog src/app/rawlog_main.cpp)
target_link_libraries(activeslam_rawlog PRIVATE activeslam_app nlohmann_json::nlohmann_json)
# read_rawlog_guarded's probe: activeslam_rawlog and the tests run it.
add_executable(activeslam_rawlog_probe src/app/rawlog_probe_main.cpp)
target_link_libraries(activeslam_rawlog_probe PRIVATE activeslam_slam_lib)
add_dependencies(activeslam_rawlog activeslam_rawlog_probe)

add_executable(activeslam_export src/app/export_main.cpp)
target_link_libraries(activeslam_export PRIVATE activeslam_app)

add_executable(activeslam_simlog src/app/simlog_main.cpp)
target_link_libraries(activeslam_simlog PRIVATE activeslam_app)

add_executable(activeslam_policy_eval src/app/policy_eval_main.cpp)
target_link_libraries(activeslam_policy_eval PRIVATE activeslam_app nlohmann_json::nlohmann_json Threads::Threads)

add_executable(activeslam_depth_eval src/app/depth_eval_main.cpp)
target_link_libraries(activeslam_depth_eval PRIVATE activeslam_app nlohmann_json::nlohmann_json)

add_executable(activeslam_eval src/app/eval_main.cpp)
target_link_libraries(activeslam_eval PRIVATE activeslam_app nlohmann_json::nlohmann_json)

add_executable(activeslam_replay src/app/replay_main.cpp)
target_link_libraries(activeslam_replay PRIVATE activeslam_app)

add_executable(activeslam_soak src/app/soak_main.cpp)
target_link_libraries(activeslam_soak PRIVATE activeslam_app nlohmann_json::nlohmann_json)

# Python binding for training (pybind11 from Debian, against Debian's python3).
option(ACTIVESLAM_BUILD_PYTHON "Build the Python binding activeslam_py" ON)
if(ACTIVESLAM_BUILD_PYTHON)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the binding is built for")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  # NO_EXTRAS: no LTO (its serial-compilation warnings) and no stripping.
  pybind11_add_module(activeslam_py NO_EXTRAS python/activeslam_py.cpp)
  target_link_libraries(activeslam_py PRIVATE activeslam_training_lib)
  set_target_properties(activeslam_py PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()

if(ACTIVESLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ACTIVESLAM_BUILD_TESTS OR ACTIVESLAM_BUILD_FUZZ)
  add_subdirectory(fuzz)  # fuzz targets (tools/fuzz.sh) and the replay of their inputs (ctest)
endif()

if(ACTIVESLAM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(activeslam_bench tests/bench/activeslam_bench.cpp)
  target_link_libraries(activeslam_bench PRIVATE activeslam_node_lib activeslam_training_lib benchmark::benchmark)
  target_include_directories(activeslam_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_compile_definitions(activeslam_bench PRIVATE
    ACTIVESLAM_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds"
    ACTIVESLAM_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
endif()

if(ACTIVESLAM_BUILD_BENCH)
  # The Turtlebot2 drivers' latency, serial byte to LCM publish (tests/drivers/drivers_bench.cpp).
  add_executable(activeslam_drivers_bench tests/drivers/drivers_bench.cpp)
  target_link_libraries(activeslam_drivers_bench PRIVATE activeslam_drivers_lib activeslam_bus_lib benchmark::benchmark)
  target_include_directories(activeslam_drivers_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
endif()
