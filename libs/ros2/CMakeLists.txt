# ROS 2's wire format without ROS 2: CDR, the messages the node speaks, rosbag2 (.db3) bags.
# No DDS here (ros2/ has the Cyclone DDS node); sqlite3 stays private to bag.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET GLOBAL sqlite3)
intentguide_module(ros2
  SOURCES src/cdr.cpp src/messages.cpp src/bag.cpp
  PUBLIC_DEPS intentguide::core
  PRIVATE_DEPS PkgConfig::SQLITE3 fmt::fmt)
