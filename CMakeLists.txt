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

add_compile_options(-Wall -Wextra)

# --- core library: one folder per module, dependencies pointing toward app/ -------------
add_library(activeslam_core
  src/sensors/lidar.cpp
  src/sensors/odometry.cpp
  src/sim/shapes.cpp
  src/sim/world_io.cpp
  src/sim/world_validate.cpp
  src/sim/simulator.cpp
  src/sim/random_world.cpp
  src/nav/goal_seeker.cpp
  src/app/episode.cpp
)
target_include_directories(activeslam_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(activeslam_core PRIVATE box2d::box2d yaml-cpp)
target_compile_definitions(activeslam_core PRIVATE
  ACTIVESLAM_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds")

add_executable(activeslam_run src/app/run_main.cpp)
target_link_libraries(activeslam_run PRIVATE activeslam_core CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(activeslam_worldgen src/app/worldgen_main.cpp)
target_link_libraries(activeslam_worldgen PRIVATE activeslam_core CLI11::CLI11)

if(ACTIVESLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ACTIVESLAM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(activeslam_bench tests/bench/activeslam_bench.cpp)
  target_link_libraries(activeslam_bench PRIVATE activeslam_core benchmark::benchmark)
  target_compile_definitions(activeslam_bench PRIVATE
    ACTIVESLAM_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
endif()
