add_executable(intentguide main.cpp cmd_simulate.cpp cmd_check.cpp cmd_demo.cpp cmd_plot.cpp cmd_evaluate.cpp cmd_import_keras.cpp)
target_link_libraries(intentguide PRIVATE intentguide::sim intentguide::report intentguide::intent intentguide::keras intentguide::core nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt intentguide::warnings)
