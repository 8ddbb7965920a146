intentguide_module(runtime
  SOURCES src/shared_control.cpp src/loop_stats.cpp
  PUBLIC_DEPS intentguide::intent intentguide::guidance intentguide::robot intentguide::teleop Threads::Threads
  PRIVATE_DEPS fmt::fmt)
