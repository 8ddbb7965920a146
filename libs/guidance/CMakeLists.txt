intentguide_module(guidance
  SOURCES src/potentials.cpp src/force_shaper.cpp
  PUBLIC_DEPS Eigen3::Eigen)
