add_executable(intentguide main.cpp cmd_simulate.cpp cmd_check.cpp cmd_demo.cpp)
target_link_libraries(intentguide PRIVATE intentguide::sim intentguide::core CLI11::CLI11 fmt::fmt intentguide::warnings)
