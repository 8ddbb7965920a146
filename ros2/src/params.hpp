#pragma once
// The ROS 2 node's parameters: the ROS 1 node's, under ROS 2's conventions. Given as a ROS 2
// parameter file (`--params-file F`: `intentguide:` or `/**:` then `ros__parameters:`) and
// `-p name:=value` (after `--ros-args`, as `ros2 run` passes them). Session parameters keep
// their dotted names (`shaping.max_force_n`); the ROS 1 spelling with '/' is accepted too.
#include <string>
#include <vector>

#include "intentguide/session/session.hpp"

namespace intentguide::ros2node {

struct NodeParams {
  bool sim{false};                ///< the project's simulated arm and operator publish the inputs
  std::string config;             ///< session YAML (config/intentguide.yaml), applied first
  std::string perception_config;  ///< perception YAML, for ~/points
  std::string model;              ///< LSTM model file (method lstm); empty: the shipped one
  std::string frame_id{"world"};
  std::string ee_source{"topic"};  ///< topic (~/ee/pose), joints (~/joint_states through the UR5's kinematics) or tf
  std::string ee_frame{"tool0"};   ///< ee_source tf: the EE's frame, looked up in frame_id on /tf and /tf_static
  std::vector<std::string> joint_names{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                       "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  std::string robot_output{"joint_velocity"};  ///< joint_velocity, twist or both
  double marker_rate{10.0};                    ///< Hz of ~/markers (RViz MarkerArray); 0: none
  std::string sim_scene{"training"}, sim_operator{"expert"};
  int sim_seed{1};
  double duration{0.0};  ///< s; > 0: exit after this long (tests, recordings)
  session::SessionConfig session;
};

/// Parses the command line; throws InputError naming the file and line (params file) or the
/// option, and the parameter, for an unknown name, a wrong type or an out-of-range value.
/// Returns false (after printing the usage) for --help.
bool parseNodeArgs(const std::vector<std::string>& args, NodeParams& out);

[[nodiscard]] std::string usage();

}  // namespace intentguide::ros2node
