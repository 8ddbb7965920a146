intentguide_module(session
  SOURCES src/session.cpp src/closed_loop.cpp src/realtime.cpp src/parameters.cpp
  PUBLIC_DEPS intentguide::runtime intentguide::robot intentguide::teleop intentguide::core Threads::Threads
  PRIVATE_DEPS intentguide::yaml fmt::fmt)
