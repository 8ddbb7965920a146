intentguide_module(guidance
  SOURCES src/potentials.cpp src/force_shaper.cpp src/harmonic.cpp
  PUBLIC_DEPS intentguide::core Eigen3::Eigen)
