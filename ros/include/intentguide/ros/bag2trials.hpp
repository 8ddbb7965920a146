#pragma once
// Recorded teleoperation (a ROS 1 bag) -> trial files. ROS-free header; the reader
// (bag2trials.cpp) is the only code outside the node that includes ROS headers.
#include <string>
#include <vector>

#include "intentguide/core/trial.hpp"
#include "intentguide/core/trial_segmenter.hpp"

namespace intentguide::rosbridge {

using BagTopics = RecordingTopics;
using BagOptions = RecordingOptions;

/// One trial per clutch press (the whole bag when it has no clutch messages). Rows at each EE
/// pose, with the latest object list; the goal is the goal topic's latest value when the bag
/// has one, else the object nearest the EE at the segment's end (metadata goal_source says
/// which). Throws InputError naming the bag, message number and topic on a malformed bag.
[[nodiscard]] std::vector<Trial> bagToTrials(const std::string& bag_path, const BagOptions& options = {});

}  // namespace intentguide::rosbridge
