#pragma once
// A transform tree built from /tf and /tf_static (tf2_msgs/TFMessage), to read the EE pose as
// tf2's lookupTransform(frame_id, ee_frame, time 0) does: the latest transform of each edge,
// composed along the chain through the common ancestor. No ROS here: the ROS 2 node and the bag
// converters (bag2trials --ee-frame) feed it decoded messages; the tests feed it directly.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "intentguide/core/geometry.hpp"

namespace intentguide {

class TfTree {
 public:
  /// At most this many frames: a stream of new names (a hostile or broken publisher) is refused
  /// past it instead of growing the tree.
  static constexpr std::size_t kMaxFrames = 256;
  /// m: a longer translation is refused (so that a chain of kMaxFrames edges stays finite).
  static constexpr double kMaxTranslation = 1e6;
  enum class Set { Ok, Full, Loop, BadName, NotFinite, NewParent };
  TfTree() { frames_.reserve(kMaxFrames); }

  /// Allocates only for a frame not seen before (at most kMaxFrames times), so the device loop
  /// can feed it. parent_T_child: the pose of `child`'s frame in `parent`'s (m, unit quaternion), stamped
  /// `stamp` (s); a static one (/tf_static) never ages. A child keeps its first parent (tf2
  /// warns and takes the new one; a chain that changes under the loop is worse): NewParent.
  Set set(std::string_view parent, std::string_view child, const Pose& parent_T_child, double stamp, bool is_static);

  struct Lookup {
    Pose target_T_source;  ///< the pose of `source`'s frame in `target`'s
    double stamp{0.0};     ///< s: the oldest stamp of the chain's dynamic edges (0 when all are static)
  };
  /// Empty when either frame is unknown or they are not connected. No allocation.
  [[nodiscard]] std::optional<Lookup> lookup(std::string_view target, std::string_view source) const;
  [[nodiscard]] std::size_t frames() const noexcept { return frames_.size(); }
  /// "child <- parent" per known edge, at most `most` of them, for a log line (allocates).
  [[nodiscard]] std::string describe(std::size_t most) const;

 private:
  struct Frame {
    std::string name;
    int parent{-1};
    Pose parent_T_this;
    double stamp{0.0};
    bool is_static{false};
  };
  [[nodiscard]] int find(std::string_view name) const noexcept;
  std::vector<Frame> frames_;
};

[[nodiscard]] const char* toString(TfTree::Set s) noexcept;

}  // namespace intentguide
