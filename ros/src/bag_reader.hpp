#pragma once
// A reader of ROS bag format 2.0 (http://wiki.ros.org/Bags/Format/2.0): chunks (none, bz2,
// lz4), connection and message-data records. Used instead of librosbag, whose Debian 12
// headers cannot be compiled (see CMakeLists.txt).
#include <cstdint>
#include <string>
#include <vector>

namespace intentguide::rosbridge {

struct BagMessage {
  std::string topic;
  std::string type;                ///< e.g. geometry_msgs/PoseStamped
  double time{0.0};                ///< receive time recorded by rosbag (s)
  std::size_t index{0};            ///< 1-based position in the bag (for messages)
  std::vector<std::uint8_t> data;  ///< the serialized message
};

/// All messages on `topics` (all topics when empty), sorted by receive time (stable).
/// Throws InputError naming the file and byte offset on anything malformed.
[[nodiscard]] std::vector<BagMessage> readBag(const std::string& path, const std::vector<std::string>& topics);

}  // namespace intentguide::rosbridge
