add_executable(intentguide_bench_robot bench_robot.cpp)
target_link_libraries(intentguide_bench_robot PRIVATE intentguide::robot benchmark::benchmark intentguide::warnings)

add_executable(intentguide_bench_intent bench_intent.cpp)
target_link_libraries(intentguide_bench_intent PRIVATE intentguide::intent benchmark::benchmark intentguide::warnings)
