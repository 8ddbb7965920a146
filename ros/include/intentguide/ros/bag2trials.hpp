#pragma once
// Recorded teleoperation (a ROS 1 bag) -> trial files. ROS-free header; the reader
// (bag2trials.cpp) is the only code outside the node that includes ROS headers.
#include <string>
#include <vector>

#include "intentguide/core/trial.hpp"

namespace intentguide::rosbridge {

struct BagTopics {
  std::string ee{"/intentguide/ee/pose"};            ///< geometry_msgs/PoseStamped, world frame
  std::string objects{"/intentguide/objects"};       ///< geometry_msgs/PoseArray, world frame
  std::string clutch{"/intentguide/handle/clutch"};  ///< std_msgs/Bool: each press..release is one trial
  std::string goal{"/intentguide/sim/goal"};         ///< std_msgs/Int32 (optional): the intended object
  std::string tf{"/tf"};                             ///< tf2_msgs/TFMessage (read with BagOptions::ee_frame)
  std::string tf_static{"/tf_static"};               ///< tf2_msgs/TFMessage, latched
};

struct BagOptions {
  BagTopics topics{};
  double min_duration{0.5};  ///< s: shorter segments are not trials
  /// Non-empty: the EE pose is this frame's in world_frame, from the transforms (a real UR5's
  /// driver publishes tool0_controller in /tf, not a pose topic); topics.ee is not read.
  std::string ee_frame;
  std::string world_frame{"world"};  ///< the frame of the EE poses and the objects (ee_frame set)
};

/// One trial per clutch press (the whole bag when it has no clutch messages). Rows at each EE
/// pose, with the latest object list; the goal is the goal topic's latest value when the bag
/// has one, else the object nearest the EE at the segment's end (metadata goal_source says
/// which). Throws InputError naming the bag, message number and topic on a malformed bag.
[[nodiscard]] std::vector<Trial> bagToTrials(const std::string& bag_path, const BagOptions& options = {});

}  // namespace intentguide::rosbridge
