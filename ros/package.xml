<?xml version="1.0"?>
<package format="2">
  <name>intentguide</name>
  <version>@PROJECT_VERSION@</version>
  <description>Shared-control teleoperation with intent recognition and haptic guidance (ROS 1 bridge).</description>
  <maintainer email="dev@intentguide.invalid">intentguide developers</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
</package>
