intentguide_module(runtime
  SOURCES src/shared_control.cpp src/loop_stats.cpp src/threaded_runtime.cpp
  PUBLIC_DEPS intentguide::intent intentguide::guidance Threads::Threads)
