# Starts intentguide_ros2_node beside a ROS 2 system (Humble or Jazzy) with rmw_cyclonedds_cpp:
#   ros2 launch /usr/share/intentguide/ros2/launch/intentguide.launch.py sim:=true
# The node is not an ament package (Debian 12 has no rclcpp): ExecuteProcess runs the program.
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.substitutions import LaunchConfiguration


def generate_launch_description():
    sim = LaunchConfiguration("sim")
    params = LaunchConfiguration("params_file")
    return LaunchDescription([
        DeclareLaunchArgument("sim", default_value="false"),
        DeclareLaunchArgument("params_file", default_value="/usr/share/intentguide/config/intentguide_ros2.yaml"),
        ExecuteProcess(
            cmd=["intentguide_ros2_node", "--ros-args", "--params-file", params, "-p", ["sim:=", sim]],
            output="screen",
        ),
    ])
