include(GoogleTest)
# intentguide_test(NAME SOURCES... [SERIAL] [LONG gtest-filter]): a gtest executable, its tests
# discovered one by one. LONG names the end-to-end runs (whole experiments, the soak) that take
# minutes in a release build: they get the ctest label `long`, which the sanitizer preset leaves
# out (there the LSTM's loops run 10-20x slower; the same code runs there through the unit tests).
# SERIAL: ctest runs these tests alone (they assert a real-time rate, which a parallel test's
# load would take away).
function(intentguide_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "SERIAL" "LONG" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock intentguide::warnings)
  target_compile_definitions(${name} PRIVATE INTENTGUIDE_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  set(serial)
  if(arg_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  if(arg_LONG)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_LONG}" PROPERTIES ${serial})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_LONG}" PROPERTIES LABELS long ${serial})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${serial})
  endif()
endfunction()

intentguide_test(test_core core/test_trial.cpp core/test_geometry.cpp core/test_statistics.cpp)
target_link_libraries(test_core PRIVATE intentguide::core)

intentguide_test(test_robot robot/test_ur5.cpp)
target_link_libraries(test_robot PRIVATE intentguide::robot)

intentguide_test(test_teleop teleop/test_clutch.cpp)
target_link_libraries(test_teleop PRIVATE intentguide::teleop)

intentguide_test(test_sim sim/test_sim.cpp sim/test_families.cpp)
target_link_libraries(test_sim PRIVATE intentguide::sim)

intentguide_test(test_cli apps/test_cli.cpp LONG "Cli.IntentExperimentsWriteTheirSummaries:Cli.Generalization*:Cli.EvaluateScores*:Cli.GuidanceFamilies*")
target_compile_definitions(test_cli PRIVATE INTENTGUIDE_CLI="$<TARGET_FILE:intentguide>" INTENTGUIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                          $<$<BOOL:${INTENTGUIDE_WITH_PCL}>:INTENTGUIDE_HAVE_PCL=1>
                          $<$<BOOL:${INTENTGUIDE_WITH_TORCH}>:INTENTGUIDE_HAVE_TORCH=1>)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json intentguide::core)
add_dependencies(test_cli intentguide)

intentguide_test(test_intent intent/test_engine.cpp)
target_link_libraries(test_intent PRIVATE intentguide::intent)

