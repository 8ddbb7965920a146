add_executable(intentguide_bench_robot bench_robot.cpp)
target_link_libraries(intentguide_bench_robot PRIVATE intentguide::robot benchmark::benchmark intentguide::warnings)
