add_executable(intentguide_bench_robot bench_robot.cpp)
target_link_libraries(intentguide_bench_robot PRIVATE intentguide::robot benchmark::benchmark intentguide::warnings)

add_executable(intentguide_bench_intent bench_intent.cpp)
target_link_libraries(intentguide_bench_intent PRIVATE intentguide::intent benchmark::benchmark intentguide::warnings)

if(INTENTGUIDE_WITH_PCL)
  add_executable(intentguide_bench_perception bench_perception.cpp)
  target_link_libraries(intentguide_bench_perception PRIVATE intentguide::perception benchmark::benchmark intentguide::warnings)
  target_compile_definitions(intentguide_bench_perception PRIVATE INTENTGUIDE_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
endif()