intentguide_test(test_intent_methods intent/test_baselines.cpp intent/test_fusion.cpp intent/test_trajectron.cpp)
target_link_libraries(test_intent_methods PRIVATE intentguide::intent intentguide::sim)
# tests/data/javdani_golden.json: written by tools/golden/javdani_golden.py (the peers' algorithm in Python).
target_link_libraries(test_intent_methods PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_intent_methods PRIVATE INTENTGUIDE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

intentguide_test(test_features features/test_features.cpp)
target_link_libraries(test_features PRIVATE intentguide::features)

intentguide_test(test_report report/test_svg_plot.cpp)
target_link_libraries(test_report PRIVATE intentguide::report)

intentguide_test(test_allocation intent/test_allocation.cpp)
target_link_libraries(test_allocation PRIVATE intentguide::intent)

intentguide_test(test_model_io intent/test_model_io.cpp)
target_link_libraries(test_model_io PRIVATE intentguide::keras HDF5::HDF5)
target_compile_definitions(test_model_io PRIVATE INTENTGUIDE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

if(INTENTGUIDE_WITH_TORCH)
  intentguide_test(test_training training/test_training.cpp)
  target_link_libraries(test_training PRIVATE intentguide::training intentguide::sim nlohmann_json::nlohmann_json)
  target_compile_definitions(test_training PRIVATE INTENTGUIDE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()

intentguide_test(test_guidance guidance/test_guidance.cpp)
target_link_libraries(test_guidance PRIVATE intentguide::guidance intentguide::core)

intentguide_test(test_shared_control runtime/test_shared_control.cpp)
target_link_libraries(test_shared_control PRIVATE intentguide::runtime intentguide::sim)

intentguide_test(test_triple_buffer runtime/test_triple_buffer.cpp)
target_link_libraries(test_triple_buffer PRIVATE intentguide::runtime)

intentguide_test(test_parameters session/test_parameters.cpp)
target_link_libraries(test_parameters PRIVATE intentguide::session)
target_compile_definitions(test_parameters PRIVATE INTENTGUIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

intentguide_test(test_shipped_models intent/test_shipped_models.cpp)
target_link_libraries(test_shipped_models PRIVATE intentguide::intent intentguide::sim)
target_compile_definitions(test_shipped_models PRIVATE INTENTGUIDE_MODEL_DIR="${CMAKE_SOURCE_DIR}/models")

intentguide_test(test_perception_core perception/test_perception_core.cpp)
target_link_libraries(test_perception_core PRIVATE intentguide::perception_core)

if(INTENTGUIDE_WITH_PCL)
  intentguide_test(test_tabletop perception/test_tabletop.cpp)
  target_link_libraries(test_tabletop PRIVATE intentguide::perception)
endif()

if(INTENTGUIDE_WITH_ROS)
  # Links ROS: C++17 (ROS 1 message headers), its own main (finds or starts a ROS master).
  add_executable(test_ros_node ros/test_node.cpp)
  target_link_libraries(test_ros_node PRIVATE GTest::gtest PkgConfig::ROS Eigen3::Eigen intentguide::warnings)
  target_compile_options(test_ros_node PRIVATE -Wno-conversion -Wno-shadow -Wno-old-style-cast -Wno-pedantic)
  set_target_properties(test_ros_node PROPERTIES CXX_STANDARD 17)
  target_compile_definitions(test_ros_node PRIVATE INTENTGUIDE_CLI="$<TARGET_FILE:intentguide>"
                             INTENTGUIDE_NODE="$<TARGET_FILE:intentguide_node>")
  add_dependencies(test_ros_node intentguide intentguide_node)
  # The bag reader and bag2trials on bags written byte by byte (no master needed).
  intentguide_test(test_ros_bag ros/test_bag_reader.cpp)
  find_package(BZip2 REQUIRED)
  target_link_libraries(test_ros_bag PRIVATE intentguide::rosbag BZip2::BZip2 PkgConfig::ROS)
  target_compile_options(test_ros_bag PRIVATE -Wno-conversion -Wno-shadow -Wno-old-style-cast -Wno-pedantic)
  set_target_properties(test_ros_bag PROPERTIES CXX_STANDARD 17)  # ROS 1 message headers (roscpp serializes the test's messages)
  target_include_directories(test_ros_bag PRIVATE ${CMAKE_SOURCE_DIR}/ros/src)
  # One process for both tests: they share the master it finds or starts.
  add_test(NAME ros_node COMMAND test_ros_node)
  set_tests_properties(ros_node PROPERTIES TIMEOUT 180)
endif()
if(INTENTGUIDE_WITH_ROS)
  # The launch file resolves: package found, node executable found, parameters file loads.
  add_test(NAME ros_launch_file COMMAND roslaunch --args /intentguide intentguide intentguide.launch sim:=true)
  set_tests_properties(ros_launch_file PROPERTIES ENVIRONMENT "ROS_PACKAGE_PATH=${CMAKE_BINARY_DIR}/ros;ROS_HOME=${CMAKE_BINARY_DIR}/ros-home"
                       PASS_REGULAR_EXPRESSION "intentguide_node.*__name:=intentguide")
endif()

intentguide_test(test_experiments experiments/test_guided.cpp)
target_link_libraries(test_experiments PRIVATE intentguide::experiments intentguide::runtime)

intentguide_test(test_session session/test_session.cpp)
target_link_libraries(test_session PRIVATE intentguide::session intentguide::sim)

intentguide_test(test_soak session/test_soak.cpp LONG "Soak.TenMinutes*")
target_link_libraries(test_soak PRIVATE intentguide::session intentguide::sim)
target_compile_definitions(test_soak PRIVATE INTENTGUIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(INTENTGUIDE_BUILD_EXAMPLES)
  # The examples/ programs run and print what they promise (CI also builds them against the
  # installed package: scripts/package.sh).
  add_test(NAME examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_examples.sh
                                 $<TARGET_FILE_DIR:goal_over_time> $<TARGET_FILE:intentguide>)
  set_tests_properties(examples PROPERTIES TIMEOUT 300)
endif()

# One version: CHANGELOG.md's top entry is project(VERSION) and the CLI prints it.
add_test(NAME version_consistent COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_version.sh
                                        ${PROJECT_VERSION} ${CMAKE_SOURCE_DIR}/CHANGELOG.md $<TARGET_FILE:intentguide>
                                        ${CMAKE_BINARY_DIR}/ros/intentguide/package.xml)

# scripts/generalization_seeds.sh (the README's table over seeds): rows and means from the seeds' reports.
add_test(NAME generalization_seeds COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_generalization_seeds.sh
                                          $<TARGET_FILE:intentguide> ${CMAKE_SOURCE_DIR})
set_tests_properties(generalization_seeds PROPERTIES LABELS long TIMEOUT 300)

# scripts/robustness.py (docs/results/robustness): the transforms as documented, the table from evaluate.
add_test(NAME robustness_script COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_robustness.py
                                        $<TARGET_FILE:intentguide> ${CMAKE_SOURCE_DIR})
set_tests_properties(robustness_script PROPERTIES LABELS long TIMEOUT 300)

# scripts/shelf_trials.py (the README's goals at three heights): the files as documented, fusion
# against the baselines on the README's seeds.
add_test(NAME shelf_trials_script COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_shelf_trials.py
                                          $<TARGET_FILE:intentguide> ${CMAKE_SOURCE_DIR})
set_tests_properties(shelf_trials_script PROPERTIES TIMEOUT 120)

# scripts/aimed_wrist.py (the log's wrist that aims at the goal): the orientation as documented.
add_test(NAME aimed_wrist_script COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_aimed_wrist.py
                                         $<TARGET_FILE:intentguide> ${CMAKE_SOURCE_DIR})
set_tests_properties(aimed_wrist_script PROPERTIES TIMEOUT 60)

intentguide_test(test_ros2_wire ros2/test_cdr.cpp ros2/test_bag2trials.cpp)
target_link_libraries(test_ros2_wire PRIVATE intentguide::ros2 PkgConfig::SQLITE3)
target_compile_definitions(test_ros2_wire PRIVATE INTENTGUIDE_CLI="$<TARGET_FILE:intentguide>")
add_dependencies(test_ros2_wire intentguide)

if(INTENTGUIDE_WITH_DDS)
  intentguide_test(test_ros2_dds ros2/test_dds_node.cpp SERIAL)
  target_link_libraries(test_ros2_dds PRIVATE intentguide_ros2_node_core intentguide::ros2 Eigen3::Eigen)
  target_compile_definitions(test_ros2_dds PRIVATE INTENTGUIDE_ROS2_NODE="$<TARGET_FILE:intentguide_ros2_node>"
                                                  INTENTGUIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_ros2_dds intentguide_ros2_node)
endif()

if(INTENTGUIDE_WITH_DDS)
  # A plain-C peer with its own IDL: it knows ROS 2's topic and type names, not the project.
  find_package(CycloneDDS 0.10 REQUIRED)
  idlc_generate(TARGET ros2_peer_types FILES ros2/peer/wrench_stamped.idl DEFAULT_EXTENSIBILITY final)
  add_executable(ros2_force_listener ros2/peer/ros2_force_listener.c)
  target_link_libraries(ros2_force_listener PRIVATE ros2_peer_types CycloneDDS::ddsc m)
  add_test(NAME ros2_sim_peer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2/peer/test_sim_peer.sh $<TARGET_FILE:intentguide_ros2_node>
                                      $<TARGET_FILE:ros2_force_listener>)
  set_tests_properties(ros2_sim_peer PROPERTIES TIMEOUT 60)
endif()

# The browser console: message parsing (gtest) and the whole page in headless Chromium.
intentguide_test(test_console console/test_protocol.cpp console/test_engine.cpp)
target_link_libraries(test_console PRIVATE intentguide::console intentguide::intent intentguide::sim)
if(TARGET console_web)
  # Under the sanitizers the timing figures are printed, not asserted (they are measured in the
  # release build); every functional check holds in both.
  string(FIND "${CMAKE_CXX_FLAGS}" "-fsanitize" sanitized)
  add_test(NAME console_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/console/test_console.sh $<TARGET_FILE:intentguide>
                                        ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  if(NOT sanitized EQUAL -1)
    set_tests_properties(console_browser PROPERTIES ENVIRONMENT "INTENTGUIDE_TIMING=report")
  endif()
  set_tests_properties(console_browser PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
endif()
