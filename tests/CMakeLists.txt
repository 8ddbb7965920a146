include(GoogleTest)
function(intentguide_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock intentguide::warnings)
  target_compile_definitions(${name} PRIVATE INTENTGUIDE_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

intentguide_test(test_core core/test_trial.cpp core/test_geometry.cpp)
target_link_libraries(test_core PRIVATE intentguide::core)

intentguide_test(test_robot robot/test_ur5.cpp)
target_link_libraries(test_robot PRIVATE intentguide::robot)

intentguide_test(test_teleop teleop/test_clutch.cpp)
target_link_libraries(test_teleop PRIVATE intentguide::teleop)
