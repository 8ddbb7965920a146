intentguide_module(robot
  SOURCES src/ur5.cpp src/velocity_controller.cpp
  PUBLIC_DEPS intentguide::core
  PRIVATE_DEPS intentguide::kdl)
