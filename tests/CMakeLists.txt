find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(activeslam_tests
  common/pose2_test.cpp
  common/rng_test.cpp
  common/enum_names_test.cpp
  sensors/camera_test.cpp
  sensors/depth_net_test.cpp
  sensors/lidar_test.cpp
  sensors/odometry_test.cpp
  sim/raycast_test.cpp
  sim/simulator_test.cpp
  sim/social_force_test.cpp
  sim/world_io_test.cpp
  sim/random_world_test.cpp
  sim/oracle_test.cpp
  sim/random_layouts_test.cpp
  nav/goal_seeker_test.cpp
  nav/grid_path_test.cpp
  nav/obstacle_tracker_test.cpp
  nav/planner_test.cpp
  nav/dwa_test.cpp
  nav/safety_test.cpp
  nav/explorer_test.cpp
  policy/observation_test.cpp
  policy/actions_test.cpp
  policy/q_policy_test.cpp
  node/episode_test.cpp
  training/training_env_test.cpp
  node/nav_node_test.cpp
  node/robot_controller_test.cpp
  node/robot_config_test.cpp
  node/soak_test.cpp
  bus/bus_test.cpp
  slam/dead_reckoning_test.cpp
  slam/rbpf_slam_test.cpp
  slam/rbpf_robustness_test.cpp
  slam/simlog_test.cpp
  slam/grid_insertion_test.cpp
  slam/resampling_test.cpp
  slam/grid_matching_test.cpp
  slam/grid_refine_test.cpp
  slam/proposal_test.cpp
  drivers/kobuki_test.cpp
  drivers/rplidar_test.cpp
  drivers/serial_port_test.cpp
  drivers/drivers_config_test.cpp
  interop/interop_test.cpp
  report/shards_test.cpp
)
target_link_libraries(activeslam_tests PRIVATE activeslam_node_lib activeslam_training_lib
  activeslam_drivers_lib GTest::gtest_main
  mrpt::slam)  # mrpt: grid_insertion_test and resampling_test hold the slam module to MRPT
