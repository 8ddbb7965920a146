# The ROS 1 node (no catkin: Debian's ROS packages ship pkg-config files). Only this folder
# and apps/cmd_bag2trials.cpp include ROS headers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS REQUIRED IMPORTED_TARGET GLOBAL roscpp std_msgs geometry_msgs sensor_msgs visualization_msgs tf2_ros)

add_executable(intentguide_node src/node.cpp)
target_link_libraries(intentguide_node PRIVATE intentguide::session intentguide::runtime intentguide::sim intentguide::intent PkgConfig::ROS
                      intentguide::warnings)
if(INTENTGUIDE_WITH_PCL)
  target_link_libraries(intentguide_node PRIVATE intentguide::perception)
  target_compile_definitions(intentguide_node PRIVATE INTENTGUIDE_HAVE_PCL=1)
endif()
# ROS headers are not warning-clean under -Wconversion -Wshadow -Wold-style-cast.
target_compile_options(intentguide_node PRIVATE -Wno-conversion -Wno-shadow -Wno-old-style-cast -Wno-pedantic)
# ROS 1 message headers use std::allocator<void>::rebind, removed in C++20.
set_target_properties(intentguide_node PROPERTIES CXX_STANDARD 17)

# bag2trials reads bags with its own reader of the documented bag 2.0 format (bag_reader.cpp):
# Debian 12's rosbag/bag.h cannot be compiled (it includes the ROS 2 pluginlib, which pulls
# rcpputils and ament_index_cpp). Messages are decoded by roscpp_serialization.
find_library(INTENTGUIDE_ROSLZ4_LIBRARY roslz4 REQUIRED)
find_package(BZip2 REQUIRED)
add_library(intentguide_rosbag src/bag2trials.cpp src/bag_reader.cpp)
add_library(intentguide::rosbag ALIAS intentguide_rosbag)
target_include_directories(intentguide_rosbag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(intentguide_rosbag PUBLIC intentguide::core
                      PRIVATE ${INTENTGUIDE_ROSLZ4_LIBRARY} BZip2::BZip2 PkgConfig::ROS fmt::fmt intentguide::warnings)
target_compile_options(intentguide_rosbag PRIVATE -Wno-conversion -Wno-shadow -Wno-old-style-cast -Wno-pedantic)
set_target_properties(intentguide_rosbag PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)

# A ROS package laid out in the build tree, so roslaunch finds the node without catkin:
#   ROS_PACKAGE_PATH=build/ros:$ROS_PACKAGE_PATH roslaunch intentguide intentguide.launch sim:=true
set(pkg ${CMAKE_BINARY_DIR}/ros/intentguide)
file(MAKE_DIRECTORY ${pkg}/launch ${pkg}/config)
configure_file(package.xml ${pkg}/package.xml @ONLY)  # the version from project()
configure_file(launch/intentguide.launch ${pkg}/launch/intentguide.launch COPYONLY)
configure_file(config/intentguide_node.yaml ${pkg}/config/intentguide_node.yaml COPYONLY)
configure_file(${CMAKE_SOURCE_DIR}/config/intentguide.yaml ${pkg}/config/intentguide.yaml COPYONLY)
configure_file(${CMAKE_SOURCE_DIR}/config/perception.yaml ${pkg}/config/perception.yaml COPYONLY)
add_custom_command(TARGET intentguide_node POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:intentguide_node> ${pkg}/intentguide_node)
