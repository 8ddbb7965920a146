intentguide_module(core
  SOURCES src/geometry.cpp src/error.cpp src/scene.cpp src/trial.cpp src/progress.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
