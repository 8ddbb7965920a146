intentguide_module(teleop
  SOURCES src/clutch_mapping.cpp
  PUBLIC_DEPS intentguide::core)