target_include_directories(activeslam_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(activeslam_tests PRIVATE
  ACTIVESLAM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
  ACTIVESLAM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  ACTIVESLAM_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs"
  ACTIVESLAM_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz"
  ACTIVESLAM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(activeslam_tests activeslam_rawlog_probe)  # read_rawlog_guarded runs it
gtest_discover_tests(activeslam_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The command line, as a user runs it.
foreach(w two_static four_static dynamic)
  add_test(NAME cli.validate.${w} COMMAND activeslam_run --world ${w}.yaml --validate)
endforeach()
add_test(NAME cli.validate.loop_office COMMAND activeslam_run --world ${PROJECT_SOURCE_DIR}/worlds/slam/loop_office.yaml --validate)
add_test(NAME cli.run.four_static
  COMMAND activeslam_run --world four_static.yaml --seed 3 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run)
# End to end on each paper world in every mode: the outcome where the evaluation supports one
# (>= 95% there, README's headline table), and every output file exists and parses.
foreach(case two_static:classical:goal four_static:classical:goal dynamic:classical:any
             two_static:hybrid:goal four_static:hybrid:goal dynamic:hybrid:goal
             two_static:d3qn:goal four_static:d3qn:goal dynamic:d3qn:goal)
  string(REPLACE ":" ";" c ${case})
  list(GET c 0 w)
  list(GET c 1 m)
  list(GET c 2 e)
  add_test(NAME cli.run.${m}.${w} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/run_outputs_test.sh
    $<TARGET_FILE:activeslam_run> ${w} ${m} 3 ${e})
endforeach()
add_test(NAME cli.eval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/eval_test.sh
  $<TARGET_FILE:activeslam_eval> $<TARGET_FILE:activeslam_run> ${PROJECT_SOURCE_DIR}/worlds)
add_test(NAME cli.eval.suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/suite_test.sh
  $<TARGET_FILE:activeslam_eval> ${PROJECT_SOURCE_DIR}/worlds)
add_test(NAME cli.soak COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/soak_test.sh $<TARGET_FILE:activeslam_soak>)
add_test(NAME cli.run.default_mode COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/default_mode_test.sh
  $<TARGET_FILE:activeslam_run>)
add_test(NAME cli.run.view COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/view_test.sh $<TARGET_FILE:activeslam_run>)
add_test(NAME cli.run.realtime COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/realtime_run_test.sh $<TARGET_FILE:activeslam_run>)
set_tests_properties(cli.run.realtime PROPERTIES RUN_SERIAL TRUE)
# Explore mode on a small world without a goal: full coverage, its outputs, and the goal
# modes' refusal of such a world.
foreach(strategy information nearest)
  add_test(NAME cli.explore.two_rooms.${strategy} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/explore_test.sh
    $<TARGET_FILE:activeslam_run> $<TARGET_FILE:activeslam_eval>
    ${CMAKE_CURRENT_SOURCE_DIR}/data/worlds/explore_two_rooms.yaml ${strategy})
endforeach()
# Bad world files: each names in its first line what the error must say.
file(GLOB bad_worlds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/worlds/bad_*.yaml)
foreach(f ${bad_worlds})
  get_filename_component(n ${f} NAME_WE)
  add_test(NAME cli.reject.${n}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/expect_rejected.sh ${f} $<TARGET_FILE:activeslam_run>)
endforeach()

# LCM across processes and with the standard LCM tools. The scripts enter a private network
# namespace (unshare --net, root) before any multicast is sent.
foreach(w four_static dynamic)
  add_test(NAME bus.multiprocess.${w}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/multiprocess_test.sh ${CMAKE_BINARY_DIR} ${w} 4)
endforeach()
add_test(NAME bus.logplayer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/logplayer_test.sh ${CMAKE_BINARY_DIR})
add_test(NAME bus.realtime COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/realtime_test.sh ${CMAKE_BINARY_DIR})
add_test(NAME bus.replay COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/replay_test.sh ${CMAKE_BINARY_DIR})
# activeslam_robot against the simulator as its drivers: to the goal, a killed and restarted
# driver, SIGTERM (issue 7's three cases).
add_test(NAME robot.udpm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_test.sh ${CMAKE_BINARY_DIR})
# The same against scripted drivers, one fault at a time: SLAM slowed to 500 ms an update,
# clocks jumping, garbage at 1000 messages a second, SCAN without ODOM.
add_test(NAME robot.faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_faults_test.sh ${CMAKE_BINARY_DIR})
add_test(NAME robot.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_cli_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(bus.multiprocess.four_static bus.multiprocess.dynamic bus.logplayer
  bus.realtime robot.udpm robot.faults PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)

# FastSLAM on MRPT's real-robot dataset.
add_test(NAME slam.rawlog.telecom COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slam/rawlog_cli_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(slam.rawlog.telecom PROPERTIES TIMEOUT 300)
if(ACTIVESLAM_SANITIZE)
  # About 40x Release under ASan and UBSan: 240 s on two busy cores.
  set_tests_properties(slam.rawlog.telecom PROPERTIES TIMEOUT 900)
endif()
# A short simulated rawlog read back by activeslam_rawlog and by MRPT's rawlog-edit.
add_test(NAME slam.simlog COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slam/simlog_cli_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(slam.simlog PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL")
# Every route of the simulated log set drives to its end without touching anything.
add_test(NAME slam.make_logs COMMAND bash -c "d=$(mktemp -d) && tools/make_slam_logs.sh $d ${CMAKE_BINARY_DIR} && [ $(ls $d/*.rawlog.GT.txt | wc -l) -eq 9 ]; rc=$?; rm -rf $d; exit $rc"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# lcmlog -> MCAP -> SLAM on the bag gives the run's trajectory; bad bags named (docs/ros.md).
add_test(NAME cli.ros_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/ros_roundtrip_test.sh ${CMAKE_BINARY_DIR})

# The Python binding under Gymnasium's env checker, with the venv tools/setup.sh makes.
if(ACTIVESLAM_BUILD_PYTHON)
  add_test(NAME python.env COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_env.py)
  set_tests_properties(python.env PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "FAIL ")
  add_test(NAME python.replay COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_replay.py)
  set_tests_properties(python.replay PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "FAIL ")
  add_test(NAME python.distill COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_distill.py)
  set_tests_properties(python.distill PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "FAIL ")
  # tools/ray_pipeline.py on a local Ray of 2 CPUs: the tiny model pipeline, sharded
  # evaluations equal to the single-process ones, a killed worker's shard run again. Serial:
  # its Ray takes both cores, and beside the other training tests it can run past its timeout.
  add_test(NAME python.ray_pipeline COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_ray_pipeline.py)
  set_tests_properties(python.ray_pipeline PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "FAIL " TIMEOUT 900 RUN_SERIAL TRUE)
  add_test(NAME python.import COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_import.py)
  set_tests_properties(python.import PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "FAIL ")
  # activeslam_eval --mode explore's aggregates and rows, and tools/coverage_plot.py.
  add_test(NAME python.explore_eval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/explore_eval_test.sh
    $<TARGET_FILE:activeslam_eval> ${CMAKE_CURRENT_SOURCE_DIR}/data/worlds/explore_two_rooms.yaml
    ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.explore_eval PROPERTIES PASS_REGULAR_EXPRESSION "^OK eval rows\nOK sharded explore and explorer settings\nOK explore eval and coverage plot\n$")
  # The project learner beside Stable-Baselines3's DQN, tiny: both train, validate and score.
  add_test(NAME python.sb3_compare COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_sb3_compare.py)
  set_tests_properties(python.sb3_compare PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
    FAIL_REGULAR_EXPRESSION "FAIL ")
  # tools/slam_vs_mrpt.py's medians and ranges over seeds, on a constructed runs folder.
  add_test(NAME python.slam_vs_mrpt COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_slam_vs_mrpt.py)
  set_tests_properties(python.slam_vs_mrpt PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL ")
  # ROS interop checked with readers and writers written elsewhere (docs/ros.md).
  foreach(t ros_export ros_import)
    add_test(NAME python.${t} COMMAND ${PROJECT_SOURCE_DIR}/.venv/bin/python ${PROJECT_SOURCE_DIR}/tools/test_${t}.py)
    set_tests_properties(python.${t} PROPERTIES ENVIRONMENT "ACTIVESLAM_BUILD_DIR=${CMAKE_BINARY_DIR}"
      FAIL_REGULAR_EXPRESSION "FAIL ")
  endforeach()
  add_test(NAME python.soak_vecenv COMMAND ${PROJECT_SOURCE_DIR}/tools/soak_vecenv_test.sh ${CMAKE_BINARY_DIR})
  # Train (dqn, ddqn, d3qn), resume, export and run in C++: the learning pipeline, small.
  add_test(NAME python.train_smoke COMMAND ${PROJECT_SOURCE_DIR}/tools/smoke_test.sh ${CMAKE_BINARY_DIR})
  # A hang guard, not a speed bar: on a machine shared with other jobs the four trainings
  # take over 5 min.
  set_tests_properties(python.train_smoke PROPERTIES TIMEOUT 900)
  # The same, small, on the wait action table: a card of 13 actions the C++ loader accepts.
  add_test(NAME python.train_smoke_wait COMMAND ${PROJECT_SOURCE_DIR}/tools/smoke_actions_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(python.train_smoke_wait PROPERTIES TIMEOUT 300)
endif()

# The shipped models: parity with PyTorch through the command line, and bad model arguments.
foreach(m d3qn_goal d3qn_paper d3qn_avoid d3qn_camera)
  add_test(NAME policy.parity.${m} COMMAND activeslam_policy_eval --model ${PROJECT_SOURCE_DIR}/models/${m}.onnx --parity)
endforeach()
# Camera mode: the depth network's parity with PyTorch, a camera run and its refusals.
add_test(NAME depth.parity COMMAND activeslam_depth_eval --model ${PROJECT_SOURCE_DIR}/models/fcrn_depth.onnx --parity)
add_test(NAME cli.run.camera COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/camera_cli_test.sh
  $<TARGET_FILE:activeslam_run> ${PROJECT_SOURCE_DIR}/models)
set_tests_properties(cli.run.camera PROPERTIES FAIL_REGULAR_EXPRESSION "FAIL")
add_test(NAME policy.bad_models COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/policy/bad_model_cli.sh
  $<TARGET_FILE:activeslam_policy_eval> ${PROJECT_SOURCE_DIR}/models $<TARGET_FILE:activeslam_run>)

# Layering: a module compiles against its own headers and those of the modules it links, and
# an include of a module above it (or beside it) does not compile. Each pair has two probes,
# built only by this test (EXCLUDE_FROM_ALL): one including a header of the lower module's
# own, which must build, and one including the upper module's, which must fail for want of it.
set(layering_probes)
foreach(pair sensors:sim sim:slam slam:policy policy:nav nav:bus bus:report report:node
             training:node sim:training common:sensors drivers:bus interop:bus)
  string(REPLACE ":" ";" p ${pair})
  list(GET p 0 lower)
  list(GET p 1 upper)
  foreach(side ${lower} ${upper})
    file(GLOB h ${PROJECT_SOURCE_DIR}/include/activeslam/${side}/*.hpp)
    list(SORT h)
    list(GET h 0 h)
    get_filename_component(h ${h} NAME)
    set(header_${side} activeslam/${side}/${h})
  endforeach()
  foreach(probe own:${header_${lower}} up:${header_${upper}})
    string(REPLACE ":" ";" q ${probe})
    list(GET q 0 kind)
    list(GET q 1 header)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/layering/${lower}_${kind}_${upper}.cpp)
    file(GENERATE OUTPUT ${src} CONTENT "#include \"${header}\"\n")
    add_library(layering_${lower}_${kind}_${upper} OBJECT EXCLUDE_FROM_ALL ${src})
    target_link_libraries(layering_${lower}_${kind}_${upper} PRIVATE activeslam_${lower}_lib)
  endforeach()
  list(APPEND layering_probes layering_${lower}_own_${upper}:layering_${lower}_up_${upper}:${header_${upper}})
endforeach()
add_test(NAME layering.upward_include_fails
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering/probe.sh ${CMAKE_BINARY_DIR} ${layering_probes})
# It runs the build tool in this build folder: nothing else may at the same time.
set_tests_properties(layering.upward_include_fails PROPERTIES LABELS unit RUN_SERIAL TRUE)

# Docs say what is: no dates or history words in README, docs or code comments; and
# docs/results.md is what tools/results.sh renders from the json it was generated from.
add_test(NAME docs.history COMMAND bash ${PROJECT_SOURCE_DIR}/tools/lint_history.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME docs.results COMMAND bash ${PROJECT_SOURCE_DIR}/tools/results.sh check
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.history docs.results PROPERTIES LABELS unit)

# Labels: unit (gtest, the layering probes, the docs checks), cli (the executables end to
# end), netns (root: LCM over UDP multicast in a private network namespace), python (the
# .venv tools), slow (a minute or more).
get_property(all_tests DIRECTORY PROPERTY TESTS)
foreach(t ${all_tests})
  if(t MATCHES "^(bus\\.|robot\\.udpm|robot\\.faults)")
    set_property(TEST ${t} APPEND PROPERTY LABELS netns)
  elseif(t MATCHES "^python\\.")
    set_property(TEST ${t} APPEND PROPERTY LABELS python)
  elseif(t MATCHES "^(cli|policy|depth|slam|robot)\\.")
    set_property(TEST ${t} APPEND PROPERTY LABELS cli)
  endif()
endforeach()
set_property(TEST slam.rawlog.telecom bus.multiprocess.four_static
  bus.multiprocess.dynamic robot.udpm robot.faults cli.eval APPEND PROPERTY LABELS slow)
if(ACTIVESLAM_BUILD_PYTHON)
  set_property(TEST python.train_smoke APPEND PROPERTY LABELS slow)
endif()

# Scripted drivers for activeslam_robot that measure what comes back (the fault test and
# tools/robot_deadlines.sh).
add_executable(activeslam_robot_probe app/robot_probe.cpp)
target_link_libraries(activeslam_robot_probe PRIVATE activeslam_bus_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(activeslam_robot_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Turtlebot2's two devices emulated on pseudo-terminals for the drivers' tests
# (docs/turtlebot2.md), and the drivers with activeslam_robot driving the emulated robot to
# its goal through their byte streams, faults injected on the way.
add_executable(activeslam_turtlebot_emulator drivers/turtlebot_emulator.cpp)
target_link_libraries(activeslam_turtlebot_emulator PRIVATE activeslam_sim_lib CLI11::CLI11)
target_include_directories(activeslam_turtlebot_emulator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(activeslam_turtlebot_emulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_test(NAME drivers.turtlebot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/drivers/turtlebot_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(drivers.turtlebot PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS netns)
add_test(NAME drivers.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/drivers/drivers_cli_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(drivers.cli PROPERTIES TIMEOUT 60 LABELS cli)
