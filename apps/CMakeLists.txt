add_executable(intentguide main.cpp cmd_simulate.cpp cmd_check.cpp cmd_demo.cpp cmd_plot.cpp cmd_evaluate.cpp cmd_import_keras.cpp
                           cmd_train.cpp cmd_bench.cpp cmd_experiment.cpp cmd_config.cpp cmd_perceive.cpp cmd_bag2trials.cpp
                           cmd_sweep.cpp cmd_console_exec.cpp)
target_link_libraries(intentguide PRIVATE intentguide::experiments intentguide::sim intentguide::report intentguide::intent intentguide::keras
                      intentguide::training_data intentguide::runtime intentguide::session intentguide::perception_core intentguide::ros2 intentguide::core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      intentguide::warnings)
if(INTENTGUIDE_WITH_TORCH)
  target_link_libraries(intentguide PRIVATE intentguide::training)
  target_compile_definitions(intentguide PRIVATE INTENTGUIDE_HAVE_TORCH=1)
endif()
if(INTENTGUIDE_WITH_PCL)
  target_link_libraries(intentguide PRIVATE intentguide::perception)
  target_compile_definitions(intentguide PRIVATE INTENTGUIDE_HAVE_PCL=1)
endif()
target_link_options(intentguide PRIVATE -Wl,--as-needed)  # PCL and LibTorch list many libraries the CLI never calls
if(INTENTGUIDE_WITH_ROS)
  target_link_libraries(intentguide PRIVATE intentguide::rosbag)
  target_compile_definitions(intentguide PRIVATE INTENTGUIDE_HAVE_ROS=1)
endif()

# `intentguide console` runs this program (main.cpp execs it): civetweb's worker threads have a
# fixed 100 KB stack, smaller than the static TLS OpenBLAS (LibTorch's BLAS) adds to every
# thread of the CLI, so pthread_create fails there. This one links no LibTorch or OpenBLAS.
add_executable(intentguide-console console_main.cpp cmd_console.cpp)
target_link_libraries(intentguide-console PRIVATE intentguide::console intentguide::intent intentguide::sim intentguide::session
                      intentguide::runtime intentguide::core CLI11::CLI11 fmt::fmt intentguide::warnings)
add_dependencies(intentguide intentguide-console)
if(TARGET console_web)
  add_dependencies(intentguide-console console_web)
endif()
