intentguide_module(features
  SOURCES src/features.cpp
  PUBLIC_DEPS intentguide::core)
