intentguide_module(core
  SOURCES src/geometry.cpp src/error.cpp src/scene.cpp src/trial.cpp src/progress.cpp src/file_io.cpp src/trial_segmenter.cpp src/tf_tree.cpp
          src/statistics.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
target_include_directories(intentguide_core PUBLIC $<BUILD_INTERFACE:${INTENTGUIDE_GENERATED_INCLUDE_DIR}>)

# Checked YAML reading for the configuration files (runtime, perception).
intentguide_module(yaml
  SOURCES src/yaml_reader.cpp
  PUBLIC_DEPS intentguide::core yaml-cpp
  PRIVATE_DEPS fmt::fmt)
