#pragma once
// rosbag2 recordings, sqlite3 storage (`.db3`, the default up to ROS 2 Humble): tables
// topics(id, name, type, serialization_format, offered_qos_profiles) and
// messages(id, topic_id, timestamp, data). Read with Debian's libsqlite3, read-only.
// MCAP storage (the default from Iron on) is refused with a message: Debian 12 has no MCAP
// reader library (convert with `ros2 bag convert`, or record with `-s sqlite3`).
#include <cstdint>
#include <string>
#include <vector>

#include "intentguide/core/trial.hpp"
#include "intentguide/core/trial_segmenter.hpp"

namespace intentguide::ros2 {

struct BagTopic {
  std::string name;                  ///< "/intentguide/ee/pose"
  std::string type;                  ///< "geometry_msgs/msg/PoseStamped" ("geometry_msgs/PoseStamped" before Eloquent)
  std::string serialization_format;  ///< "cdr"
  std::uint64_t count{0};            ///< messages recorded
};

struct BagMessage {
  std::string topic, type;
  std::int64_t time_ns{0};         ///< receive time recorded by rosbag2 (ns since the epoch)
  std::int64_t id{0};              ///< the row id in `messages` (for error messages)
  std::string file;                ///< the .db3 it came from
  std::vector<std::uint8_t> data;  ///< CDR, header included
};

/// `path`: a .db3 file, or a bag folder (every .db3 in it, in name order). Throws InputError
/// naming the file on anything that is not a readable rosbag2 sqlite3 bag.
[[nodiscard]] std::vector<std::string> bagFiles(const std::string& path);

[[nodiscard]] std::vector<BagTopic> readBagTopics(const std::string& path);

/// All messages on `topics` (all when empty), ordered by receive time then id.
[[nodiscard]] std::vector<BagMessage> readBagMessages(const std::string& path, const std::vector<std::string>& topics = {});

/// True when `a` and `b` name the same message type, old style ("pkg/T") or new ("pkg/msg/T").
[[nodiscard]] bool sameRosType(const std::string& a, const std::string& b);

/// ROS 2 bag -> trials, exactly as `bag2trials` does for ROS 1 bags (same options, one trial
/// per clutch press). Throws InputError naming the file, the message id and the topic.
[[nodiscard]] std::vector<Trial> bagToTrials(const std::string& path, const RecordingOptions& options = {});

}  // namespace intentguide::ros2
