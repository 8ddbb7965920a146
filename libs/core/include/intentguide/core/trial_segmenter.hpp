#pragma once
// Recorded streams -> trials: the part of `intentguide bag2trials` that knows nothing of the
// recording's format (ROS 1 bag, ROS 2 bag). Feed the streams in time order; each clutch
// press .. release becomes one trial (the whole recording when it has no clutch stream), with
// a row at each EE pose and the latest object list.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "intentguide/core/trial.hpp"

namespace intentguide {

struct SegmenterOptions {
  double min_duration{0.5};  ///< s: shorter segments are not trials
  bool has_clutch{true};     ///< false: the recording has no clutch stream, it is one trial
  std::string source;        ///< the recording (metadata `source`)
  std::string goal_stream;   ///< the goal stream's name (metadata `goal_source`)
};

/// Throws std::invalid_argument (the caller adds file, message and stream) on a non-finite
/// pose or object, a stamp going back in time or an object list changing within a press.
class TrialSegmenter {
 public:
  explicit TrialSegmenter(SegmenterOptions options);

  void clutch(bool pressed);
  /// The intended object (a goal stream); when none was seen the goal is the object nearest
  /// the EE at the end (metadata goal_source says which).
  void goal(int index);
  void objects(const std::vector<Eigen::Vector3d>& centres);
  /// An EE pose (world frame) at `stamp` (s). A repeated stamp is the same sample (skipped).
  void ee(double stamp, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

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
};

}  // namespace intentguide
