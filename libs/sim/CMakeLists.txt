intentguide_module(sim
  SOURCES src/scenes.cpp src/operator_model.cpp src/trial_runner.cpp src/batch.cpp src/families.cpp src/paced.cpp
  PUBLIC_DEPS intentguide::core intentguide::robot intentguide::teleop intentguide::session intentguide::intent
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
