#pragma once
// Recorded streams -> trials: the part of `intentguide bag2trials` that knows nothing of the
// recording's format (ROS 1 bag, ROS 2 bag). Feed the streams in time order; each clutch
// press .. release becomes one trial (the whole recording when it has no clutch stream), with
// a row at each EE pose and the latest object list.
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "intentguide/core/geometry.hpp"
#include "intentguide/core/tf_tree.hpp"
#include "intentguide/core/trial.hpp"

namespace intentguide {

struct SegmenterOptions {
  double min_duration{0.5};  ///< s: shorter segments are not trials
  bool has_clutch{true};     ///< false: the recording has no clutch stream, it is one trial
  std::string source;        ///< the recording (metadata `source`)
  std::string goal_stream;   ///< the goal stream's name (metadata `goal_source`)
  /// Non-empty: the EE pose is read from the transforms (transform()), the pose of this frame
  /// (a real arm's tool0 or tool0_controller) in `world_frame`, instead of fed by ee().
  std::string ee_frame;
  std::string world_frame{"world"};  ///< the frame of the EE poses and the objects
};

/// What `intentguide bag2trials` reads from a recording, ROS 1 or ROS 2 bag alike (ROS 2 type
/// names carry "/msg/": geometry_msgs/msg/PoseStamped).
struct RecordingTopics {
  std::string ee{"/intentguide/ee/pose"};            ///< geometry_msgs/PoseStamped, world frame
  std::string objects{"/intentguide/objects"};       ///< geometry_msgs/PoseArray, world frame
  std::string clutch{"/intentguide/handle/clutch"};  ///< std_msgs/Bool: each press..release is one trial
  std::string goal{"/intentguide/sim/goal"};         ///< std_msgs/Int32 (optional): the intended object
  std::string tf{"/tf"};                             ///< tf2_msgs/TFMessage (read with RecordingOptions::ee_frame)
  std::string tf_static{"/tf_static"};               ///< tf2_msgs/TFMessage, latched / transient local
};
struct RecordingOptions {
  RecordingTopics topics{};
  double min_duration{0.5};  ///< s: shorter segments are not trials
  /// Non-empty: the EE pose is this frame's in world_frame, from the transforms (a real UR5's
  /// driver publishes tool0_controller in /tf, not a pose topic); topics.ee is not read.
  std::string ee_frame;
  std::string world_frame{"world"};  ///< the frame of the EE poses and the objects (ee_frame set)
  /// Non-empty: the objects stand here (world frame, m) for the whole recording, and
  /// topics.objects is not read (a recording without perception).
  std::vector<Eigen::Vector3d> objects;
};
/// The topics a converter reads under `options` (tf or the EE topic, the objects topic unless
/// static objects are given, the clutch and the goal).
[[nodiscard]] std::vector<std::string> recordingStreams(const RecordingOptions& options);

/// Throws std::invalid_argument (the caller adds file, message and stream) on a non-finite
/// pose or object, a stamp going back in time or an object list changing within a press.
class TrialSegmenter {
 public:
  explicit TrialSegmenter(SegmenterOptions options);
  /// The segmenter of a recording (`source`) read under `recording`: its minimum duration, goal
  /// stream and frames, and its static objects when it gives them.
  TrialSegmenter(const RecordingOptions& recording, std::string source, bool has_clutch);

  void clutch(bool pressed);
  /// The intended object (a goal stream); when none was seen the goal is the object nearest
  /// the EE at the end (metadata goal_source says which).
  void goal(int index);
  void objects(const std::vector<Eigen::Vector3d>& centres);
  /// An EE pose (world frame) at `stamp` (s). A repeated stamp is the same sample (skipped).
  void ee(double stamp, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
  /// One transform of /tf (`is_static` false) or /tf_static: the pose of `child`'s frame in
  /// `parent`'s at `stamp` (s); ROS 1's leading '/' is dropped, as tf2 does. With ee_frame set,
  /// a transform that brings the chain from world_frame to ee_frame a newer stamp (the oldest of
  /// its moving edges) adds an EE pose at that stamp. Refused transforms (loops, second parents,
  /// non-finite) throw std::invalid_argument naming the frames.
  void transform(std::string_view parent, std::string_view child, const Pose& parent_T_child, double stamp, bool is_static);

  /// Closes an open segment; trials with times relative to each trial's start.
  [[nodiscard]] std::vector<Trial> finish();

 private:
  void close();
  SegmenterOptions o_;
  std::vector<Trial> out_;
  std::vector<Eigen::Vector3d> objects_;
  bool pressed_;
  int goal_{-1};
  Trial seg_;
  TfTree tree_;
  double tf_stamp_{-1e300};  ///< the stamp of the last EE pose read from the transforms
};

// Messages of ROS 1 and ROS 2 alike (their geometry_msgs and tf2_msgs have the same fields):
// what the bag converters feed a TrialSegmenter. `seconds(header)` is the header's stamp in s,
// or the message's recording time when the stamp is zero (unstamped).

/// geometry_msgs/PoseArray: the object centres.
template <class PoseArray>
void feedObjects(TrialSegmenter& seg, const PoseArray& a) {
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(a.poses.size());
  for (const auto& p : a.poses) centres.emplace_back(p.position.x, p.position.y, p.position.z);
  seg.objects(centres);
}
/// geometry_msgs/PoseStamped: an EE pose.
template <class PoseStamped, class Seconds>
void feedEePose(TrialSegmenter& seg, const PoseStamped& ps, const Seconds& seconds) {
  const auto& p = ps.pose.position;
  const auto& q = ps.pose.orientation;
  seg.ee(seconds(ps.header), Eigen::Vector3d(p.x, p.y, p.z), Eigen::Quaterniond(q.w, q.x, q.y, q.z));
}
/// tf2_msgs/TFMessage of /tf (`is_static` false) or /tf_static: each transform.
template <class TFMessage, class Seconds>
void feedTransforms(TrialSegmenter& seg, const TFMessage& tf, const Seconds& seconds, bool is_static) {
  for (const auto& t : tf.transforms) {
    const auto& p = t.transform.translation;
    const auto& q = t.transform.rotation;
    seg.transform(t.header.frame_id, t.child_frame_id,
                  Pose{Eigen::Vector3d(p.x, p.y, p.z), Eigen::Quaterniond(q.w, q.x, q.y, q.z)}, seconds(t.header), is_static);
  }
}

}  // namespace intentguide
