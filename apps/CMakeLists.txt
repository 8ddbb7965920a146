add_executable(intentguide main.cpp cmd_simulate.cpp cmd_check.cpp cmd_demo.cpp cmd_plot.cpp)
target_link_libraries(intentguide PRIVATE intentguide::sim intentguide::report intentguide::core CLI11::CLI11 fmt::fmt intentguide::warnings)
