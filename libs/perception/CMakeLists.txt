# PCL-free part: tracking, self-filter, synthetic scenes, PCD header checks, configuration.
intentguide_module(perception_core
  SOURCES src/tracker.cpp src/self_filter.cpp src/synthetic.cpp src/pcd_header.cpp src/config.cpp
  PUBLIC_DEPS intentguide::core intentguide::robot
  PRIVATE_DEPS intentguide::yaml fmt::fmt)

# The PCL pipeline: the only targets that see PCL headers.
if(INTENTGUIDE_WITH_PCL)
  intentguide_module(perception
    SOURCES src/tabletop.cpp src/pcd_io.cpp
    PUBLIC_DEPS intentguide::perception_core
    PRIVATE_DEPS intentguide::pcl fmt::fmt)
endif()
