# The experiments, the sweep and the demo: everything the CLI reports, as a library.
intentguide_module(experiments
  SOURCES src/completion_time.cpp src/guided_families.cpp src/suites.cpp src/generalization.cpp src/sweep.cpp src/demo.cpp src/bench.cpp
  PUBLIC_DEPS intentguide::core intentguide::intent intentguide::report intentguide::sim intentguide::training_data
  PRIVATE_DEPS intentguide::session intentguide::runtime fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
if(INTENTGUIDE_WITH_TORCH)  # only the sweep trains; LibTorch's headers stay in src/sweep.cpp
  target_link_libraries(intentguide_experiments PRIVATE intentguide::training)
  target_compile_definitions(intentguide_experiments PRIVATE INTENTGUIDE_HAVE_TORCH=1)
endif()
