intentguide_module(runtime
  SOURCES src/shared_control.cpp
  PUBLIC_DEPS intentguide::intent intentguide::guidance)
